/* collide.h — the MPC-AT collision, per cell and over a rank's cells.
 *
 * collide_cell applies, to the n particles of one cell given as contiguous arrays,
 *   v_i' = u + v_i^R - (sum_j m_j v_j^R)/M + (dL/I) z x r_ic          (AT+a)
 * with u the centre-of-mass velocity, v^R ~ N(0, kT/m_i) per component, r_ic the position from the
 * cell's centre of mass, I = sum m |r_jc|^2 and dL = sum m r_jc x (v_j - v_j^R). AT-a drops the last
 * term. Cells with fewer than two particles are left unchanged (for one particle AT+a has I = 0, and
 * AT-a would give v' = v anyway).
 *
 * collide_solvent runs it over every cell of a rank: it gathers a cell's particles into scratch
 * arrays, adds the virtual wall particles of the cells cut by a wall (Poisson number at density n on
 * the wall side, Maxwell-Boltzmann around the wall velocity, drawn afresh and then discarded), and
 * counts the momentum the real particles of those cells gained: the collision part of the wall
 * stress.
 */
#ifndef MPC_COLLIDE_H
#define MPC_COLLIDE_H

#include <gsl/gsl_rng.h>

#include "cells.h"
#include "solvent.h"
#include "stream.h"

typedef struct {
    int angular;      /* 1: AT+a, 0: AT-a */
    double kT;
    double density;   /* n, for the virtual wall particles */
} mpc_collision;

/* Thermal kinetic energy sum m |v - u_cell|^2 over bulk (uncut) cells and its degrees of freedom
 * 2 (N_c - 1), for the temperature estimate. */
typedef struct {
    double thermal_energy, dof;
} mpc_temperature_sums;

/* Scratch buffers for one cell, kept between calls. */
typedef struct {
    size_t capacity;
    double *rx, *ry, *vx, *vy, *m, *wx, *wy;
} mpc_cell_scratch;

void cell_scratch_destroy(mpc_cell_scratch *w);

/* Collides one cell in place. wx, wy: scratch of length n. */
void collide_cell(int n, const double *rx, const double *ry, double *vx, double *vy, const double *m,
                  const mpc_collision *rule, gsl_rng *r, double *wx, double *wy);

/* Collides every cell of c (binned from s). Adds the momentum given by the walls to *dp and, when
 * t is not NULL, the temperature sums to *t. */
void collide_solvent(mpc_solvent *s, const mpc_cells *c, const mpc_geometry *geo,
                     const mpc_collision *rule, gsl_rng *r, mpc_cell_scratch *w,
                     mpc_wall_momentum *dp, mpc_temperature_sums *t);

#endif
