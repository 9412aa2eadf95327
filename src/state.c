/* state.c — the physical state in checkpoints: the run's start values, the solvent particles, the
 * random streams and the membrane beads, each in its own section.
 *
 * On the ranks a checkpoint was written on, everything is restored as it was and the run continues
 * bitwise. On another number of ranks each rank keeps the particles of its (unshifted) columns, the
 * first step's migration settles the shift, and the random streams are reseeded from the seed and
 * the step: the continuation is then statistically, not bitwise, the same.
 */
#include <gsl/gsl_rng.h>
#include <string.h>

#include "error.h"
#include "sim_internal.h"

void state_save(mpc_sim *s, mpc_ckpt *ck)
{
    ckpt_section(ck, "run");
    double start[4] = {(double)s->n_start, s->p_start[0], s->p_start[1], s->total_mass};
    ckpt_put_root(ck, "start", CKPT_DOUBLE, 4, start);

    const mpc_solvent *sol = &s->sol;
    ckpt_section(ck, "solvent");
    ckpt_put_concat(ck, "x", CKPT_DOUBLE, sol->n, sol->x);
    ckpt_put_concat(ck, "y", CKPT_DOUBLE, sol->n, sol->y);
    ckpt_put_concat(ck, "vx", CKPT_DOUBLE, sol->n, sol->vx);
    ckpt_put_concat(ck, "vy", CKPT_DOUBLE, sol->n, sol->vy);
    ckpt_put_concat(ck, "species", CKPT_UCHAR, sol->n, sol->species);

    ckpt_section(ck, "rng");
    ckpt_put_rows(ck, "local", CKPT_UCHAR, gsl_rng_size(s->rng.local), gsl_rng_state(s->rng.local));
    ckpt_put_root(ck, "shared", CKPT_UCHAR, gsl_rng_size(s->rng.shared),
                  gsl_rng_state(s->rng.shared));

    if (!s->sc.has_vesicle)
        return;
    const mpc_membrane *m = &s->ves.mem;
    ckpt_section(ck, "membrane");
    const double *arr[6] = {m->x, m->y, m->vx, m->vy, m->fx, m->fy};
    const char *names[6] = {"x", "y", "vx", "vy", "fx", "fy"};
    for (int k = 0; k < 6; k++)
        ckpt_put_root(ck, names[k], CKPT_DOUBLE, (size_t)m->n, arr[k]);
}

/* Another number of ranks: every rank reads the particles in chunks and keeps those of its
 * columns. */
static void load_redistributed(mpc_sim *s, mpc_ckpt *ck, size_t total)
{
    const size_t chunk = 1 << 20;
    double *buf = mpc_malloc(4 * chunk * sizeof(double));
    unsigned char *sp = mpc_malloc(chunk);
    for (size_t at = 0; at < total; at += chunk) {
        size_t n = total - at < chunk ? total - at : chunk;
        ckpt_get_range(ck, "x", CKPT_DOUBLE, at, n, buf);
        ckpt_get_range(ck, "y", CKPT_DOUBLE, at, n, buf + chunk);
        ckpt_get_range(ck, "vx", CKPT_DOUBLE, at, n, buf + 2 * chunk);
        ckpt_get_range(ck, "vy", CKPT_DOUBLE, at, n, buf + 3 * chunk);
        ckpt_get_range(ck, "species", CKPT_UCHAR, at, n, sp);
        for (size_t i = 0; i < n; i++) {
            int col = (int)buf[i];
            if (col >= s->dom.col0 && col < s->dom.col0 + s->dom.ncols)
                solvent_append(&s->sol, buf[i], buf[chunk + i], buf[2 * chunk + i],
                               buf[3 * chunk + i], sp[i]);
        }
    }
    free(buf);
    free(sp);
}

void state_load(mpc_sim *s, mpc_ckpt *ck)
{
    const int same = ckpt_same_ranks(ck), P = ckpt_ranks(ck);
    ckpt_section(ck, "run");
    double start[4];
    ckpt_get_root(ck, "start", CKPT_DOUBLE, 4, start);
    s->n_start = (long long)start[0];
    s->p_start[0] = start[1];
    s->p_start[1] = start[2];
    s->total_mass = start[3];
    s->step = ckpt_step(ck);

    ckpt_section(ck, "solvent");
    long long *counts = mpc_malloc((size_t)P * sizeof *counts), total = 0, offset = 0;
    ckpt_concat_counts(ck, "x", counts);
    for (int k = 0; k < P; k++) {
        if (k < s->rank)
            offset += counts[k];
        total += counts[k];
    }
    mpc_solvent *sol = &s->sol;
    sol->n = 0;
    if (same) {
        size_t n = (size_t)counts[s->rank];
        solvent_reserve(sol, n);
        ckpt_get_range(ck, "x", CKPT_DOUBLE, (size_t)offset, n, sol->x);
        ckpt_get_range(ck, "y", CKPT_DOUBLE, (size_t)offset, n, sol->y);
        ckpt_get_range(ck, "vx", CKPT_DOUBLE, (size_t)offset, n, sol->vx);
        ckpt_get_range(ck, "vy", CKPT_DOUBLE, (size_t)offset, n, sol->vy);
        ckpt_get_range(ck, "species", CKPT_UCHAR, (size_t)offset, n, sol->species);
        sol->n = n;
    } else {
        load_redistributed(s, ck, (size_t)total);
    }
    free(counts);

    ckpt_section(ck, "rng");
    if (same) {
        ckpt_get_row(ck, "local", CKPT_UCHAR, s->rank, gsl_rng_size(s->rng.local),
                     gsl_rng_state(s->rng.local));
        ckpt_get_root(ck, "shared", CKPT_UCHAR, gsl_rng_size(s->rng.shared),
                      gsl_rng_state(s->rng.shared));
    } else {
        rng_destroy(&s->rng);
        rng_init(&s->rng, (unsigned long)s->sc.seed ^ (unsigned long)(s->step * 2654435761ULL),
                 s->rank);
    }

    if (!s->sc.has_vesicle)
        return;
    mpc_membrane *m = &s->ves.mem;
    ckpt_section(ck, "membrane");
    double *arr[6] = {m->x, m->y, m->vx, m->vy, m->fx, m->fy};
    const char *names[6] = {"x", "y", "vx", "vy", "fx", "fy"};
    for (int k = 0; k < 6; k++)
        ckpt_get_root(ck, names[k], CKPT_DOUBLE, (size_t)m->n, arr[k]);
    vesicle_share(&s->ves);
}
