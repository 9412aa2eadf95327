/* couple.h — solvent-membrane coupling by rough hard disks (plain arrays, no MPI).
 *
 * Each bead is a disk of radius r_v. A solvent particle i and a bead j scatter when
 * |r_j - r_i| < r_v and (r_j - r_i).(v_j - v_i) < 0 (the nearest such bead). With k = j +- 1 the
 * neighbour of j nearest to i, the three bodies take
 *     v_l' = 2 (v_G + Omega z x r_lc) - v_l,   l in {i, j, k},
 * v_G and Omega the centre-of-mass and rigid-rotation velocities of the three: a mass-weighted
 * reflection through the rigid motions, so momentum, angular momentum and kinetic energy are kept
 * exactly. Scattered particles are flagged so that they skip this step's collision.
 *
 * Beads are found through a grid of bins of side >= r_v over the membrane's bounding box; a solvent
 * particle outside the box costs one comparison.
 */
#ifndef MPC_COUPLE_H
#define MPC_COUPLE_H

#include <stddef.h>

#include "membrane.h"
#include "solvent.h"

typedef struct {
    double x0, y0, h; /* lower-left corner of the box and bin side */
    int nx, ny;
    int *start, *order; /* beads by bin (counting sort) */
    size_t bins_capacity;
    int beads_capacity;
    double rv, lx;
} mpc_bead_grid;

void bead_grid_destroy(mpc_bead_grid *g);
/* Bins the beads of m (positions unwrapped in x; lx the period). */
void bead_grid_build(mpc_bead_grid *g, const mpc_membrane *m, double rv, double lx);
/* Nearest image of a solvent x for the grid's box. */
double bead_grid_image(const mpc_bead_grid *g, double x);
/* Index of the nearest bead within rv of (x, y) (x already imaged), or -1. With (vx, vy) not NULL,
 * only beads the particle is approaching count: (r_j - r).(v_j - v) < 0. */
int bead_grid_nearest(const mpc_bead_grid *g, const mpc_membrane *m, double x, double y,
                      const double *v);

/* The three-body rule on masses m, positions (x, y), velocities (vx, vy) updated in place. */
void couple_three_body(const double m[3], const double x[3], const double y[3], double vx[3],
                       double vy[3]);

/* Scatters every particle of s off the beads of m. Bead velocities of m are updated as it goes
 * (so later particles see earlier changes); the momentum each bead received is added to
 * (dpx, dpy); skip[i] is set for each scattered particle. Returns the number of events. */
size_t couple_scatter(mpc_solvent *s, mpc_membrane *m, const mpc_bead_grid *g, double *dpx,
                      double *dpy, unsigned char *skip);

#endif
