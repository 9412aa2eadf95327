/* control.c — run control: signals, the wall-clock limit, and when checkpoints are written and
 * read. SIGUSR1 / SIGTERM (SLURM: --signal=USR1@120, or scancel) finish the step, write a
 * checkpoint and exit 0; run.max_hours does the same before the job's time is up. */
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>

#include "error.h"
#include "rng.h"
#include "sim_internal.h"

static volatile sig_atomic_t stop_signal = 0;

void sim_request_stop(int signal_number) { stop_signal = signal_number; }

/* The limit keeps a margin of 5 % (at most a minute) for the checkpoint. */
/* why: the signal, CONTROL_TIME_LIMIT or CONTROL_TARGETS_MET. */
int control_must_stop(mpc_sim *s, int *why)
{
    int flags[3] = {stop_signal, 0, 0};
    double limit = s->sc.max_hours * 3600.0;
    if (limit > 0 && s->rank == 0) {
        double margin = fmin(60.0, 0.05 * limit);
        flags[1] = comm_time() - s->wall_start > limit - margin;
    }
    if (s->rank == 0 && s->obs.ntargets && s->step >= s->sc.min_steps)
        flags[2] = obs_targets_met(&s->obs, s->target_line, sizeof s->target_line);
    comm_max_int(&s->comm, flags, 3);
    *why = flags[0] ? flags[0] : flags[1] ? CONTROL_TIME_LIMIT : CONTROL_TARGETS_MET;
    return flags[0] || flags[1] || flags[2];
}

void control_report_stop(const mpc_sim *s, int why)
{
    const mpc_scene *sc = &s->sc;
    if (why == CONTROL_TARGETS_MET) {
        printf("target errors reached at step %ld of %ld (%s); checkpoint %s\n", s->step, sc->steps,
               s->target_line, sc->checkpoint);
        return;
    }
    printf("stopped at step %ld of %ld (%s); checkpoint %s; continue with: mpcves run %s "
           "--restart %s\n",
           s->step, sc->steps,
           why == SIGTERM ? "SIGTERM" : why == SIGUSR1 ? "SIGUSR1" : why > 0 ? "signal" : "run.max_hours",
           sc->checkpoint, sc->path, sc->checkpoint);
}

/* The flow-field window: each rank its own, padded to the widest slab (with the window count). */
static void fields_save(mpc_sim *s, mpc_ckpt *ck)
{
    int mine = fields_acc_len(&s->fields), widest = mine;
    comm_max_int(&s->comm, &widest, 1);
    double *fa = mpc_calloc((size_t)widest + 1, sizeof *fa);
    memcpy(fa, s->fields.acc, (size_t)mine * sizeof *fa);
    fa[widest] = (double)s->fields.windows;
    ckpt_section(ck, "fields");
    ckpt_put_rows(ck, "window", CKPT_DOUBLE, (size_t)widest + 1, fa);
    free(fa);
}

/* The fields file continues at the checkpoint's slice; its window is restored on the same ranks
 * and restarted otherwise. */
static void fields_load(mpc_sim *s, mpc_ckpt *ck)
{
    fields_open(&s->fields, &s->comm, &s->sc, &s->dom, s->fields_file,
                ckpt_step(ck) / s->sc.fields_every);
    if (!ckpt_same_ranks(ck))
        return;
    int mine = fields_acc_len(&s->fields), widest = mine;
    comm_max_int(&s->comm, &widest, 1);
    double *fa = mpc_malloc(((size_t)widest + 1) * sizeof *fa);
    ckpt_section(ck, "fields");
    ckpt_get_row(ck, "window", CKPT_DOUBLE, s->rank, (size_t)widest + 1, fa);
    memcpy(s->fields.acc, fa, (size_t)mine * sizeof *fa);
    s->fields.windows = (long)fa[widest];
    free(fa);
}

void control_checkpoint(mpc_sim *s)
{
    if (!strcmp(s->sc.checkpoint, "none"))
        return;
    timer_start(&s->timers, TIMER_CHECKPOINT);
    if (s->rank == 0 && s->have_output)
        h5md_flush(&s->out);
    mpc_ckpt *ck = ckpt_create(&s->comm, s->sc.checkpoint, &s->sc, s->step, rng_generator_name());
    state_save(s, ck);
    sample_save(s, ck);
    if (s->have_fields)
        fields_save(s, ck);
    ckpt_commit(&ck);
    timer_stop(&s->timers, TIMER_CHECKPOINT);
}

void control_restart(mpc_sim *s, const char *path)
{
    mpc_ckpt *ck = ckpt_open(&s->comm, path, &s->sc, rng_generator_name());
    state_load(s, ck);
    sample_load(s, ck);
    if (s->have_fields)
        fields_load(s, ck);
    if (s->rank == 0 && s->verbose)
        printf("restarted from %s at step %ld%s\n", path, ckpt_step(ck),
               ckpt_same_ranks(ck)
                   ? " (same ranks: the run continues bitwise)"
                   : "; written on another number of ranks: particles redistributed and random "
                     "streams reseeded, so the continuation is statistically, not bitwise, the same");
    ckpt_close(&ck);
}
