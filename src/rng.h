/* rng.h — random streams: one GSL generator per rank for the physics, plus one "shared" generator
 * that every rank seeds identically and draws from in lockstep, so that the grid shift is the same
 * everywhere without a broadcast. Seeds are hashed from the scene seed and the rank (splitmix64),
 * so neighbouring seeds and ranks give unrelated streams. */
#ifndef MPC_RNG_H
#define MPC_RNG_H

#include <gsl/gsl_rng.h>

typedef struct {
    gsl_rng *local;  /* this rank's stream */
    gsl_rng *shared; /* identical on every rank */
} mpc_rng;

void rng_init(mpc_rng *r, unsigned long seed, int rank);
void rng_destroy(mpc_rng *r);
/* The seed of rank `rank`'s stream (exposed for tests and the run log). */
unsigned long rng_stream_seed(unsigned long seed, int rank);
/* The GSL generator's name, recorded in checkpoints (a state is only meaningful to its generator). */
const char *rng_generator_name(void);

#endif
