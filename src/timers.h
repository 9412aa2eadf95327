/* timers.h — per-stage wall-clock timers (MPI_Wtime), reported min/avg/max over ranks. */
#ifndef MPC_TIMERS_H
#define MPC_TIMERS_H

#include <mpi.h>
#include <stdio.h>

typedef enum {
    TIMER_MEMBRANE,
    TIMER_COUPLE,
    TIMER_STREAM,
    TIMER_MIGRATE,
    TIMER_BIN,
    TIMER_COLLIDE,
    TIMER_OBSERVE,
    TIMER_OUTPUT,
    TIMER_COUNT
} mpc_timer_id;

typedef struct {
    double total[TIMER_COUNT];
    double started[TIMER_COUNT];
} mpc_timers;

extern const char *const TIMER_NAMES[TIMER_COUNT];

static inline void timer_start(mpc_timers *t, mpc_timer_id id) { t->started[id] = MPI_Wtime(); }
static inline void timer_stop(mpc_timers *t, mpc_timer_id id)
{
    t->total[id] += MPI_Wtime() - t->started[id];
}

/* Collective. Rank 0 prints a table: per stage min/avg/max seconds over ranks, share of the loop,
 * and particle updates per second per core (updates = particles x steps over all ranks). */
void timers_report(const mpc_timers *t, MPI_Comm comm, double updates, FILE *out);

#endif
