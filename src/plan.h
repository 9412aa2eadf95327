/* plan.h — `mpcves bench` (a calibration of this machine) and `mpcves plan` (a scene's predicted
 * cost and error bars from that calibration). See plan.c for the models. */
#ifndef MPC_PLAN_H
#define MPC_PLAN_H

#include "comm.h"
#include "scene.h"

/* Collective: runs the built-in calibration scenes (about 30 s) on the ranks of c and writes the
 * calibration to path (rank 0). Returns the exit code. */
int plan_bench(const mpc_comm *c, const char *path);
/* Rank 0 prints the plan of scene sc on `ranks` ranks, with the run each "name:error" target of
 * targets needs. Without a file at calibration_path it predicts with built-in costs, unless
 * named_by ("--calibration", "MPCVES_CALIBRATION") named that path: then it is refused (a typo).
 * Returns the exit code (non-zero when the scene cannot run on that many ranks). */
int plan_print(const mpc_comm *c, const mpc_scene *sc, int ranks, int ntargets,
               char *const *targets, const char *calibration_path, const char *named_by);

#endif
