#include "rng.h"

#include <stdint.h>
#include <string.h>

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
    return (unsigned long)(h & 0xffffffffUL) | 1UL; /* mt19937 takes 32 bits; avoid 0 (GSL's default) */
}

const char *rng_generator_name(void) { return gsl_rng_mt19937->name; }

void rng_init(mpc_rng *r, unsigned long seed, int rank)
{
    r->local = gsl_rng_alloc(gsl_rng_mt19937);
    r->shared = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r->local, rng_stream_seed(seed, rank));
    gsl_rng_set(r->shared, rng_stream_seed(seed, -1));
}

void rng_destroy(mpc_rng *r)
{
    gsl_rng_free(r->local);
    gsl_rng_free(r->shared);
    memset(r, 0, sizeof *r);
}
