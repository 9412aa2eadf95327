/* sample.c — what the observables are, physically, and their statistics.
 *
 * The wall momentum is summed every step (by stream and collide), the velocity profile and the
 * temperature every profile_every steps, all locally; once per sample window the sums are reduced
 * to rank 0, which turns them into the registry's values (observables.h), so that nothing measured
 * is thrown away and observing costs a few additions per step. The vesicle's shape is measured on
 * rank 0, its owner.
 *
 * Why it is over 400 lines: the observables' physics, their window sums in checkpoints and the
 * end-of-run results read the same window state; the checkpoint sections could move beside
 * state.c.
 */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "error.h"
#include "sim_internal.h"
#include "stresslet.h"
#include "stressstrip.h"

/* Rows next to each wall left out of the profile fits: the no-slip layer is a cell or two thick. */
#define FIT_SKIP_ROWS 2

/* The window table: the sums the stages keep, from which rank 0 derives observables (the wall
 * stress, viscosity and eta_I from the wall momentum, the temperature, the profile and its fits, the
 * strip's stress). Each row is a field of mpc_window, its doubles at offset (a fixed count) or behind
 * the pointer at offset (count 0: one per cell row). A row is summed over the window (reduced to
 * rank 0 at each sample, kept in checkpoints, then cleared) or over the run (kept in checkpoints
 * only). The reduction and the checkpoint's window row hold the rows in the table's order. An
 * observable that is itself a sum over ranks at the sample needs no row: the registry reduces it
 * (observables.h), and sample_locals fills its local value. */
typedef enum { OVER_WINDOW, OVER_RUN } win_span;
typedef struct {
    size_t offset;
    int count;
    win_span span;
} win_row;

#define ROW(field, count, span) {offsetof(mpc_window, field), count, span}
static const win_row WINDOW[] = {
    ROW(dp, 4, OVER_WINDOW),       /* wall momentum (bottom x, y, top x, y) */
    ROW(dp_total, 4, OVER_RUN),    /* ... of the sampled windows */
    ROW(tsum, 2, OVER_WINDOW),     /* thermal energy, degrees of freedom */
    ROW(events, 1, OVER_RUN),      /* scattering events */
    ROW(strip, STRIP_PARTS, OVER_WINDOW),
    ROW(prof_mass, 0, OVER_WINDOW),
    ROW(prof_mom, 0, OVER_WINDOW),
};
#undef ROW
#define WINDOW_ROWS (sizeof WINDOW / sizeof WINDOW[0])
_Static_assert(sizeof(mpc_wall_momentum) == 4 * sizeof(double), "wall momentum: 4 doubles");
_Static_assert(sizeof(mpc_temperature_sums) == 2 * sizeof(double), "temperature sums: 2 doubles");

/* A row's doubles in w (read and written with memcpy: some rows are structs of doubles). */
static void *row_at(const mpc_window *w, const win_row *r)
{
    char *at = (char *)w + r->offset;
    return r->count ? (void *)at : (void *)*(double **)at;
}

static size_t row_len(const win_row *r, const mpc_sim *s)
{
    return (size_t)(r->count ? r->count : s->sc.cells_y);
}

/* Whether a row is in the reduction (saved 0) or in the checkpoint (saved 1). */
static int row_in(const win_row *r, int saved)
{
    return saved || r->span != OVER_RUN;
}

/* Copies w's rows of the reduction or the checkpoint (saved) into a, from a, or adds a to them;
 * a NULL: only counts them. Returns the doubles. */
typedef enum { TO_BUFFER, FROM_BUFFER, ADD_FROM_BUFFER } win_copy;
static size_t window_copy(const mpc_sim *s, mpc_window *w, int saved, double *a, win_copy how)
{
    size_t k = 0;
    for (size_t i = 0; i < WINDOW_ROWS; i++) {
        const win_row *r = &WINDOW[i];
        if (!row_in(r, saved))
            continue;
        size_t n = row_len(r, s);
        if (a) {
            double v[n];
            memcpy(v, row_at(w, r), n * sizeof(double));
            for (size_t j = 0; j < n; j++)
                if (how == TO_BUFFER)
                    a[k + j] = v[j];
                else
                    v[j] = how == ADD_FROM_BUFFER ? v[j] + a[k + j] : a[k + j];
            if (how != TO_BUFFER)
                memcpy(row_at(w, r), v, n * sizeof(double));
        }
        k += n;
    }
    return k;
}

/* Clears the rows summed over the window, after a sample. */
static void window_clear(const mpc_sim *s, mpc_window *w)
{
    for (size_t i = 0; i < WINDOW_ROWS; i++)
        if (WINDOW[i].span == OVER_WINDOW)
            memset(row_at(w, &WINDOW[i]), 0, row_len(&WINDOW[i], s) * sizeof(double));
}

void sample_init(mpc_sim *s)
{
    const mpc_scene *sc = &s->sc;
    int ly = sc->cells_y;
    mpc_window *w[2] = {&s->win, &s->win_sum};
    for (int k = 0; k < 2; k++) {
        w[k]->prof_mass = mpc_calloc((size_t)ly, sizeof(double));
        w[k]->prof_mom = mpc_calloc((size_t)ly, sizeof(double));
    }
    int nmodes = obs_nmodes(sc);
    obs_init(&s->obs, sc, nmodes);
    size_t reduced = window_copy(s, &s->win, 0, NULL, TO_BUFFER) + obs_locals_pack(&s->obs, NULL);
    s->reduce = mpc_calloc(2 * reduced, sizeof(double));
    if (sc->has_vesicle) {
        mpc_mode_window *mw = &s->mw;
        mw->nmodes = nmodes;
        size_t nm = (size_t)nmodes + 1;
        mw->a = mpc_calloc(nm, sizeof(double));
        mw->b = mpc_calloc(nm, sizeof(double));
        mw->sum = mpc_calloc(2 * nm, sizeof(double));
        mw->pos = mpc_malloc(2 * (size_t)sc->beads * sizeof(double));
        if (s->rank == s->ves.owner)
            mw->modes = modes_create(sc->beads, nmodes);
        /* eta_in at this dt: the outer viscosity scaled as the formula scales with the mass */
        mw->eta_difference =
            sc->derived.eta_out * (scene_formula_viscosity(sc, sc->derived.dt, sc->viscosity_contrast) /
                               scene_formula_viscosity(sc, sc->derived.dt, 1.0) - 1.0);
        s->mode_mean = mpc_calloc(nm, sizeof(double));
        s->mode_err = mpc_calloc(nm, sizeof(double));
    }
    s->profile_mean = mpc_calloc((size_t)ly, sizeof(double));
}

void sample_destroy(mpc_sim *s)
{
    mpc_window *w[2] = {&s->win, &s->win_sum};
    for (int k = 0; k < 2; k++) {
        free(w[k]->prof_mass);
        free(w[k]->prof_mom);
    }
    free(s->reduce);
    mpc_mode_window *mw = &s->mw;
    modes_destroy(&mw->modes);
    free(mw->a);
    free(mw->b);
    free(mw->sum);
    free(mw->pos);
    free(s->mode_mean);
    free(s->mode_err);
    free(s->profile_mean);
    obs_destroy(&s->obs);
}

/* Owner: adds the current shape's a_n^2, b_n^2 to the window sums. */
static void accumulate_modes(mpc_sim *s)
{
    mpc_mode_window *mw = &s->mw;
    double R = modes_compute(mw->modes, &s->ves.mem, mw->a, mw->b);
    int nm = mw->nmodes + 1;
    for (int q = 0; q < nm; q++) {
        mw->sum[q] += mw->a[q] * mw->a[q];
        mw->sum[nm + q] += mw->b[q] * mw->b[q];
    }
    mw->count++;
    mw->radius += R;
}

void sample_place_strip(mpc_sim *s)
{
    const mpc_scene *sc = &s->sc;
    const mpc_membrane *m = &s->ves.mem;
    stress_strip_around(&s->strip, m->n, m->x, m->y, sc->strip_margin, sc->strip_ramp, sc->cells_x,
                        sc->walls_enabled ? sc->cells_y : 0, (mpc_strip_region)sc->strip_region, sc->derived.dt);
}

/* Every rank: the parts of the stress strip's stress this step. The step's collisions, events and
 * broken flights used the strip placed at the end of the last step; the particles' kinetic and
 * velocity terms (for the flights of the next step) and the membrane's use the one placed now. */
static void sample_strip(mpc_sim *s, const mpc_stresslet *p)
{
    const mpc_scene *sc = &s->sc;
    mpc_vesicle *v = &s->ves;
    double *part = s->win.strip;
    part[STRIP_EVENTS] += v->counts.virial / sc->derived.dt;
    part[STRIP_CORRECTIONS] += v->near_kinetic;
    v->counts.virial = v->near_kinetic = 0;
    sample_place_strip(s);
    if (sc->strip_region != STRIP_REGION_STRIP)
        s->box_wall_to_wall += s->strip.full_y;
    if (sc->strip_region == STRIP_REGION_CONTOUR)
        s->contour_as_box += !s->strip.full_y && !s->strip.contour;
    stress_strip_particles(&s->strip, &s->sol, sc->derived.eta_out, sc->bulk_slope, sc->density, part);
    if (p) { /* the owner: the membrane, and the walls' part of the velocity term */
        part[STRIP_MEMBRANE] += stresslet_strip_part(p);
        part[STRIP_VISCOUS] -= sc->derived.eta_out * 2 * sc->derived.wall_velocity * stress_strip_width(&s->strip);
    }
}

void sample_every_step(mpc_sim *s)
{
    if (!s->sc.has_vesicle)
        return;
    int owner = s->rank == s->ves.owner;
    mpc_stresslet p;
    if (owner) {
        p = stresslet_parts(&s->ves.mem);
        s->mw.stress += stresslet_xy(&p, s->mw.eta_difference);
        s->mw.stress_count++;
    }
    sample_strip(s, owner ? &p : NULL);
}

void sample_accumulate(mpc_sim *s)
{
    const mpc_solvent *sol = &s->sol;
    int ly = s->sc.cells_y;
    for (size_t i = 0; i < sol->n; i++) {
        int row = (int)sol->y[i];
        row = row < 0 ? 0 : row >= ly ? ly - 1 : row;
        double m = sol->mass[sol->species[i]];
        s->win.prof_mass[row] += m;
        s->win.prof_mom[row] += m * sol->vx[i];
    }
    if (s->sc.has_vesicle && s->rank == s->ves.owner)
        accumulate_modes(s);
}

/* Rank 0: the strip's observables from the reduced window's parts. */
static void sample_strip_observables(mpc_sim *s, const double *part)
{
    const mpc_scene *sc = &s->sc;
    double v[STRIP_PARTS], total = 0;
    for (int k = 0; k < STRIP_PARTS; k++)
        total += v[k] = part[k] / (double)sc->sample_every;
    obs_set(&s->obs, OBS_STRIP_STRESS, v);
    obs_set1(&s->obs, OBS_ETA_INTRINSIC_STRIP,
             sc->derived.gamma_dot != 0 ? total / (sc->derived.eta_out * sc->derived.gamma_dot * sc->derived.s0) : NAN);
}

/* Rank 0 (the owner): the vesicle's observables at this step and the window's spectrum. */
static void sample_vesicle(mpc_sim *s, double eta)
{
    const mpc_scene *sc = &s->sc;
    const mpc_membrane *m = &s->ves.mem;
    mpc_observables *o = &s->obs;
    mpc_mode_window *mw = &s->mw;
    mpc_shape sh;
    membrane_shape(m, &sh);
    double vcx = 0, vcy = 0, kin = 0, bvar = 0;
    for (int i = 0; i < m->n; i++) {
        vcx += m->vx[i] / m->n;
        vcy += m->vy[i] / m->n;
    }
    for (int i = 0; i < m->n; i++) {
        double dx = m->vx[i] - vcx, dy = m->vy[i] - vcy;
        kin += m->mass * (dx * dx + dy * dy);
        int im = i ? i - 1 : m->n - 1;
        double b = hypot(m->x[i] - m->x[im], m->y[i] - m->y[im]) - m->r0;
        bvar += b * b / m->n;
    }
    int nm = mw->nmodes + 1;
    for (int k = 0; k < 2 * nm; k++)
        mw->sum[k] /= mw->count ? (double)mw->count : 1.0;
    double gyr[2] = {sh.big, sh.small}, com[2] = {sh.cx, sh.cy};
    obs_set1(o, OBS_ETA_INTRINSIC, (eta - sc->derived.eta_out) / (sc->derived.eta_out * sc->derived.phi));
    double sxy = mw->stress_count ? mw->stress / (double)mw->stress_count : NAN;
    obs_set1(o, OBS_STRESSLET, sxy);
    obs_set1(o, OBS_ETA_INTRINSIC_STRESSLET,
             sc->derived.gamma_dot != 0 ? sxy / (sc->derived.eta_out * sc->derived.gamma_dot * sc->derived.s0) : NAN);
    obs_set1(o, OBS_INCLINATION, sh.theta);
    obs_set(o, OBS_GYRATION, gyr);
    obs_set1(o, OBS_ASPHERICITY, sh.asphericity);
    obs_set(o, OBS_CENTER_OF_MASS, com);
    obs_set(o, OBS_CENTER_VELOCITY, (const double[2]){vcx, vcy});
    obs_set1(o, OBS_MEMBRANE_ROTATION, membrane_rotation(m));
    obs_set1(o, OBS_AREA, sh.area);
    obs_set1(o, OBS_AREA_ERROR, sh.area / sc->derived.s0 - 1);
    obs_set1(o, OBS_LENGTH, sh.length);
    obs_set1(o, OBS_LENGTH_ERROR, sh.length / sc->derived.l0 - 1);
    obs_set1(o, OBS_MEMBRANE_TEMPERATURE, kin / (2.0 * (m->n - 1)));
    obs_set1(o, OBS_BOND_VARIANCE, bvar);
    obs_set(o, OBS_MODE_SPECTRUM, mw->sum);
    double *power = o->value[OBS_MODE_POWER];
    for (int q = 0; q < nm; q++)
        power[q] = 0.5 * (mw->sum[q] + mw->sum[nm + q]);
    obs_set1(o, OBS_MODE_RADIUS, mw->count ? mw->radius / mw->count : NAN);
    for (int i = 0; i < m->n; i++) {
        mw->pos[2 * i] = m->x[i];
        mw->pos[2 * i + 1] = m->y[i];
    }
    obs_set(o, OBS_MEMBRANE_POSITION, mw->pos);
    long long leaks = (long long)o->value[OBS_LEAKS][0];
    if (leaks > s->leaks_max)
        s->leaks_max = leaks;
    memset(mw->sum, 0, 2 * (size_t)nm * sizeof(double));
    mw->count = 0;
    mw->radius = 0;
    mw->stress = 0;
    mw->stress_count = 0;
}

/* Bounds of a ring that is still a vesicle. The shipped vesicle demo (20000 steps, sampled every
 * 50) keeps |S/S0 - 1| <= 2.2e-2 and every bond within [0.74, 1.28] r0, paper_S0.80_k6.58 (3000
 * steps) 7.7e-3 and [0.72, 1.26] r0, both with a bond standard deviation of 0.058 r0: an area off
 * by half (20 times the largest seen), or a bond below 0.2 r0 (beads nearly on top of each other,
 * 9 deviations down) or above 3 r0 (a gap solvent particles pass through, 30 up) is no fluctuation
 * but a ring that collapsed, tangled or blew up (too large a dt, too soft a membrane). */
#define SAMPLE_MAX_AREA_ERROR 0.5
#define SAMPLE_MIN_BOND 0.2
#define SAMPLE_MAX_BOND 3.0

/* The owner: 0 if the ring is still a vesicle, else writes one line into msg. */
static int sample_ring_fault(const mpc_sim *s, char *msg, size_t len)
{
    const mpc_membrane *m = &s->ves.mem;
    const double r0 = m->r0;
    for (int i = 0; i < m->n; i++) {
        int im = i ? i - 1 : m->n - 1;
        if (!isfinite(m->x[i]) || !isfinite(m->y[i])) {
            snprintf(msg, len, "bead %d has a non-finite position", i);
            return -1;
        }
        double b = hypot(m->x[i] - m->x[im], m->y[i] - m->y[im]);
        if (!(b > SAMPLE_MIN_BOND * r0 && b < SAMPLE_MAX_BOND * r0)) {
            snprintf(msg, len, "the bond %d-%d has length %.3g r0, outside (%.1f, %.1f) r0", im, i,
                     b / r0, SAMPLE_MIN_BOND, SAMPLE_MAX_BOND);
            return -1;
        }
    }
    mpc_shape sh;
    membrane_shape(m, &sh);
    double err = sh.area / s->sc.derived.s0 - 1;
    if (!(fabs(err) <= SAMPLE_MAX_AREA_ERROR)) {
        snprintf(msg, len, "its area is S/S0 - 1 = %.3g, beyond +-%.1f", err, SAMPLE_MAX_AREA_ERROR);
        return -1;
    }
    return 0;
}

/* This rank's part of the momentum moment sum m v_x (y - L_y/2): its solvent, and the beads on
 * the owner. */
static double momentum_moment(const mpc_sim *s)
{
    const mpc_solvent *sol = &s->sol;
    double mid = 0.5 * s->sc.cells_y, M = 0;
    for (size_t i = 0; i < sol->n; i++)
        M += sol->mass[sol->species[i]] * sol->vx[i] * (sol->y[i] - mid);
    if (s->sc.has_vesicle && s->rank == s->ves.owner) {
        const mpc_membrane *m = &s->ves.mem;
        for (int i = 0; i < m->n; i++)
            M += m->mass * m->vx[i] * (m->y[i] - mid);
    }
    return M;
}

/* Every rank: its part of each observable the registry sums over ranks at the sample. */
static void sample_locals(mpc_sim *s)
{
    mpc_observables *o = &s->obs;
    double *v;
    obs_local(o, OBS_PARTICLES)[0] = (double)s->sol.n;
    obs_local(o, OBS_KINETIC_ENERGY)[0] = solvent_kinetic_energy(&s->sol);
    setup_total_momentum(s, obs_local(o, OBS_MOMENTUM));
    if ((v = obs_local(o, OBS_MOMENTUM_MOMENT)))
        v[0] = momentum_moment(s);
    if ((v = obs_local(o, OBS_LEAKS)))
        v[0] = (double)vesicle_leaks(&s->ves, &s->sol);
}

/* Collective: a ring that stopped being a vesicle stops every rank with its step. */
static void sample_check_ring(mpc_sim *s)
{
    char why[200] = "", msg[1200] = "";
    int bad = s->rank == s->ves.owner && sample_ring_fault(s, why, sizeof why);
    if (bad)
        snprintf(msg, sizeof msg,
                 "%s: at step %ld the vesicle is no longer one: %s; reduce solvent.dt (or "
                 "solvent.mach), or stiffen the membrane (vesicle.bending, area_stiffness, "
                 "bond_stiffness)",
                 s->sc.path, s->step, why);
    comm_check_all(&s->comm, bad, msg);
}

void sample_take(mpc_sim *s)
{
    if (s->sc.has_vesicle)
        sample_check_ring(s);
    const mpc_scene *sc = &s->sc;
    mpc_window *w = &s->win;
    int ly = sc->cells_y;
    mpc_observables *o = &s->obs;
    sample_locals(s);
    size_t rows = window_copy(s, w, 0, s->reduce, TO_BUFFER);
    size_t len = rows + obs_locals_pack(o, s->reduce + rows);
    comm_sum_double_root(&s->comm, s->reduce, s->reduce + len, len);
    const mpc_window *g = &s->win_sum;
    window_copy(s, &s->win_sum, 0, s->reduce + len, FROM_BUFFER);
    for (int k = 0; k < 2; k++) {
        w->dp_total.bottom[k] += w->dp.bottom[k];
        w->dp_total.top[k] += w->dp.top[k];
    }
    window_clear(s, w);
    if (s->rank)
        return;

    obs_locals_set(o, s->reduce + len + rows);
    double time = s->step * sc->derived.dt, norm = sc->cells_x * sc->derived.dt * (double)sc->sample_every;
    double stress[2] = {-g->dp.bottom[0] / norm, g->dp.top[0] / norm};
    double eta = sc->derived.gamma_dot != 0 ? 0.5 * (stress[0] + stress[1]) / sc->derived.gamma_dot : NAN;
    double *u = o->value[OBS_VELOCITY_PROFILE];
    for (int j = 0; j < ly; j++)
        u[j] = g->prof_mass[j] > 0 ? g->prof_mom[j] / g->prof_mass[j] : 0.0;
    double A = NAN, C = NAN, B = NAN, eta_p = NAN;
    int curved = sc->body_force != 0;
    if (sc->walls_enabled && stats_fit_profile(u, ly, FIT_SKIP_ROWS, curved, &A, &C, &B) == 0 &&
        curved)
        eta_p = sc->density * sc->body_force / (2.0 * A);

    obs_set1(o, OBS_TEMPERATURE, g->tsum.dof > 0 ? g->tsum.thermal_energy / g->tsum.dof : NAN);
    if (sc->derived.gamma_dot != 0) {
        obs_set1(o, OBS_VISCOSITY, eta);
        obs_set1(o, OBS_PROFILE_SLOPE, C / sc->derived.gamma_dot);
    }
    if (sc->walls_enabled)
        obs_set(o, OBS_WALL_STRESS, stress);
    if (curved) {
        obs_set1(o, OBS_POISEUILLE_VISCOSITY, eta_p);
        obs_set1(o, OBS_PROFILE_CURVATURE, A);
    }
    if (sc->has_vesicle) {
        sample_vesicle(s, eta);
        sample_strip_observables(s, g->strip);
    }
    obs_commit(o, s->have_output ? &s->out : NULL, s->step, time);
}

/* ---- the window in checkpoints: per rank, the rows of the table ---- */

/* Section "window": each rank's window sums; section "series": rank 0's kept series and the
 * owner's spectrum window. */
void sample_save(mpc_sim *s, mpc_ckpt *ck)
{
    s->win.events = s->sc.has_vesicle ? (double)s->ves.events : 0;
    size_t K = window_copy(s, &s->win, 1, NULL, TO_BUFFER);
    double *acc = mpc_malloc(K * sizeof *acc);
    window_copy(s, &s->win, 1, acc, TO_BUFFER);
    ckpt_section(ck, "window");
    ckpt_put_rows(ck, "sums", CKPT_DOUBLE, K, acc);
    free(acc);
    double leaks = (double)s->leaks_max;
    ckpt_put_root(ck, "leaks_max", CKPT_DOUBLE, 1, &leaks);
    if (s->sc.has_vesicle) {
        const mpc_mode_window *mw = &s->mw;
        double extra[4] = {mw->radius, (double)mw->count, mw->stress, (double)mw->stress_count};
        ckpt_put_root(ck, "mode_sums", CKPT_DOUBLE, 2 * (size_t)(mw->nmodes + 1), mw->sum);
        ckpt_put_root(ck, "owner_sums", CKPT_DOUBLE, 4, extra);
    }
    ckpt_section(ck, "series");
    int n = obs_kept_count(&s->obs);
    for (int i = 0; i < n; i++) {
        char name[64];
        mpc_series *v = obs_kept_series(&s->obs, i, name, sizeof name);
        ckpt_put_root(ck, name, CKPT_DOUBLE, v->n, v->v);
    }
}

void sample_load(mpc_sim *s, mpc_ckpt *ck)
{
    /* Each rank its own window; from another number of ranks all go to rank 0 (they are sums). */
    size_t K = window_copy(s, &s->win, 1, NULL, TO_BUFFER);
    int same = ckpt_same_ranks(ck);
    double *acc = mpc_malloc(K * sizeof *acc);
    ckpt_section(ck, "window");
    s->win.events = 0;
    for (int k = 0; k < ckpt_ranks(ck); k++) {
        int mine = same ? k == s->rank : s->rank == 0;
        ckpt_get_row(ck, "sums", CKPT_DOUBLE, k, K, mine ? acc : NULL);
        if (mine)
            window_copy(s, &s->win, 1, acc, ADD_FROM_BUFFER);
    }
    if (s->sc.has_vesicle)
        s->ves.events += (long long)s->win.events;
    free(acc);
    double leaks;
    ckpt_get_root(ck, "leaks_max", CKPT_DOUBLE, 1, &leaks);
    s->leaks_max = (long long)leaks;
    if (s->sc.has_vesicle) {
        mpc_mode_window *mw = &s->mw;
        double extra[4];
        ckpt_get_root(ck, "mode_sums", CKPT_DOUBLE, 2 * (size_t)(mw->nmodes + 1), mw->sum);
        ckpt_get_root(ck, "owner_sums", CKPT_DOUBLE, 4, extra);
        mw->radius = extra[0];
        mw->count = (long)extra[1];
        mw->stress = extra[2];
        mw->stress_count = (long)extra[3];
    }
    ckpt_section(ck, "series");
    int n = obs_kept_count(&s->obs);
    /* A series the checkpoint lacks (an observable newer than the file) holds NaN up to the
     * restart, as many as the others hold. */
    size_t samples = 0;
    for (int i = 0; i < n && !samples; i++) {
        char name[64];
        obs_kept_series(&s->obs, i, name, sizeof name);
        if (ckpt_has(ck, name))
            samples = ckpt_root_length(ck, name);
    }
    for (int i = 0; i < n; i++) {
        char name[64];
        mpc_series *v = obs_kept_series(&s->obs, i, name, sizeof name);
        int have = ckpt_has(ck, name);
        size_t len = have ? ckpt_root_length(ck, name) : samples;
        double *buf = mpc_malloc((len ? len : 1) * sizeof *buf);
        if (have)
            ckpt_get_range(ck, name, CKPT_DOUBLE, 0, s->rank == 0 ? len : 0, buf);
        v->n = 0;
        for (size_t j = 0; s->rank == 0 && j < len; j++)
            series_push(v, have ? buf[j] : NAN);
        free(buf);
    }
}

/* ---- end of run ---- */

/* A mean derived from others' means has no series of its own: it is as long-lived as the
 * longer-correlated of them, and too short for an error bar where any is (b may be NULL). */
static void inherit_error_model(mpc_obs_stat *st, const mpc_obs_stat *a, const mpc_obs_stat *b)
{
    if (!b)
        b = a;
    st->too_short = a->too_short || b->too_short;
    st->tau = isnan(a->tau) || isnan(b->tau) ? NAN : fmax(a->tau, b->tau);
    st->independent = isnan(st->tau) ? NAN : fmin(a->independent, b->independent);
}

/* Rank 0, after obs_summarize: the entries derived from other means, and the part of each eta_I's
 * error that the reference eta_out adds. */
static void derived_stats(mpc_sim *s)
{
    const mpc_scene *sc = &s->sc;
    mpc_observables *o = &s->obs;
    mpc_obs_stat eta = obs_stat(o, OBS_VISCOSITY, 0), st;
    if (o->series[OBS_PROFILE_SLOPE] && o->series[OBS_PROFILE_SLOPE][0].n) {
        /* eta_bulk = <sigma> / <slope>: a ratio of means, not a mean of noisy ratios */
        mpc_obs_stat slope = obs_stat(o, OBS_PROFILE_SLOPE, 0);
        st = OBS_STAT_NONE;
        st.mean = eta.mean / slope.mean;
        st.err = fabs(st.mean) * hypot(eta.err / eta.mean, slope.err / slope.mean);
        inherit_error_model(&st, &eta, &slope);
        obs_set_stat(o, OBS_VISCOSITY_BULK, 0, st);
    }
    if (sc->body_force != 0) {
        /* Poiseuille eta = rho g / (2 <A>): from the mean curvature, not a mean of noisy ratios */
        mpc_obs_stat A = obs_stat(o, OBS_PROFILE_CURVATURE, 0);
        st = OBS_STAT_NONE;
        st.mean = sc->density * sc->body_force / (2.0 * A.mean);
        st.err = fabs(st.mean) * A.err / fabs(A.mean);
        inherit_error_model(&st, &A, NULL);
        obs_set_stat(o, OBS_POISEUILLE_VISCOSITY, 0, st);
    }
    if (!sc->has_vesicle)
        return;
    const mpc_derived *d = &sc->derived;
    /* the wall stress's: d eta_I / d eta_out = -eta / (eta_out^2 phi) */
    st = obs_stat(o, OBS_ETA_INTRINSIC, 0);
    st.ref = fabs(eta.mean / (d->eta_out * d->eta_out * d->phi)) * sc->eta_out_error;
    obs_set_stat(o, OBS_ETA_INTRINSIC, 0, st);
    /* the stresslet's: eta_out enters only as a factor, its relative error carries over */
    st = obs_stat(o, OBS_ETA_INTRINSIC_STRESSLET, 0);
    st.ref = fabs(st.mean) * sc->eta_out_error / d->eta_out;
    obs_set_stat(o, OBS_ETA_INTRINSIC_STRESSLET, 0, st);
    /* the strip's eta_I = (T + eta_out Q) / (eta_out gamma_dot S0), T the parts but the viscous
     * one: d eta_I / d eta_out = -T / (eta_out^2 gamma_dot S0) */
    double T = 0;
    for (int k = 0; k < STRIP_PARTS; k++)
        T += k == STRIP_VISCOUS ? 0 : obs_stat(o, OBS_STRIP_STRESS, k).mean;
    st = obs_stat(o, OBS_ETA_INTRINSIC_STRIP, 0);
    st.ref = fabs(T) * sc->eta_out_error / (d->eta_out * d->eta_out * d->gamma_dot * d->s0);
    obs_set_stat(o, OBS_ETA_INTRINSIC_STRIP, 0, st);
}

void sample_summarize(mpc_sim *s, mpc_run_record *res, double seconds)
{
    const mpc_scene *sc = &s->sc;
    memset(res, 0, sizeof *res);
    res->seconds = seconds;
    res->particles_end = comm_sum_ll(&s->comm, (long long)s->sol.n);
    res->particles_start = s->n_start;
    const mpc_window *w = &s->win;
    double p[2], bal[4];
    setup_total_momentum(s, p);
    /* wall impulse: the sampled windows plus the unsampled tail */
    bal[0] = p[0] - w->dp_total.bottom[0] - w->dp_total.top[0] - w->dp.bottom[0] - w->dp.top[0];
    bal[1] = p[1] - w->dp_total.bottom[1] - w->dp_total.top[1] - w->dp.bottom[1] - w->dp.top[1];
    bal[2] = bal[3] = 0;
    comm_sum_double(&s->comm, bal, 4);
    double impulse = s->total_mass * sc->body_force * sc->derived.dt * (double)s->step;
    res->momentum_residual = hypot(bal[0] - s->p_start[0] - impulse, bal[1] - s->p_start[1]) /
                             sqrt((double)s->n_start * sc->kT);
    res->updates = (double)s->n_start * (double)s->step;

    mpc_observables *o = &s->obs;
    if (s->rank == 0) {
        obs_summarize(o);
        derived_stats(s);
        res->samples = (int)obs_samples(o, OBS_TEMPERATURE);
    }
    res->leaks_max = s->leaks_max;
    res->scatter_events = comm_sum_ll_root(&s->comm, sc->has_vesicle ? s->ves.events : 0);
    res->found_across = comm_sum_ll_root(&s->comm, sc->has_vesicle ? s->ves.counts.wrong_side : 0);
    res->sent_back = comm_sum_ll_root(&s->comm, sc->has_vesicle ? s->ves.counts.returned : 0);
    res->box_wall_to_wall = s->box_wall_to_wall;
    res->contour_as_box = s->contour_as_box;
    comm_bcast(&s->comm, res, sizeof *res, 0);
    for (int id = 0; id < OBS_COUNT; id++)
        if (o->active[id])
            comm_bcast(&s->comm, o->stat[id], (size_t)o->width[id] * sizeof(mpc_obs_stat), 0);
    for (int j = 0; j < sc->cells_y; j++)
        s->profile_mean[j] = obs_stat(o, OBS_VELOCITY_PROFILE, j).mean;
    if (sc->has_vesicle) {
        for (int q = 0; q <= s->mw.nmodes; q++) {
            mpc_obs_stat m = obs_stat(o, OBS_MODE_POWER, q);
            s->mode_mean[q] = m.mean;
            s->mode_err[q] = m.err;
        }
        s->radius_mean = obs_stat(o, OBS_MODE_RADIUS, 0).mean;
    }
}
