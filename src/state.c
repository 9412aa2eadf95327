/* state.c — the physical state in checkpoints: the run's start values, the solvent particles, the
 * random streams and the membrane beads, each in its own section.
 *
 * On the ranks a checkpoint was written on, everything is restored as it was and the run continues
 * bitwise. On another number of ranks each rank keeps the particles of its (unshifted) columns, the
 * first step's migration settles the shift, and the random streams are reseeded from the seed and
 * the step: the continuation is then statistically, not bitwise, the same.
 */
#include <gsl/gsl_rng.h>
#include <math.h>
#include <string.h>

#include "error.h"
#include "sim_internal.h"

/* What a restored particle must be (a checkpoint's checksums catch damage, these a file that was
 * edited or written wrongly): finite, inside the box, of a species the scene has. */
enum { STATE_OK, STATE_NONFINITE, STATE_OUTSIDE, STATE_SPECIES, STATE_FAULTS };
static const char *const STATE_FAULT_TEXT[STATE_FAULTS] = {
    "", "holds a solvent particle with a non-finite position or velocity",
    "holds a solvent particle outside the box", "holds a solvent particle of a species this scene has not"};

static int state_particle_fault(const mpc_scene *sc, double x, double y, double vx, double vy,
                                int species)
{
    if (!isfinite(x) || !isfinite(y) || !isfinite(vx) || !isfinite(vy))
        return STATE_NONFINITE;
    if (x < 0 || x >= sc->cells_x || y < 0 || y > sc->cells_y)
        return STATE_OUTSIDE;
    if (species >= (sc->has_vesicle ? MPC_MAX_SPECIES : 1))
        return STATE_SPECIES;
    return STATE_OK;
}

/* Collective: refuses the checkpoint if any rank found a fault (the worst code names it). */
static void state_refuse_if(mpc_sim *s, mpc_ckpt *ck, int fault, const char *text)
{
    int worst = fault;
    comm_max_int(&s->comm, &worst, 1);
    if (worst)
        ckpt_refuse(ck, text ? text : STATE_FAULT_TEXT[worst]);
}

/* GSL's taus2 state is three words s1, s2, s3 below 2^32 whose top 31, 29 and 28 bits are the
 * generator's registers: all zero is a fixed point, which taus_set avoids by raising a seed below
 * 2, 8 or 16 (GSL rng/taus.c). */
static int state_rng_valid(const gsl_rng *r)
{
    if (strcmp(gsl_rng_name(r), "taus2") || gsl_rng_size(r) != 3 * sizeof(unsigned long))
        return 1; /* another generator: its checkpoint is refused by name (checkpoint.c) */
    const unsigned long *w = gsl_rng_state(r);
    return w[0] >= 2 && w[1] >= 8 && w[2] >= 16 && w[0] <= 0xffffffffUL && w[1] <= 0xffffffffUL &&
           w[2] <= 0xffffffffUL;
}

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
            int f = state_particle_fault(&s->sc, buf[i], buf[chunk + i], buf[2 * chunk + i],
                                         buf[3 * chunk + i], sp[i]);
            if (f) { /* every rank reads every chunk: all see it */
                free(buf);
                free(sp);
                ckpt_refuse(ck, STATE_FAULT_TEXT[f]);
            }
            int col = (int)buf[i];
            if (col >= s->dom.col0 && col < s->dom.col0 + s->dom.ncols)
                solvent_append(&s->sol, buf[i], buf[chunk + i], buf[2 * chunk + i],
                               buf[3 * chunk + i], sp[i]);
        }
    }
    free(buf);
    free(sp);
}

/* Whether every particle of this rank lies in its slab of columns, widened by one on each side
 * (periodic in x). */
static int slab_holds(const mpc_sim *s)
{
    const double lx = s->sc.cells_x, start = s->dom.col0 - 1.0, width = s->dom.ncols + 2.0;
    if (width >= lx)
        return 1;
    for (size_t i = 0; i < s->sol.n; i++) {
        double u = fmod(s->sol.x[i] - start + lx, lx);
        if (u >= width)
            return 0;
    }
    return 1;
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
    state_refuse_if(s, ck, total > MPC_MAX_PARTICLES || (double)total != start[0] ||
                               !(start[3] > 0) || !isfinite(start[1]) || !isfinite(start[2]),
                    "its particle count or start values do not match its solvent section");
    if (same) {
        size_t n = (size_t)counts[s->rank];
        state_refuse_if(s, ck, solvent_try_reserve(sol, n) != 0,
                        "holds more particles on one rank than fit in memory");
        ckpt_get_range(ck, "x", CKPT_DOUBLE, (size_t)offset, n, sol->x);
        ckpt_get_range(ck, "y", CKPT_DOUBLE, (size_t)offset, n, sol->y);
        ckpt_get_range(ck, "vx", CKPT_DOUBLE, (size_t)offset, n, sol->vx);
        ckpt_get_range(ck, "vy", CKPT_DOUBLE, (size_t)offset, n, sol->vy);
        ckpt_get_range(ck, "species", CKPT_UCHAR, (size_t)offset, n, sol->species);
        sol->n = n;
        int fault = STATE_OK;
        for (size_t i = 0; i < n && !fault; i++)
            fault = state_particle_fault(&s->sc, sol->x[i], sol->y[i], sol->vx[i], sol->vy[i],
                                         sol->species[i]);
        state_refuse_if(s, ck, fault, NULL);
    }
    /* The same number of ranks with another column split (a build with other load-balance
     * costs, say): a particle then lies outside this rank's slab, widened by the one column a
     * grid shift can move it, and every rank reloads by column instead. */
    if (same && comm_any(&s->comm, !slab_holds(s))) {
        sol->n = 0;
        load_redistributed(s, ck, (size_t)total);
    } else if (!same) {
        load_redistributed(s, ck, (size_t)total);
    }
    free(counts);

    ckpt_section(ck, "rng");
    if (same) {
        ckpt_get_row(ck, "local", CKPT_UCHAR, s->rank, gsl_rng_size(s->rng.local),
                     gsl_rng_state(s->rng.local));
        ckpt_get_root(ck, "shared", CKPT_UCHAR, gsl_rng_size(s->rng.shared),
                      gsl_rng_state(s->rng.shared));
        state_refuse_if(s, ck, !state_rng_valid(s->rng.local) || !state_rng_valid(s->rng.shared),
                        "holds a random generator state taus2 cannot be in (a zero register)");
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
    int fault = 0;
    for (int k = 0; k < 6; k++) {
        ckpt_get_root(ck, names[k], CKPT_DOUBLE, (size_t)m->n, arr[k]);
        for (int i = 0; i < m->n; i++)
            fault |= !isfinite(arr[k][i]);
    }
    state_refuse_if(s, ck, fault, "holds a membrane bead with a non-finite position, velocity or force");
    vesicle_share(&s->ves);
}
