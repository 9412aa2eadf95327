/* rng.h — random streams: one GSL generator per rank for the physics, plus one "shared" generator
 * that every rank seeds identically and draws from in lockstep, so that the grid shift is the same
 * everywhere without a broadcast. Seeds are hashed from the scene seed and the rank (splitmix64),
 * so neighbouring seeds and ranks give unrelated streams.
 *
 * The generator is GSL's taus2 (L'Ecuyer's maximally equidistributed combined Tausworthe, period
 * 2^88): a ziggurat Gaussian on it costs about 6 ns against 10.6 on mt19937, and the collision draws
 * two per particle per step. A checkpoint holds the generator's raw state, so it is only valid for
 * the generator named by rng_generator_name(). */
#ifndef MPC_RNG_H
#define MPC_RNG_H

#include <stddef.h>
#include <stdint.h>

#include <gsl/gsl_rng.h>

typedef struct {
    gsl_rng *local;  /* this rank's stream */
    gsl_rng *shared; /* identical on every rank */
} mpc_rng;

void rng_init(mpc_rng *r, unsigned long seed, int rank);
void rng_destroy(mpc_rng *r);
/* The seed of rank `rank`'s stream (exposed for tests and the run log). */
unsigned long rng_stream_seed(unsigned long seed, int rank);
/* GSL's name of the generator both streams use ("taus2"), for the checkpoint and the run log. */
const char *rng_generator_name(void);
/* Fills g[0..n) with standard normal draws (GSL ziggurat). */
void rng_gaussians(gsl_rng *r, double *g, size_t n);

/* The collision's bulk Gaussians. A GSL taus2 draw costs about as much as a ziggurat Gaussian built
 * on it (docs/speed.md), so the two per particle and step come instead from a counter-based stream:
 * pair number k of a pass is the Box-Muller transform of the two 32-bit halves of
 * splitmix64(key + k * golden), with key one 64-bit draw from the rank's GSL stream per pass. The
 * GSL streams stay the only state (the checkpoint holds them) and pair k depends on nothing but key
 * and k, so the cells may be collided in any order. |g| < 6.77 (32-bit uniforms: sqrt(2 ln 2^33)). */
uint64_t rng_key(gsl_rng *r);
/* gx[i], gy[i] for i in [0, n): the pairs first + i of key's stream. It computes, and writes, the
 * first rng_pairs_rounded(n) of them: gx and gy must hold that many. */
void rng_gaussian_pairs(uint64_t key, size_t first, size_t n, double *gx, double *gy);
#define RNG_PAIR_BLOCK 8
static inline size_t rng_pairs_rounded(size_t n)
{
    return (n + RNG_PAIR_BLOCK - 1) / RNG_PAIR_BLOCK * RNG_PAIR_BLOCK;
}

#endif
