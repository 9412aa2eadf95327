#include "timers.h"

const char *const TIMER_NAMES[TIMER_COUNT] = {"membrane", "couple", "stream", "migrate", "bin", "collide", "observe",
                                              "output"};

void timers_report(const mpc_timers *t, MPI_Comm comm, double updates, FILE *out)
{
    int rank, size;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &size);
    double mn[TIMER_COUNT], mx[TIMER_COUNT], sum[TIMER_COUNT];
    MPI_Reduce(t->total, mn, TIMER_COUNT, MPI_DOUBLE, MPI_MIN, 0, comm);
    MPI_Reduce(t->total, mx, TIMER_COUNT, MPI_DOUBLE, MPI_MAX, 0, comm);
    MPI_Reduce(t->total, sum, TIMER_COUNT, MPI_DOUBLE, MPI_SUM, 0, comm);
    if (rank)
        return;
    double loop = 0;
    for (int k = 0; k < TIMER_COUNT; k++)
        loop += sum[k] / size;
    fprintf(out, "timers (%d rank%s)    min [s]    avg [s]    max [s]   share   updates/s/core\n", size,
            size > 1 ? "s" : "");
    for (int k = 0; k < TIMER_COUNT; k++) {
        double avg = sum[k] / size;
        double rate = avg > 0 ? updates / size / avg : 0;
        fprintf(out, "  %-16s %10.3f %10.3f %10.3f  %5.1f%%   %12.4g\n", TIMER_NAMES[k], mn[k], avg,
                mx[k], loop > 0 ? 100 * avg / loop : 0, rate);
    }
    fprintf(out, "  %-16s %10s %10.3f %10s  100.0%%   %12.4g\n", "loop", "", loop, "",
            loop > 0 ? updates / size / loop : 0);
}
