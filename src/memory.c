/* memory.c — what a scene needs in memory (see memory.h). */
#include "memory.h"

#include <math.h>
#include <stdio.h>
#include <unistd.h>

#include "observables.h"

/* Bytes per particle on a rank: x, y, vx, vy, species (solvent.c) and order, cell, rx, ry (cells.c),
 * each with the 1/4 growth margin the arrays are given, plus the skip flag with a vesicle. */
static double bytes_per_particle(const mpc_scene *sc)
{
    double b = (4 * sizeof(double) + 1) + (sizeof(size_t) + sizeof(int) + 2 * sizeof(double));
    if (sc->has_vesicle)
        b += 1;
    return 1.25 * b;
}

double memory_estimate(const mpc_scene *sc, int ranks)
{
    if (ranks < 1)
        ranks = 1;
    double cols = ceil((double)sc->cells_x / ranks) + (ranks > 1 ? 1 : 0);
    if (cols > sc->cells_x)
        cols = sc->cells_x;
    double ly = sc->cells_y, groups = sc->has_vesicle ? 2 : 1;
    double particles = sc->density * cols * ly;
    double per_cell = sizeof(size_t);                       /* cells.c start[] */
    if (sc->fields_every)
        per_cell += 4 * groups * sizeof(double) + 3 * groups * sizeof(float); /* fields.c */
    double cells = cols * (ly + 2);
    /* rank 0 keeps every sample of the kept series (the registry's); series double when full,
     * so up to 2x */
    double samples = (double)sc->steps / (double)sc->sample_every;
    double per_sample = obs_kept_per_sample(sc) * (double)sizeof(double);
    double membrane = sc->has_vesicle ? (double)sc->beads * 40 * sizeof(double) : 0;
    return particles * bytes_per_particle(sc) + cells * per_cell + 2 * samples * per_sample +
           membrane + MPC_RANK_OVERHEAD;
}

double memory_physical(void)
{
    long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGE_SIZE);
    return pages > 0 && size > 0 ? (double)pages * (double)size : 0;
}

int memory_check(const mpc_scene *sc, int ranks, int ranks_here, double phys, char *err,
                       size_t len)
{
    if (ranks_here < 1)
        ranks_here = 1;
    double per_rank = memory_estimate(sc, ranks), need = per_rank * ranks_here;
    if (!(phys > 0) || need <= phys)
        return 0;
    /* most of it rank 0's samples, which no number of ranks can spread: say so */
    double samples = (double)sc->steps / (double)sc->sample_every;
    double kept = 2 * samples * obs_kept_per_sample(sc) * sizeof(double);
    if (kept > 0.5 * per_rank) {
        snprintf(err, len, "[run] steps = %ld with sample_every = %ld keeps %.4g samples in rank 0's "
                           "memory, about %.3g GiB, more than this machine's %.3g GiB; raise "
                           "run.sample_every or split the run (run.steps, --restart)", sc->steps,
                 sc->sample_every, samples, kept / 1073741824.0, phys / 1073741824.0);
        return -1;
    }
    double cols = ceil((double)sc->cells_x / (ranks > 0 ? ranks : 1));
    snprintf(err, len,
             "the scene needs about %.3g GiB per rank on %d rank%s (%.4g particles x %.0f bytes, %.4g "
             "samples kept in memory, %.0f MiB fixed), %.3g GiB for the %d rank%s on this machine, "
             "which has %.3g GiB; use a smaller box, density or run.steps/run.sample_every, or more "
             "machines",
             per_rank / 1073741824.0, ranks, ranks > 1 ? "s" : "",
             sc->density * cols * sc->cells_y, bytes_per_particle(sc),
             (double)sc->steps / (double)sc->sample_every, MPC_RANK_OVERHEAD / 1048576.0,
             need / 1073741824.0, ranks_here, ranks_here > 1 ? "s" : "", phys / 1073741824.0);
    return -1;
}
