/* sweep.h — sweeps over scene keys (`mpcves sweep`) and ensembles that run them
 * (`mpcves ensemble`); docs/sweeps.md.
 *
 * A sweep file (INI) names a base scene and the keys to vary; its points are the Cartesian product
 * of the value lists (and of the replicas, a seed axis). `mpcves sweep` turns it into a directory:
 * one subdirectory per point (scene copy, overrides, output, checkpoint, log, markers), the
 * reference runs of eta_out the points need, a SLURM job array and a plain runner. The ensemble
 * runs the points of such a directory on members of the world communicator. No MPI here: the
 * directory is written by one process, and the ensemble talks through comm.h.
 */
#ifndef MPC_SWEEP_H
#define MPC_SWEEP_H

#include <stddef.h>

#include "comm.h"
#include "scene.h"
#include "sweep_scripts.h" /* the markers of a point directory */

/* The first line of points.tsv; the rows are ID, pNNNN, the overrides. */
#define SWEEP_POINTS_HEADER "id\tdirectory\toverrides"

/* Local (one process). Reads the sweep file sweep_path and writes directory dir, or refreshes it:
 * points already finished with the same scene and overrides are kept; a point directory that holds
 * a run of other settings is refused, and so is a point that could not run (nothing is written
 * then). mpcves is the program the scripts call. Prints what it wrote to stdout. Returns 0, or -1
 * with one line in err. */
int sweep_write(const char *sweep_path, const char *dir, const char *mpcves, char *err, size_t len);

/* Local. The checks besides the scene parser's that a point must pass to run on ranks ranks (the
 * split of the box, the run.target_error observables): 0, or -1 with the line in why. */
int sweep_check_point(const mpc_scene *sc, int ranks, char *why, size_t len);

/* The directory a sweep file gets without -o: its name without .sweep, in the current directory. */
void sweep_default_dir(const char *sweep_path, char *dir, size_t len);

/* The absolute path of the running program (for the scripts), or argv0 if unknown. Local. */
void sweep_program_path(const char *argv0, char *buf, size_t len);

/* Collective over world: `mpcves sweep SWEEP [-o DIR]` (rank 0 writes). Returns the exit code. */
int sweep_command(const mpc_comm *world, int argc, char **argv);

/* Collective over world: `mpcves ensemble SWEEP|DIR --ranks-per-member K [-o DIR]` (ensemble.c).
 * Returns the exit code: 0, or 1 when a point failed. */
int ensemble_command(const mpc_comm *world, int argc, char **argv);

#endif
