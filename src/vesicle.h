/* vesicle.h — the vesicle in a parallel run: one rank (the owner, rank 0) integrates the membrane;
 * every rank scatters its own solvent particles off the beads. Messages go through comm.h.
 *
 * Per collision step: the owner runs n_sub Verlet substeps (vesicle_md); the bead positions and
 * velocities are broadcast (vesicle_share, one buffer of 4 N_p doubles); then the ranks whose slab
 * meets the vesicle scatter their particles one after the other, in rank order, each handing the
 * updated bead velocities to the next and the last to the owner (vesicle_scatter). So the result is
 * that of one rank scattering every particle in turn: momentum and energy are exact. (Summing
 * independent per-rank momentum changes instead lets a bead hit from both sides of a slab edge
 * overshoot, and that runs away.) Only the 1-3 ranks the vesicle spans take part in the chain.
 */
#ifndef MPC_VESICLE_H
#define MPC_VESICLE_H

#include <gsl/gsl_rng.h>

#include "comm.h"
#include "couple.h"
#include "membrane.h"
#include "modes.h"
#include "scene.h"
#include "solvent.h"
#include "stream.h"

typedef struct {
    const mpc_comm *comm;
    int rank, owner;
    mpc_membrane mem;
    double *share;    /* 4 N_p: x, y, vx, vy */
    double *dp;       /* 2 N_p: momentum the beads received from this rank's scattering */
    int *meets, meets_capacity; /* per rank: does its slab meet the vesicle this step */
    mpc_bead_grid grid;
    int nsub;
    double dtp, rv, lx;
    long long events; /* scattering events on this rank since the start */
    int coupling;     /* mpc_coupling */
    double dt, ly;
    mpc_couple_counts counts; /* normal coupling: wrong-side particles on this rank since the start */
} mpc_vesicle;

/* Collective. Lays the ellipse (identically on every rank) and draws the bead velocities on the
 * owner: Maxwell-Boltzmann plus the flow u(y), no net drift of the noise. */
void vesicle_init(mpc_vesicle *v, const mpc_scene *sc, const mpc_comm *comm, gsl_rng *owner_rng,
                  double (*flow)(const mpc_scene *, double));
void vesicle_destroy(mpc_vesicle *v);

/* Owner only (others return at once): n_sub Verlet substeps; wall momentum added to *dp. */
void vesicle_md(mpc_vesicle *v, const mpc_geometry *geo, mpc_wall_momentum *dp);
/* Collective: broadcast beads from the owner. */
void vesicle_share(mpc_vesicle *v);
/* Collective: scatters the particles of s (this rank holds shifted columns [col0, col0 + ncols));
 * sets skip[i] (length s->n, cleared by the caller) for each scattered particle; leaves the final
 * bead velocities on the owner; sx is this step's grid shift (a particle sent back stays in this
 * rank's columns). Returns this rank's number of events. */
size_t vesicle_scatter(mpc_vesicle *v, mpc_solvent *s, unsigned char *skip, int col0, int ncols,
                       double sx);

/* Local, using this rank's copy of the beads: */
int vesicle_inside(const mpc_vesicle *v, double x, double y); /* geometric inside of the ring */
int vesicle_overlaps(const mpc_vesicle *v, double x, double y); /* within r_v of a bead */
/* Particles whose species disagrees with their geometric side of the ring; particles inside a
 * bead's disk (in the membrane) are not counted. */
long vesicle_leaks(const mpc_vesicle *v, const mpc_solvent *s);

#endif
