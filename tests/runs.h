/* runs.h — a finished run in tests: its record and what it measured, kept past sim_destroy. */
#ifndef MPC_TEST_RUNS_H
#define MPC_TEST_RUNS_H

#include "sim.h"

typedef struct {
    mpc_run_record rec;
    mpc_obs_stat stat[OBS_COUNT][2]; /* components 0 and 1 of each observable */
} test_run;

/* Collective: runs sim to its end and keeps its record and statistics. */
static inline test_run test_run_sim(mpc_sim *sim)
{
    test_run r;
    sim_run(sim, &r.rec);
    for (int id = 0; id < OBS_COUNT; id++)
        for (int k = 0; k < 2; k++)
            r.stat[id][k] = sim_stat(sim, (mpc_obs_id)id, k);
    return r;
}

static inline double run_mean(const test_run *r, mpc_obs_id id, int k) { return r->stat[id][k].mean; }
static inline double run_error(const test_run *r, mpc_obs_id id, int k)
{
    return obs_whole_error(r->stat[id][k]);
}

#endif
