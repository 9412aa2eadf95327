/* skipcells.h — which particles and cells sit out the collision of a vesicle scene's step, and
 * the binning that follows from it (plain arrays, no MPI).
 *
 * The skip flags mark the particles that skip this step's collision: those the normal coupling
 * sent back across the membrane, and the scattered ones where vesicle.skip_collision asks. On the
 * ranks other than the owner, with the normal coupling, the cells the owner's particles may land
 * in are deferred: binned and collided only after the owner has sent them back, while the rest
 * collide meanwhile (sim.c, the near stage).
 */
#ifndef MPC_SKIPCELLS_H
#define MPC_SKIPCELLS_H

#include <stddef.h>

#include "cells.h"
#include "vesicle.h"

typedef struct {
    unsigned char *skip;       /* per particle: 1 skips this step's collision */
    size_t capacity;
    const unsigned char *now;  /* the flags for this step's binning, or NULL (none skips) */
    int deferring;             /* this rank defers the cells near the membrane */
    unsigned char *deferred;   /* per cell of this rank: deferred this step */
    size_t first;              /* the first particle of the deferred part */
} mpc_skipcells;

/* deferring: this rank defers (normal coupling, not the owner); ncells: its cells. */
void skipcells_init(mpc_skipcells *k, int deferring, size_t ncells);
void skipcells_destroy(mpc_skipcells *k);
/* Room for n flags, all cleared; returns them. */
unsigned char *skipcells_clear(mpc_skipcells *k, size_t n);
/* The step's binning (shift sx, sy): the deferred cells left out on a deferring rank, else every
 * particle but the skipping ones. Returns the particles outside this rank's cells. */
size_t skipcells_bin(mpc_skipcells *k, const mpc_vesicle *v, mpc_cells *c, mpc_solvent *s,
                     const mpc_geometry *geo, double sx, double sy, double wall_velocity);
/* A deferring rank, after the owner's return: bins the deferred part into its cells; returns the
 * particles outside this rank's cells, *misplaced those binned into a cell not deferred. */
size_t skipcells_bin_rest(mpc_skipcells *k, mpc_cells *c, mpc_solvent *s, const mpc_geometry *geo,
                          size_t *misplaced);

#endif
