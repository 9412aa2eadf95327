/* timers.h — per-stage wall-clock timers, reported min/avg/max over ranks. One timer per stage of
 * the step (sim.c builds the list of stages a scene runs), plus the checkpoints. */
#ifndef MPC_TIMERS_H
#define MPC_TIMERS_H

#include <stdio.h>

#include "comm.h"

typedef enum {
    TIMER_MEMBRANE,   /* the owner's Verlet substeps */
    TIMER_HANDOFF,    /* beads (and, normal coupling, the returned particles) from the owner */
    TIMER_STREAM,
    TIMER_MIGRATE,    /* grid shift and migration to the owner of the shifted column */
    TIMER_COUPLE,     /* solvent-bead scattering */
    TIMER_BIN,
    TIMER_COLLIDE,
    TIMER_NEAR,       /* the cells near the membrane, binned and collided after the owner's return */
    TIMER_OBSERVE,    /* accumulating and sampling the observables */
    TIMER_FIELDS,
    TIMER_OUTPUT,     /* flushing the output, progress lines */
    TIMER_CHECKPOINT,
    TIMER_COUNT
} mpc_timer_id;

typedef struct {
    double total[TIMER_COUNT];
    double started[TIMER_COUNT];
} mpc_timers;

extern const char *const TIMER_NAMES[TIMER_COUNT];

static inline void timer_start(mpc_timers *t, mpc_timer_id id) { t->started[id] = comm_time(); }
static inline void timer_stop(mpc_timers *t, mpc_timer_id id)
{
    t->total[id] += comm_time() - t->started[id];
}

/* Collective. The mean over ranks of each timer, on every rank. */
void timers_average(const mpc_timers *t, const mpc_comm *c, double avg[TIMER_COUNT]);

/* Collective. Rank 0 prints a table of the n timers in ids: per stage min/avg/max seconds over
 * ranks, share of the loop, and particle updates per second per core (updates = particles x steps
 * over all ranks). */
void timers_report(const mpc_timers *t, const mpc_comm *c, const int *ids, int n, double updates,
                   FILE *out);

#endif
