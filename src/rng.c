#include "rng.h"

#include <gsl/gsl_randist.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#define RNG_TYPE gsl_rng_taus2

#define GOLDEN 0x9e3779b97f4a7c15ULL

/* SplitMix64's output function (Steele, Lea and Flood 2014): a bijective 64-bit mixer. */
static inline uint64_t mix64(uint64_t z)
{
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

static uint64_t splitmix64(uint64_t z)
{
    z += GOLDEN;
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

uint64_t rng_key(gsl_rng *r)
{
    uint64_t hi = gsl_rng_get(r), lo = gsl_rng_get(r); /* taus2: 32 bits each */
    return hi << 32 | (lo & 0xffffffffULL);
}

/* Two loops so that each vectorizes: the hash and the radius, then the two projections, sin taken
 * as a shifted cos (GCC fuses sin(a) and cos(a) into sincos, which has no vector form). The AVX2
 * clone calls glibc's 4-wide log and cos (libmvec, declared to the vectorizer under -ffast-math,
 * set for this file only), the default clone the 2-wide SSE2 ones; the two may differ in the last
 * bits. n is rounded up to RNG_PAIR_BLOCK so that no pair falls to the loops' scalar remainder,
 * which would round its log or cos differently from the vector body. */
__attribute__((target_clones("avx2", "default")))
void rng_gaussian_pairs(uint64_t key, size_t first, size_t n, double *restrict gx,
                        double *restrict gy)
{
    const double scale = 1.0 / 4294967296.0, turn = 2.0 * M_PI / 4294967296.0;
    n = rng_pairs_rounded(n);
    for (size_t i = 0; i < n; i++) {
        uint64_t z = mix64(key + (first + i) * GOLDEN);
        double u = ((double)(uint32_t)(z >> 32) + 0.5) * scale; /* in (0, 1) */
        gx[i] = sqrt(-2.0 * log(u));
        gy[i] = ((double)(uint32_t)z + 0.5) * turn; /* the angle, for now */
    }
    for (size_t i = 0; i < n; i++) {
        double a = gy[i];
        gy[i] = gx[i] * cos(a - 0.5 * M_PI);
        gx[i] = gx[i] * cos(a);
    }
}
