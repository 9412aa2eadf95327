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

/* In blocks of RNG_FLOAT_BLOCK pairs, two loops so that each vectorizes: the hash into the two
 * uniforms, then the transform in single precision, 8 to an AVX2 register where double fits 4 (the
 * uniforms have 32 bits, so the radius and angle keep all of them a float can; the Gaussians are
 * good to 1e-7 relative, far below what any collision can tell). Sin is taken as a shifted cos
 * (GCC fuses sinf and cosf into sincosf, which has no vector form). The AVX2 clone calls glibc's
 * 8-wide logf and cosf (libmvec, declared to the vectorizer under -ffast-math, set for this file
 * only), the default clone the 4-wide SSE2 ones; the two may differ in the last bits. n is rounded
 * up to RNG_PAIR_BLOCK so that no pair falls to the loops' scalar remainder, which would round its
 * logf or cosf differently from the vector body. */
#define RNG_FLOAT_BLOCK 256 /* a multiple of RNG_PAIR_BLOCK */
__attribute__((target_clones("avx2", "default")))
void rng_gaussian_pairs(uint64_t key, size_t first, size_t n, double *restrict gx,
                        double *restrict gy)
{
    const float scale = 1.0f / 4294967296.0f, turn = 2.0f * (float)M_PI / 4294967296.0f;
    const float quarter = 0.5f * (float)M_PI;
    float u[RNG_FLOAT_BLOCK], a[RNG_FLOAT_BLOCK];
    n = rng_pairs_rounded(n);
    for (size_t b = 0; b < n; b += RNG_FLOAT_BLOCK) {
        size_t m = n - b < RNG_FLOAT_BLOCK ? n - b : RNG_FLOAT_BLOCK;
        for (size_t i = 0; i < m; i++) {
            uint64_t z = mix64(key + (first + b + i) * GOLDEN);
            u[i] = ((float)(uint32_t)(z >> 32) + 0.5f) * scale; /* in (0, 1] */
            a[i] = ((float)(uint32_t)z + 0.5f) * turn;
        }
        for (size_t i = 0; i < m; i++) {
            float r = sqrtf(fmaxf(-2.0f * logf(u[i]), 0.0f)); /* u = 1 after rounding: 0 */
            gx[b + i] = r * cosf(a[i]);
            gy[b + i] = r * cosf(a[i] - quarter);
        }
    }
}
