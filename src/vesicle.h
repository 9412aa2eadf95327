/* vesicle.h — the vesicle in a parallel run: one rank (the owner, rank 0) integrates the membrane;
 * every rank scatters its own solvent particles off the beads. Talks MPI.
 *
 * Per collision step: the owner runs n_sub Verlet substeps (vesicle_md); the bead positions and
 * velocities are broadcast (vesicle_share, one buffer of 4 N_p doubles); each rank scatters its
 * particles off its copy, updating that copy's velocities as it goes and recording the momentum each
 * bead received (vesicle_scatter); the momenta are summed onto the owner (vesicle_gather), whose bead
 * velocities become the shared ones plus the sum. Momentum is exact; a bead hit on two ranks in the
 * same step has each rank see the bead as it was before the other's hits (rare: slab edges only).
 */
#ifndef MPC_VESICLE_H
#define MPC_VESICLE_H

#include <gsl/gsl_rng.h>
#include <mpi.h>

#include "couple.h"
#include "membrane.h"
#include "modes.h"
#include "scene.h"
#include "solvent.h"
#include "stream.h"

typedef struct {
    MPI_Comm comm;
    int rank, owner;
    mpc_membrane mem;
    double *share;    /* 4 N_p: x, y, vx, vy */
    double *v0x, *v0y; /* bead velocities as shared, before scattering */
    double *dp, *dp_sum; /* 2 N_p: momentum received from scattering (x then y) */
    mpc_bead_grid grid;
    int nsub;
    double dtp, rv, lx;
    long long events; /* scattering events on this rank since the start */
} mpc_vesicle;

/* Collective. Lays the ellipse (identically on every rank) and draws the bead velocities on the
 * owner: Maxwell-Boltzmann plus the flow u(y), no net drift of the noise. */
void vesicle_init(mpc_vesicle *v, const mpc_scene *sc, MPI_Comm comm, gsl_rng *owner_rng,
                  double (*flow)(const mpc_scene *, double));
void vesicle_destroy(mpc_vesicle *v);

/* Owner only (others return at once): n_sub Verlet substeps; wall momentum added to *dp. */
void vesicle_md(mpc_vesicle *v, const mpc_geometry *geo, mpc_wall_momentum *dp);
/* Collective: broadcast beads from the owner. */
void vesicle_share(mpc_vesicle *v);
/* Local: scatters the particles of s; sets skip[i] (length s->n, cleared by the caller) for each
 * scattered particle. Returns the number of events. */
size_t vesicle_scatter(mpc_vesicle *v, mpc_solvent *s, unsigned char *skip);
/* Collective: sums the scattering momenta onto the owner's beads. */
void vesicle_gather(mpc_vesicle *v);

/* Local, using this rank's copy of the beads: */
int vesicle_inside(const mpc_vesicle *v, double x, double y); /* geometric inside of the ring */
int vesicle_overlaps(const mpc_vesicle *v, double x, double y); /* within r_v of a bead */
/* Particles whose species disagrees with their geometric side of the ring; particles inside a
 * bead's disk (in the membrane) are not counted. */
long vesicle_leaks(const mpc_vesicle *v, const mpc_solvent *s);

#endif
