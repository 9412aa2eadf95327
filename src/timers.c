#include "timers.h"

const char *const TIMER_NAMES[TIMER_COUNT] = {"membrane", "handoff", "stream",  "migrate",
                                              "couple",   "bin",     "collide", "near",    "observe",
                                              "fields",   "output",  "checkpoint"};

void timers_report(const mpc_timers *t, const mpc_comm *c, const int *ids, int n, double updates,
                   FILE *out)
{
    double mn[TIMER_COUNT], mx[TIMER_COUNT], sum[TIMER_COUNT];
    comm_min_max_sum_root(c, t->total, TIMER_COUNT, mn, mx, sum);
    if (c->rank)
        return;
    const int size = c->size;
    double loop = 0;
    for (int i = 0; i < n; i++)
        loop += sum[ids[i]] / size;
    fprintf(out, "timers (%d rank%s)    min [s]    avg [s]    max [s]   share   updates/s/core\n", size,
            size > 1 ? "s" : "");
    for (int i = 0; i < n; i++) {
        int k = ids[i];
        double avg = sum[k] / size;
        double rate = avg > 0 ? updates / size / avg : 0;
        fprintf(out, "  %-16s %10.3f %10.3f %10.3f  %5.1f%%   %12.4g\n", TIMER_NAMES[k], mn[k], avg,
                mx[k], loop > 0 ? 100 * avg / loop : 0, rate);
    }
    fprintf(out, "  %-16s %10s %10.3f %10s  100.0%%   %12.4g\n", "loop", "", loop, "",
            loop > 0 ? updates / size / loop : 0);
}

void timers_average(const mpc_timers *t, const mpc_comm *c, double avg[TIMER_COUNT])
{
    for (int k = 0; k < TIMER_COUNT; k++)
        avg[k] = t->total[k];
    comm_sum_double(c, avg, TIMER_COUNT);
    for (int k = 0; k < TIMER_COUNT; k++)
        avg[k] /= c->size;
}
