/* sim_internal.h — the state of a run, shared by the files of the driver: sim.c (the step loop),
 * setup.c (initial state, load balance), sample.c (observable physics and statistics), report.c
 * (banner, progress, summary), state.c (the checkpoint sections of the physical state) and
 * control.c (signals, time limit, checkpoint cadence). Not part of the public interface (sim.h).
 */
#ifndef MPC_SIM_INTERNAL_H
#define MPC_SIM_INTERNAL_H

#include "checkpoint.h"
#include "fields.h"
#include "observables.h"
#include "setup.h"
#include "sim.h"
#include "skipcells.h"
#include "stressstrip.h"
#include "vesicle.h"

/* Per-rank sums of a sample window, reduced to rank 0 at each sample. Each field is a row of the
 * window table in sample.c, which says how it is reduced and checkpointed. */
typedef struct {
    mpc_wall_momentum dp;       /* wall momentum of this window */
    mpc_wall_momentum dp_total; /* ... of the windows already sampled, for the momentum balance */
    mpc_temperature_sums tsum;
    double events;                /* the scattering events, in checkpoints (mpc_vesicle counts them) */
    double strip[STRIP_PARTS];    /* vesicle scenes: the stress strip's parts (stressstrip.h) */
    double *prof_mass, *prof_mom; /* per cell row */
} mpc_window;

/* The owner's window of the shape spectrum (vesicle scenes). */
typedef struct {
    mpc_modes *modes;
    int nmodes;
    double *a, *b;   /* this step's a_n, b_n (n = 0..nmax) */
    double *sum;     /* window sums of a_n^2, then b_n^2 */
    long count;      /* shapes in the window */
    double radius;   /* window sum of the mean radius */
    double stress;   /* window sum of the stresslet S_xy, every step */
    long stress_count;
    double eta_difference; /* eta_in - eta_out for the stresslet's contour term */
    double *pos;     /* bead positions [N_p][2] for the output */
} mpc_mode_window;

struct mpc_sim {
    mpc_scene sc;
    mpc_comm comm;
    int rank, size, verbose;
    int noverrides;               /* the command line's --set (and -o), for the "continue with" */
    char *const *overrides;       /* hint; the caller's, alive for the run */
    mpc_geometry geo;
    mpc_domain dom;
    mpc_solvent sol;
    mpc_cells cells;
    mpc_rng rng;
    mpc_collision rule;
    mpc_cell_scratch scratch;
    mpc_timers timers;
    long step, start_step; /* start_step: where this leg (run or restart) began */
    double wall_start;     /* when sim_create ran: run.max_hours counts from here */
    double t0, next_progress;
    int stages[TIMER_COUNT], nstages; /* the stages this scene runs, in order (sim.c) */
    double shift[2];                  /* this step's grid shift */
    mpc_stress_strip strip;           /* vesicle scenes: the stress strip of the coming step */
    long long box_wall_to_wall; /* see mpc_run_record (the same on every rank) */
    long long contour_as_box;   /* see mpc_run_record (the same on every rank) */

    /* Start values (every rank): the self-check compares the end with them. */
    long long n_start;
    double p_start[2], total_mass;

    mpc_window win;     /* this rank's sums */
    mpc_window win_sum; /* rank 0: their sums over the ranks at the last sample */
    double *reduce;     /* send and receive buffers of that reduction */
    mpc_observables obs;
    long long leaks_max;
    /* End-of-run means every rank can read (sim_profile, sim_mode_spectrum). */
    double *profile_mean, *mode_mean, *mode_err, radius_mean;
    char target_line[512]; /* rank 0: the target errors at the last check */
    long targets_checked_at; /* rank 0: the sample step of that check (-1: none yet) */
    int targets_met;         /* ... and its outcome */

    char run_id[17]; /* 16 hex digits, in the output and every checkpoint of the run (control.c) */

    /* Rank 0: the output file. */
    int have_output;
    mpc_h5md out;

    /* Flow fields (run.fields_every > 0 and an output file). */
    int have_fields;
    mpc_fields fields;
    char fields_file[600];

    /* Vesicle scenes only. */
    mpc_vesicle ves;
    mpc_mode_window mw;
    mpc_skipcells skipcells; /* who skips the collision, and the deferred cells */
};

/* setup.c (and setup.h) */
void setup_fill_solvent(mpc_sim *s);
void setup_total_momentum(const mpc_sim *s, double p[2]);

/* sample.c */
void sample_init(mpc_sim *s);
void sample_destroy(mpc_sim *s);
void sample_place_strip(mpc_sim *s); /* the stress strip around the beads as they are; local */
void sample_every_step(mpc_sim *s);  /* the stresslet on the owner, the stress strip's parts */
void sample_accumulate(mpc_sim *s); /* every profile_every steps */
void sample_take(mpc_sim *s);       /* collective, every sample_every steps */
void sample_save(mpc_sim *s, mpc_ckpt *ck);
void sample_load(mpc_sim *s, mpc_ckpt *ck);
void sample_summarize(mpc_sim *s, mpc_run_record *res, double seconds); /* collective */

/* state.c */
void state_save(mpc_sim *s, mpc_ckpt *ck);
void state_load(mpc_sim *s, mpc_ckpt *ck);

/* report.c (rank 0) */
void report_banner(const mpc_sim *s);
void report_progress(mpc_sim *s, double now);
void report_summary(const mpc_sim *s, const mpc_run_record *r);

/* control.c; a stop is for a signal (its number), or: */
enum { CONTROL_TIME_LIMIT = -1, CONTROL_TARGETS_MET = -2 };
int control_must_stop(mpc_sim *s, int *why); /* collective */
/* Collective. goal: the step the run is to reach (below it, the run stopped before its end). */
void control_checkpoint(mpc_sim *s, long goal);
void control_restart(mpc_sim *s, const char *path);
/* Collective, before anything is allocated or created: refuses a run whose files coincide (scene,
 * output, fields, XDMF, checkpoint, its .tmp, the restart file), whose output or checkpoint
 * directory takes no file, or whose output or checkpoint another run holds (PATH.lock); keeps a
 * disk reserve (OUTPUT.reserve, 1 MiB) that a failed write frees for the output's last flush;
 * then sets a new run id. */
void control_preflight(mpc_sim *s, const char *restart);
/* Local: the locks control_preflight took, and the disk reserve next to the output. */
void control_release_locks(void);
void control_report_stop(const mpc_sim *s, int why); /* rank 0 */

#endif
