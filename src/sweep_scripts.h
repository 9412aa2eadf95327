/* sweep_scripts.h — the job scripts of a sweep directory (docs/sweeps.md): run_point.sh and
 * run_ref.sh (one point or reference, with its claim), the SLURM job arrays slurm.sh and
 * refs.slurm, submit.sh, and the plain runner run_all.sh. Local (one process), no MPI.
 *
 * The scripts hold paths single-quoted, so that no character of them is run, and are written
 * through a rename, so that a runner executing one keeps its old text.
 */
#ifndef MPC_SWEEP_SCRIPTS_H
#define MPC_SWEEP_SCRIPTS_H

#include <stddef.h>

/* Markers a point's directory holds (besides scene.ini, point.args, out.h5, out.ckpt.h5, run.log):
 * "done" when a run ended with exit 0 and did not stop early for a signal or run.max_hours,
 * "failed" (with the reason) when its last attempt failed, "claim" while an ensemble or
 * run_point.sh runs it. A claim is created with O_EXCL (noclobber in the script) and holds one
 * line "RUNNER on HOST, pid PID[, slurm job J restart R]": a claim whose process is gone from
 * this host, or that an earlier run of this SLURM job left (a requeue), is stale and taken over. */
#define SWEEP_DONE "done"
#define SWEEP_FAILED "failed"
#define SWEEP_CLAIM "claim"
/* The line `mpcves run` prints when it stops with a checkpoint to continue from (control.c). */
#define SWEEP_STOPPED_LINE "stopped at step "

/* The [sweep] settings the scripts carry. */
typedef struct {
    int ranks;              /* ranks per run: run_all.sh's default, the array tasks' --ntasks */
    double time_limit;      /* hours per job; 0: no limit */
    double reference_error; /* the references' --target-error; 0: mpcves reference's own */
    const char *launcher;   /* the SLURM scripts' command that starts the ranks */
} sweep_settings;

/* Writes the scripts into the sweep directory dir for npoints points and nrefs references;
 * mpcves is the program they call. 0, or -1 with one line in err. */
int sweep_write_scripts(const char *dir, const sweep_settings *sp, int npoints, int nrefs,
                        const char *mpcves, char *err, size_t errlen);

#endif
