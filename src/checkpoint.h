/* checkpoint.h — everything a run needs to continue, in one HDF5 file written collectively with
 * the MPI-IO driver. Talks MPI.
 *
 * Layout: attributes format, step, ranks, seed, fingerprint (the scene keys that must not change);
 * solvent/{counts [P], x, y, vx, vy, species [N]} in rank order; rng/local [P][bytes] (each rank's
 * GSL state), rng/shared [bytes]; local/acc [P][K] (each rank's window accumulators); root/ (rank 0's
 * series and scalars for the summary); membrane/{x, y, vx, vy, fx, fy}.
 *
 * A checkpoint is written to PATH.tmp and renamed over PATH only once it is closed, so PATH always
 * holds the last complete one. Restarting on the same number of ranks continues bitwise; on another
 * number the particles are redistributed by column and the random streams reseeded.
 */
#ifndef MPC_CHECKPOINT_H
#define MPC_CHECKPOINT_H

#include "sim_internal.h"

/* Collective. Writes the state of s to path (atomically). */
void checkpoint_write(mpc_sim *s, const char *path);
/* Collective. Replaces the state of a freshly created s by the checkpoint's; stops every rank with
 * a clear message if the file is not a checkpoint, is truncated, or comes from another scene. */
void checkpoint_read(mpc_sim *s, const char *path);

#endif
