#include "rng.h"

#include <gsl/gsl_randist.h>
#include <stdint.h>
#include <string.h>

#define RNG_TYPE gsl_rng_taus2

static uint64_t splitmix64(uint64_t z)
{
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

unsigned long rng_stream_seed(unsigned long seed, int rank)
{
    /* rank -1 is the shared stream */
    uint64_t h = splitmix64(splitmix64((uint64_t)seed) ^ (uint64_t)(int64_t)(rank + 1));
    return (unsigned long)(h & 0xffffffffUL) | 1UL; /* taus2 seeds from 32 bits; avoid 0 (GSL's default) */
}

const char *rng_generator_name(void) { return RNG_TYPE->name; }

void rng_init(mpc_rng *r, unsigned long seed, int rank)
{
    r->local = gsl_rng_alloc(RNG_TYPE);
    r->shared = gsl_rng_alloc(RNG_TYPE);
    gsl_rng_set(r->local, rng_stream_seed(seed, rank));
    gsl_rng_set(r->shared, rng_stream_seed(seed, -1));
}

void rng_destroy(mpc_rng *r)
{
    gsl_rng_free(r->local);
    gsl_rng_free(r->shared);
    memset(r, 0, sizeof *r);
}

void rng_gaussians(gsl_rng *r, double *g, size_t n)
{
    for (size_t i = 0; i < n; i++)
        g[i] = gsl_ran_gaussian_ziggurat(r, 1.0);
}
