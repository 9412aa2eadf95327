/* observables.c — the observable table and what is driven by it (see observables.h). */
#include "observables.h"

#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"
#include "stressstrip.h"

typedef enum { W_SCALAR, W_PAIR, W_ROWS, W_MODES_AB, W_MODES, W_BEADS, W_STRIP } width_kind;
/* When a scene needs an observable. */
typedef enum { WHEN_ALWAYS, WHEN_SHEAR, WHEN_WALLS, WHEN_BODY_FORCE, WHEN_VESICLE } when_kind;
/* How the summary reads it: not at all, mean +- error, also the spread, the largest |value|; then,
 * after those lines, a viscosity against the formula, an eta_I estimator, the parts of one. */
typedef enum { SUM_NONE, SUM_MEAN, SUM_MEAN_SD, SUM_MAX, SUM_FORMULA, SUM_ETA_I, SUM_PARTS } summary_kind;

/* Where a value comes from. RED_SAMPLE is the registry's own reduction: each rank's local value
 * (obs_local, filled at the sample by sample.c's sample_locals) summed over ranks to rank 0; the
 * others are set by rank 0, from the window's sums that the stages keep (sample.c's window table),
 * the vesicle owner's data, or other observables. */
typedef enum { RED_WINDOW, RED_SAMPLE, RED_OWNER, RED_DERIVED, RED_MEANS } reduce_kind;
static const char *const REDUCE_TEXT[] = {"sum over ranks of the window", "sum over ranks at the sample",
                                          "vesicle owner", "from the reduced window",
                                          "from the means (summary only)"};

typedef struct {
    const char *name;
    width_kind width;
    when_kind when;
    int written, kept;  /* to the output file; kept for the summary (and checkpointed) */
    summary_kind summary;
    int component;      /* the component the summary prints (-1: every one) */
    const char *label;  /* summary label */
    const char *unit;   /* in the H5MD units module's syntax (h5md.h); "" for a pure number */
    const char *stage;
    reduce_kind reduce;
    const char *meaning;
    const char *columns; /* what the columns are (the value's description attribute), or NULL */
    int integer;         /* written as int64 */
    int balanced;        /* a wall-stress mean: its error is that of the window values less the
                            change of the momentum moment over each window (obs_init) */
    const char *note;    /* a line the summary prints under the entry's, or NULL */
} obs_spec;


static const obs_spec OBS[OBS_COUNT] = {
    [OBS_VISCOSITY] = {"viscosity", W_SCALAR, WHEN_SHEAR, 1, 1, SUM_FORMULA, -1,
                       "viscosity (wall stress)  eta", "m_out tau-1", "stream, collide",
                       RED_WINDOW, "eta = mean wall stress sigma_xy of the window / (2 v_wall / L_y)",
                       NULL, 0, 1},
    [OBS_VISCOSITY_BULK] = {"viscosity_bulk", W_SCALAR, WHEN_SHEAR, 0, 0, SUM_FORMULA, -1,
                            "viscosity (wall stress / bulk slope) eta", "m_out tau-1",
                            "stream, collide, observe", RED_MEANS,
                            "<eta> / <profile slope ratio>: the wall stress over the fitted bulk "
                            "shear rate, free of the wall slip"},
    [OBS_WALL_STRESS] = {"wall_stress", W_PAIR, WHEN_WALLS, 1, 1, SUM_MEAN, -1,
                         "wall stress sigma_xy (bottom, top)", "m_out tau-2",
                         "stream, collide", RED_WINDOW,
                         "x-momentum the fluid hands to each wall per unit length and time",
                         "bottom, top", 0},
    [OBS_TEMPERATURE] = {"temperature", W_SCALAR, WHEN_ALWAYS, 1, 1, SUM_MEAN, -1, "temperature",
                         "m_out a+2 tau-2", "collide", RED_WINDOW,
                         "kinetic temperature relative to the cell velocities, uncut cells"},
    [OBS_KINETIC_ENERGY] = {"kinetic_energy", W_SCALAR, WHEN_ALWAYS, 1, 1, SUM_MEAN, -1,
                            "solvent kinetic energy E", "m_out a+2 tau-2", "observe", RED_SAMPLE,
                            "E = sum of m v^2 / 2 over the solvent particles, flow and thermal (N kT "
                            "at rest; the heat the thermostat takes out balances the viscous "
                            "heating)"},
    [OBS_PARTICLES] = {"particles", W_SCALAR, WHEN_ALWAYS, 1, 0, SUM_NONE, -1, NULL, "",
                       "observe", RED_SAMPLE, "solvent particles in the box", NULL, 1},
    [OBS_MOMENTUM] = {"momentum", W_PAIR, WHEN_ALWAYS, 1, 0, SUM_NONE, -1, NULL, "m_out a tau-1",
                      "observe", RED_SAMPLE, "total momentum of solvent and beads", "x, y", 0},
    [OBS_MOMENTUM_MOMENT] = {"momentum_moment", W_SCALAR, WHEN_SHEAR, 1, 1, SUM_NONE, -1, NULL,
                             "m_out a+2 tau-1", "observe", RED_SAMPLE,
                             "M = sum of m v_x (y - L_y/2) over solvent and beads; its change over "
                             "a window, over L_x L_y and the window's time, is the part of the "
                             "window's wall stress that the next windows pay back (the errors of "
                             "the wall-stress means are taken without it)"},
    [OBS_VELOCITY_PROFILE] = {"velocity_profile", W_ROWS, WHEN_ALWAYS, 1, 1, SUM_NONE, -1, NULL,
                              "a tau-1", "observe", RED_WINDOW,
                              "mass-weighted u_x per cell row, window mean",
                              "cell rows j = 0 .. L_y - 1, at y = j + 1/2", 0},
    [OBS_POISEUILLE_VISCOSITY] = {"poiseuille_viscosity", W_SCALAR, WHEN_BODY_FORCE, 1, 0,
                                  SUM_FORMULA, -1, "viscosity (Poiseuille fit) eta", "m_out tau-1",
                                  "observe", RED_DERIVED,
                                  "rho g / (2 A) from the parabola u = A y (L_y - y) + ... fitted "
                                  "to the window's profile (the summary's: rho g / (2 <A>))"},
    [OBS_PROFILE_SLOPE] = {"profile_slope_ratio", W_SCALAR, WHEN_SHEAR, 0, 1, SUM_MEAN, -1,
                           "profile slope / (2 v_wall/L_y)", "", "observe", RED_DERIVED,
                           "bulk slope of the fitted profile over the nominal shear rate"},
    [OBS_PROFILE_CURVATURE] = {"profile_curvature", W_SCALAR, WHEN_BODY_FORCE, 0, 1, SUM_NONE, -1,
                               NULL, "a-1 tau-1", "observe", RED_DERIVED,
                               "A of the fitted parabola (the Poiseuille viscosity is rho g / 2<A>)"},
    [OBS_ETA_INTRINSIC] = {"eta_intrinsic", W_SCALAR, WHEN_VESICLE, 1, 1, SUM_ETA_I, -1,
                           "<eta_I> (wall stress)", "", "stream, collide", RED_DERIVED,
                           "(eta - eta_out) / (eta_out phi) from the window's wall-stress eta",
                           NULL, 0, 1},
    [OBS_STRESSLET] = {"stresslet", W_SCALAR, WHEN_VESICLE, 1, 1, SUM_MEAN, -1,
                       "stresslet <S_xy>", "m_out a+2 tau-2", "observe (every step)", RED_OWNER,
                       "the membrane's extra shear stress S_xy (docs/stresslet.md), window mean of "
                       "every step"},
    [OBS_ETA_INTRINSIC_STRESSLET] = {"eta_intrinsic_stresslet", W_SCALAR, WHEN_VESICLE, 1, 1,
                                     SUM_ETA_I, -1, "<eta_I> (stresslet)", "",
                                     "observe (every step)", RED_OWNER,
                                     "S_xy / (eta_out gamma_dot S0), window mean", NULL, 0, 0,
                                     "the membrane's part only: it leaves out the layer where the "
                                     "solvent meets it"},
    [OBS_STRIP_STRESS] = {"strip_stress", W_STRIP, WHEN_VESICLE, 1, 1, SUM_PARTS, -1,
                          "its parts /(eta_out gamma_dot S0):", "m_out a+2 tau-2",
                          "stream, couple, collide, observe", RED_WINDOW,
                          "the parts of the vesicle's extra stress Delta S_xy from the Irving-Kirkwood "
                          "stress of a strip (or box) of the channel around it (docs/stresslet.md), window "
                          "means; their sum is Delta S_xy",
                          "kinetic, broken flights, collision one species, collision both species, "
                          "events, membrane, viscous", 0},
    [OBS_ETA_INTRINSIC_STRIP] = {"eta_intrinsic_strip", W_SCALAR, WHEN_VESICLE, 1, 1, SUM_ETA_I,
                                 -1, "<eta_I> (strip)", "", "stream, couple, collide, observe",
                                 RED_DERIVED,
                                 "Delta S_xy / (eta_out gamma_dot S0) from the strip's stress (or its "
                                 "box's or contour's: vesicle.strip_region), window mean: the eta_I to read", NULL, 0, 0,
                                 "the Irving-Kirkwood stress of a strip around the vesicle: "
                                 "complete; read this one unless a note below names the wall stress; docs/stresslet.md"},
    [OBS_INCLINATION] = {"inclination", W_SCALAR, WHEN_VESICLE, 1, 1, SUM_MEAN_SD, -1,
                         "<Theta> [rad]", "rad", "observe", RED_OWNER,
                         "angle of the gyration tensor's main axis to the flow"},
    [OBS_GYRATION] = {"gyration_eigenvalues", W_PAIR, WHEN_VESICLE, 1, 0, SUM_NONE, -1, NULL,
                      "a+2", "observe", RED_OWNER,
                      "eigenvalues Lambda_M >= Lambda_m of the gyration tensor", "major, minor", 0},
    [OBS_ASPHERICITY] = {"asphericity", W_SCALAR, WHEN_VESICLE, 1, 1, SUM_MEAN, -1, "<A>", "",
                         "observe", RED_OWNER, "((Lambda_M - Lambda_m) / (Lambda_M + Lambda_m))^2"},
    [OBS_CENTER_OF_MASS] = {"center_of_mass", W_PAIR, WHEN_VESICLE, 1, 1, SUM_MEAN_SD, 1, "<y_cm>",
                            "a", "observe", RED_OWNER,
                            "centre of mass of the beads", "x unwrapped, y", 0},
    [OBS_CENTER_VELOCITY] = {"center_velocity", W_PAIR, WHEN_VESICLE, 1, 1, SUM_MEAN, -1,
                             "<v_cm> (x, y)", "a tau-1", "observe", RED_OWNER,
                             "mean velocity of the beads: the vesicle's drift along the flow and "
                             "its lateral migration", "x, y", 0},
    [OBS_MEMBRANE_ROTATION] = {"membrane_rotation", W_SCALAR, WHEN_VESICLE, 1, 1, SUM_MEAN, -1,
                               "<omega> (membrane rotation)", "tau-1", "observe", RED_OWNER,
                               "the beads' angular velocity about their centre, sum r x v / sum "
                               "r^2 (counter-clockwise > 0; shear with the top wall moving in +x "
                               "turns it clockwise): tank-treading and tumbling"},
    [OBS_AREA] = {"area", W_SCALAR, WHEN_VESICLE, 1, 0, SUM_NONE, -1, NULL, "a+2", "observe",
                  RED_OWNER, "enclosed area S of the ring"},
    [OBS_AREA_ERROR] = {"area_error", W_SCALAR, WHEN_VESICLE, 0, 1, SUM_MAX, -1, "area S/S0 - 1",
                        "", "observe", RED_OWNER, "S/S0 - 1"},
    [OBS_LENGTH] = {"contour_length", W_SCALAR, WHEN_VESICLE, 1, 0, SUM_NONE, -1, NULL, "a",
                    "observe", RED_OWNER, "contour length L of the ring"},
    [OBS_LENGTH_ERROR] = {"length_error", W_SCALAR, WHEN_VESICLE, 0, 1, SUM_MAX, -1,
                          "contour L/L0 - 1", "", "observe", RED_OWNER, "L/L0 - 1"},
    [OBS_LEAKS] = {"leaks", W_SCALAR, WHEN_VESICLE, 1, 1, SUM_NONE, -1, NULL, "", "observe",
                   RED_SAMPLE,
                   "solvent particles on the wrong side of the membrane (outside the bead disks)",
                   NULL, 1},
    [OBS_MEMBRANE_TEMPERATURE] = {"membrane_temperature", W_SCALAR, WHEN_VESICLE, 1, 1, SUM_MEAN, -1,
                                  "membrane kT", "m_out a+2 tau-2", "observe", RED_OWNER,
                                  "bead kinetic temperature relative to the ring's drift"},
    [OBS_BOND_VARIANCE] = {"bond_variance", W_SCALAR, WHEN_VESICLE, 1, 1, SUM_MEAN, -1,
                           "bond variance <(b - r0)^2>", "a+2", "observe", RED_OWNER,
                           "mean (b - r0)^2 over the bonds"},
    [OBS_MODE_SPECTRUM] = {"mode_spectrum", W_MODES_AB, WHEN_VESICLE, 1, 0, SUM_NONE, -1, NULL,
                           "", "observe", RED_OWNER,
                           "Fourier modes of the radius R(phi), window means",
                           "window means of a_n^2 (n = 0 .. nmax), then of b_n^2", 0},
    [OBS_MODE_POWER] = {"mode_power", W_MODES, WHEN_VESICLE, 0, 1, SUM_NONE, -1, NULL, "",
                        "observe", RED_OWNER, "(a_n^2 + b_n^2) / 2, window means"},
    [OBS_MODE_RADIUS] = {"mode_radius", W_SCALAR, WHEN_VESICLE, 0, 1, SUM_NONE, -1, NULL, "a",
                         "observe", RED_OWNER, "mean radius R of the mode analysis, window means"},
    [OBS_MEMBRANE_POSITION] = {"position", W_BEADS, WHEN_VESICLE, 1, 0, SUM_NONE, -1, NULL,
                               "a", "observe", RED_OWNER,
                               "bead positions [N_p][2] (H5MD particles/membrane)", "x unwrapped",
                               0},
};

static int needed(const obs_spec *s, const mpc_scene *sc)
{
    switch (s->when) {
    case WHEN_ALWAYS: return 1;
    case WHEN_SHEAR: return sc->derived.gamma_dot != 0;
    case WHEN_WALLS: return sc->walls_enabled;
    case WHEN_BODY_FORCE: return sc->body_force != 0;
    case WHEN_VESICLE: return sc->has_vesicle;
    }
    return 0;
}

static int width_of(width_kind w, const mpc_scene *sc, int nmodes)
{
    switch (w) {
    case W_SCALAR: return 1;
    case W_PAIR: return 2;
    case W_ROWS: return sc->cells_y;
    case W_MODES_AB: return 2 * (nmodes + 1);
    case W_MODES: return nmodes + 1;
    case W_BEADS: return 2 * sc->beads;
    case W_STRIP: return STRIP_PARTS;
    }
    return 1;
}

int obs_nmodes(const mpc_scene *sc)
{
    return sc->has_vesicle ? sc->modes : 0; /* scene.c keeps modes <= beads / 2 */
}

int obs_kept_per_sample(const mpc_scene *sc)
{
    int nmodes = obs_nmodes(sc), n = 0;
    for (int id = 0; id < OBS_COUNT; id++)
        if (OBS[id].kept && needed(&OBS[id], sc))
            n += width_of(OBS[id].width, sc, nmodes);
    return n;
}

void obs_init(mpc_observables *o, const mpc_scene *sc, int nmodes)
{
    memset(o, 0, sizeof *o);
    o->sc = sc;
    o->nmodes = nmodes;
    for (int id = 0; id < OBS_COUNT; id++) {
        o->out_id[id] = -1;
        o->active[id] = needed(&OBS[id], sc);
        if (!o->active[id])
            continue;
        int w = o->width[id] = width_of(OBS[id].width, sc, nmodes);
        o->value[id] = mpc_calloc((size_t)w, sizeof(double));
        o->stat[id] = mpc_calloc((size_t)w, sizeof(mpc_obs_stat));
        for (int k = 0; k < w; k++)
            o->stat[id][k] = OBS_STAT_NONE;
        if (OBS[id].kept)
            o->series[id] = mpc_calloc((size_t)w, sizeof(mpc_series));
        if (OBS[id].reduce == RED_SAMPLE)
            o->local[id] = mpc_calloc((size_t)w, sizeof(double));
    }
    /* A window's mean wall stress is the channel's mean Irving-Kirkwood stress plus dM/dt /
     * (L_x L_y), M the momentum moment: a total derivative that the next windows pay back (the
     * windows' values anticorrelate). The means keep it (it adds (M_end - M_start) / (L_x L_y T)),
     * their errors are those of the window values without it. */
    /* The eta_I estimators (and the stresses they come from: one error per quantity) follow the vesicle's
     * orientation and shape, which change over tau_c: their error's window spans at least 1 tau_c,
     * or a weak slow part hides behind the white noise (8 seeds of the paper case: the strip's
     * error 0.29 with the automatic window, 0.38 with this one, against a scatter of 0.43;
     * docs/plan.md). */
    static const mpc_obs_id SLOW_WINDOW[] = {OBS_VISCOSITY, OBS_WALL_STRESS, OBS_ETA_INTRINSIC,
                                             OBS_STRESSLET, OBS_ETA_INTRINSIC_STRESSLET,
                                             OBS_STRIP_STRESS, OBS_ETA_INTRINSIC_STRIP};
    if (sc->has_vesicle)
        for (size_t k = 0; k < sizeof SLOW_WINDOW / sizeof SLOW_WINDOW[0]; k++)
            if (o->active[SLOW_WINDOW[k]])
                o->min_window[SLOW_WINDOW[k]] =
                    (size_t)lround(sc->derived.tau_c / (sc->derived.dt * (double)sc->sample_every));
    if (o->active[OBS_MOMENTUM_MOMENT]) {
        double per_eta = 1.0 / ((double)sc->cells_x * sc->cells_y * sc->derived.dt * (double)sc->sample_every *
                                sc->derived.gamma_dot);
        for (int id = 0; id < OBS_COUNT; id++)
            if (o->active[id] && OBS[id].balanced)
                o->balance[id] = id == OBS_ETA_INTRINSIC
                                     ? per_eta / (sc->derived.eta_out * sc->derived.phi)
                                     : per_eta;
    }
}

void obs_destroy(mpc_observables *o)
{
    for (int id = 0; id < OBS_COUNT; id++) {
        if (o->series[id])
            for (int k = 0; k < o->width[id]; k++)
                series_destroy(&o->series[id][k]);
        free(o->series[id]);
        free(o->value[id]);
        free(o->local[id]);
        free(o->stat[id]);
    }
    memset(o, 0, sizeof *o);
}

void obs_open_output(mpc_observables *o, mpc_h5md *out)
{
    const mpc_scene *sc = o->sc;
    for (int id = 0; id < OBS_COUNT; id++) {
        const obs_spec *s = &OBS[id];
        if (!o->active[id] || !s->written)
            continue;
        if (s->width == W_BEADS)
            o->out_id[id] = h5md_ring_create(out, "membrane", sc->beads, sc->cells_x, sc->cells_y);
        else
            o->out_id[id] = h5md_series_create(out, s->name, s->width == W_SCALAR ? 0 : o->width[id],
                                               s->unit, s->columns, s->integer);
    }
}

void obs_set(mpc_observables *o, mpc_obs_id id, const double *values)
{
    if (!o->active[id])
        MPC_DIE("observable %s set but not active in this scene (a bug)", OBS[id].name);
    memcpy(o->value[id], values, (size_t)o->width[id] * sizeof(double));
}

void obs_set1(mpc_observables *o, mpc_obs_id id, double value) { obs_set(o, id, &value); }

double *obs_local(mpc_observables *o, mpc_obs_id id) { return o->local[id]; }

size_t obs_locals_pack(const mpc_observables *o, double *buf)
{
    size_t n = 0;
    for (int id = 0; id < OBS_COUNT; id++)
        if (o->local[id]) {
            if (buf)
                memcpy(buf + n, o->local[id], (size_t)o->width[id] * sizeof(double));
            n += (size_t)o->width[id];
        }
    return n;
}

void obs_locals_set(mpc_observables *o, const double *sums)
{
    size_t n = 0;
    for (int id = 0; id < OBS_COUNT; id++)
        if (o->local[id]) {
            obs_set(o, (mpc_obs_id)id, sums + n);
            n += (size_t)o->width[id];
        }
}

void obs_commit(mpc_observables *o, mpc_h5md *out, long step, double time)
{
    for (int id = 0; id < OBS_COUNT; id++) {
        if (!o->active[id])
            continue;
        if (out && o->out_id[id] >= 0)
            h5md_series_append(out, o->out_id[id], step, time, o->value[id]);
        if (o->series[id])
            for (int k = 0; k < o->width[id]; k++)
                series_push(&o->series[id][k], o->value[id][k]);
    }
}

size_t obs_discarded(const mpc_observables *o, size_t n)
{
    const mpc_scene *sc = o->sc;
    size_t k = (size_t)(sc->discard * (double)sc->steps / (double)sc->sample_every);
    return k < n ? k : n;
}

/* The error of the mean of the kept part of component k of id: for a balanced observable, of its
 * window values less balance (M_j - M_j-1) (from the second sample on; the raw values where the
 * moment is not finite, as in a restart from a checkpoint that lacks it). */
static mpc_mean_error kept_error(const mpc_observables *o, mpc_obs_id id, int k)
{
    const mpc_series *v = &o->series[id][k];
    size_t k0 = obs_discarded(o, v->n), n = v->n - k0;
    const mpc_series *m = o->balance[id] > 0 ? &o->series[OBS_MOMENTUM_MOMENT][0] : NULL;
    size_t w = o->min_window[id];
    if (!m || m->n != v->n || k0 + (k0 == 0) >= v->n)
        return stats_mean_error_window(v->v + k0, n, w);
    size_t j0 = k0 ? k0 : 1;
    for (size_t j = j0 - 1; j < v->n; j++)
        if (!isfinite(m->v[j]))
            return stats_mean_error_window(v->v + k0, n, w);
    double *x = mpc_malloc((v->n - j0) * sizeof *x);
    for (size_t j = j0; j < v->n; j++)
        x[j - j0] = v->v[j] - o->balance[id] * (m->v[j] - m->v[j - 1]);
    mpc_mean_error e = stats_mean_error_window(x, v->n - j0, w);
    free(x);
    return e;
}

static mpc_obs_stat series_stat(const mpc_observables *o, mpc_obs_id id, int comp)
{
    const mpc_series *v = &o->series[id][comp];
    size_t k = obs_discarded(o, v->n), n = v->n - k;
    mpc_obs_stat st = OBS_STAT_NONE;
    st.max_abs = 0;
    if (!n)
        return st;
    const double *x = v->v + k;
    st.mean = stats_mean(x, n);
    mpc_mean_error e = kept_error(o, id, comp);
    st.err = e.err;
    st.tau = e.tau;
    st.independent = e.independent;
    st.too_short = e.too_short;
    double q = 0;
    for (size_t i = 0; i < n; i++) {
        q += (x[i] - st.mean) * (x[i] - st.mean);
        st.max_abs = fmax(st.max_abs, fabs(x[i]));
    }
    st.sd = n > 1 ? sqrt(q / (double)(n - 1)) : NAN;
    return st;
}

void obs_summarize(mpc_observables *o)
{
    for (int id = 0; id < OBS_COUNT; id++)
        if (o->series[id])
            for (int k = 0; k < o->width[id]; k++)
                o->stat[id][k] = series_stat(o, id, k);
}

mpc_obs_stat obs_stat(const mpc_observables *o, mpc_obs_id id, int k)
{
    if (!o->active[id] || k >= o->width[id])
        return OBS_STAT_NONE;
    return o->stat[id][k];
}

void obs_set_stat(mpc_observables *o, mpc_obs_id id, int k, mpc_obs_stat st)
{
    if (o->active[id] && k < o->width[id])
        o->stat[id][k] = st;
}

size_t obs_samples(const mpc_observables *o, mpc_obs_id id)
{
    if (!o->series[id])
        return 0;
    size_t n = o->series[id][0].n;
    return n - obs_discarded(o, n);
}

void obs_cost_text(const mpc_obs_cost *c, double err, double factor, char *buf, size_t len)
{
    char half[48] = "half the errors need";
    if (!isnan(err))
        snprintf(half, sizeof half, "+- %.2g needs", err / 2);
    snprintf(buf, len, "after %.4g %s; %s about %.4g %s, ~%.3g core-hours on %d rank%s", c->time,
             c->unit, half, factor * c->time, c->unit, factor * c->core_hours, c->ranks,
             c->ranks > 1 ? "s" : "");
}

void obs_error_text(const mpc_obs_stat *st, const mpc_obs_cost *cost, double factor, char *buf,
                    size_t len)
{
    if (st->too_short && isnan(st->tau)) { /* no tau_int: under 2 samples, or NaN ones (stats.c) */
        snprintf(buf, len, "after %.4g %s; no error bar: too few samples to estimate tau_int (or "
                 "NaN samples, from a series newer than the checkpoint); run longer", cost->time,
                 cost->unit);
        return;
    }
    if (st->too_short) {
        snprintf(buf, len, "after %.4g %s; too short for an error bar: tau_int >= %.3g samples, "
                 "fewer than %.0f independent ones; run longer", cost->time, cost->unit, st->tau,
                 STATS_MIN_INDEPENDENT);
        return;
    }
    char c[200];
    obs_cost_text(cost, st->err, factor, c, sizeof c);
    snprintf(buf, len, "%s; tau_int %.3g samples, %.0f independent", c, st->tau, st->independent);
}

/* A plain mean (or several components) with its error and cost. */
static void print_mean_line(const mpc_observables *o, int id, FILE *out, const mpc_obs_cost *cost)
{
    const obs_spec *s = &OBS[id];
    fprintf(out, "  %s", s->label);
    for (int k = 0; k < o->width[id]; k++) {
        if (s->component >= 0 && k != s->component)
            continue;
        const mpc_obs_stat *st = &o->stat[id][k];
        const char *sep = k > 0 && s->component < 0 ? "," : "";
        if (s->summary == SUM_MAX)
            fprintf(out, "%s %+.3e (max |.| %.3e)", sep, st->mean, st->max_abs);
        else if (st->too_short)
            fprintf(out, "%s %s%.6g (too short a run for an error bar)", sep,
                    k == 0 || s->component >= 0 ? "= " : "", st->mean);
        else
            fprintf(out, "%s %s%.6g +- %.2g", sep, k == 0 || s->component >= 0 ? "= " : "",
                    st->mean, st->err);
    }
    if (s->summary != SUM_MAX) {
        /* one mean: its own half error; several: "half the errors" */
        int k0 = s->component >= 0 ? s->component : 0, ke = k0;
        int one = s->component >= 0 || o->width[id] == 1;
        for (int k = 0; !one && k < o->width[id]; k++)
            if (o->stat[id][k].too_short) /* several: the first that has no error bar says why */
                ke = k, one = 1;
        char c[400];
        if (one)
            obs_error_text(&o->stat[id][ke], cost, 4, c, sizeof c);
        else
            obs_cost_text(cost, NAN, 4, c, sizeof c);
        fprintf(out, " %s", c);
        if (s->summary == SUM_MEAN_SD)
            fprintf(out, "; spread %.4g", o->stat[id][k0].sd);
    }
    fprintf(out, "\n");
}

/* A viscosity against the formula. */
static void print_formula_line(const mpc_observables *o, int id, FILE *out, const mpc_obs_cost *cost)
{
    const mpc_obs_stat *st = &o->stat[id][0];
    double f = o->sc->derived.eta_formula;
    char c[400];
    if (st->too_short) {
        obs_error_text(st, cost, 4, c, sizeof c);
        fprintf(out, "  %s = %.5g (too short a run for an error bar) %s; formula %.5g, deviation %+.2f%%\n",
                OBS[id].label, st->mean, c, f, 100 * (st->mean / f - 1));
        return;
    }
    obs_cost_text(cost, st->err, 4, c, sizeof c);
    fprintf(out, "  %s = %.5g +- %.2g %s; formula %.5g, deviation %+.2f%% (+- %.2f%%)\n",
            OBS[id].label, st->mean, st->err, c, f, 100 * (st->mean / f - 1), 100 * st->err / f);
}

/* An eta_I estimator: its error holds the run's own (its statistics) and eta_out's part, which a
 * longer run does not shrink; half of it needs err^2 / ((whole/2)^2 - ref^2) times the run. */
static void print_eta_i_line(const mpc_observables *o, int id, FILE *out, const mpc_obs_cost *c)
{
    const mpc_obs_stat *st = &o->stat[id][0];
    const char *label = OBS[id].label;
    char cost[400];
    if (o->sc->derived.gamma_dot == 0) {
        fprintf(out, "  %s: not defined without shear (it divides by the shear rate)\n", label);
        return;
    }
    double whole = hypot(st->err, st->ref), room = whole * whole / 4 - st->ref * st->ref;
    if (st->too_short) {
        obs_error_text(st, c, 4, cost, sizeof cost);
        fprintf(out, "  %s = %.4g (too short a run for an error bar) %s\n", label, st->mean, cost);
    } else {
        if (room > 0)
            obs_error_text(st, c, st->err * st->err / room, cost, sizeof cost);
        else
            snprintf(cost, sizeof cost, "after %.4g %s; +- %.2g needs a better eta_out first (its "
                     "error alone gives +- %.2g: mpcves reference --target-error)", c->time,
                     c->unit, whole / 2, st->ref);
        fprintf(out, "  %s = %.4g +- %.2g %s\n", label, st->mean, whole, cost);
    }
    if (OBS[id].note)
        fprintf(out, "    (%s)\n", OBS[id].note);
    double ratio = o->sc->derived.stress_ratio;
    if (id == OBS_ETA_INTRINSIC_STRIP && ratio > MPC_COMPRESSION_NOTE)
        fprintf(out, "    (but the flow's viscous stress is %.3g of the pressure, eta_out gamma_dot / (n kT): it "
                "compresses the solvent around the vesicle and thins it farther out, which lifts this "
                "estimator above the wall stress; in the paper's channel (R0 = 7.6, the default strip) by "
                "about 0.6 at 0.28 and 0.13 at 0.11; read the wall stress, which the compression moved by "
                "-0.08 at 0.28; a denser solvent or a larger R0 lowers the ratio; docs/stresslet.md)\n",
                ratio);
}

/* The components of a sum in units of eta_out gamma_dot S0, named by the entry's columns. */
static void print_parts_line(const mpc_observables *o, int id, FILE *out)
{
    const mpc_derived *d = &o->sc->derived;
    double unit = d->eta_out * d->gamma_dot * d->s0;
    if (unit == 0)
        return;
    const char *name = OBS[id].columns;
    fprintf(out, "    %s", OBS[id].label);
    for (int k = 0; k < o->width[id]; k++) {
        size_t len = strcspn(name, ",");
        const mpc_obs_stat *st = &o->stat[id][k];
        fprintf(out, "%s %.*s %.4g +- %.2g", k ? "," : "", (int)len, name, st->mean / unit,
                st->err / unit);
        name += len + (name[len] ? 2 : 0);
    }
    fprintf(out, "\n");
}

void obs_print_summary(const mpc_observables *o, FILE *out, const mpc_obs_cost *cost)
{
    for (int id = 0; id < OBS_COUNT; id++) {
        summary_kind k = OBS[id].summary;
        if (o->series[id] && (k == SUM_MEAN || k == SUM_MEAN_SD || k == SUM_MAX))
            print_mean_line(o, id, out, cost);
    }
    for (int id = 0; id < OBS_COUNT; id++) {
        if (!o->active[id])
            continue;
        switch (OBS[id].summary) {
        case SUM_FORMULA: print_formula_line(o, id, out, cost); break;
        case SUM_ETA_I: print_eta_i_line(o, id, out, cost); break;
        case SUM_PARTS: print_parts_line(o, id, out); break;
        default: break;
        }
    }
}

int obs_kept_count(const mpc_observables *o)
{
    int n = 0;
    for (int id = 0; id < OBS_COUNT; id++)
        if (o->series[id])
            n += o->width[id];
    return n;
}

mpc_series *obs_kept_series(mpc_observables *o, int i, char *name, size_t len)
{
    for (int id = 0; id < OBS_COUNT; id++) {
        if (!o->series[id])
            continue;
        if (i < o->width[id]) {
            if (o->width[id] == 1)
                snprintf(name, len, "%s", OBS[id].name);
            else
                snprintf(name, len, "%s.%d", OBS[id].name, i);
            return &o->series[id][i];
        }
        i -= o->width[id];
    }
    return NULL;
}

int obs_targets_parse(mpc_observables *o, const char *spec, char *err, size_t len)
{
    o->ntargets = 0;
    size_t lead = strspn(spec, " \t"), spec_len = strlen(spec + lead);
    while (spec_len && isspace((unsigned char)spec[lead + spec_len - 1]))
        spec_len--;
    if (spec_len == 4 && !strncmp(spec + lead, "none", 4))
        return 0;
    for (const char *p = spec;; p++) { /* items between commas, blanks around each dropped */
        size_t n = strcspn(p, ",");
        const char *b = p, *e = p + n;
        while (b < e && isspace((unsigned char)*b)) b++;
        while (e > b && isspace((unsigned char)e[-1])) e--;
        if (b == e) {
            snprintf(err, len, "[run] target_error: '%s' has an empty entry (a comma too many?); "
                               "separate the targets by single commas, e.g. "
                               "\"eta_intrinsic_strip:0.1, inclination:0.01\"", spec);
            return -1;
        }
        char item[128], name[96];
        if (e - b >= (long)sizeof item) {
            snprintf(err, len, "[run] target_error: '%.40s...' is longer than %zu characters; give "
                               "name:error, e.g. eta_intrinsic_strip:0.1", b, sizeof item - 1);
            return -1;
        }
        snprintf(item, sizeof item, "%.*s", (int)(e - b), b);
        char *colon = strchr(item, ':'), *end;
        double target = colon ? strtod(colon + 1, &end) : NAN;
        if (!colon || end == colon + 1 || *end || !(target > 0) || !isfinite(target)) {
            snprintf(err, len, "[run] target_error: '%s' is not name:error with an error > 0, e.g. "
                               "eta_intrinsic_strip:0.1", item);
            return -1;
        }
        snprintf(name, sizeof name, "%.*s", (int)(colon - item), item);
        char *dot = strchr(name, '.');
        int k = 0;
        if (dot) { /* .k: digits only (viscosity.abc is no index), and only on a vector */
            char *kend;
            long kk = strtol(dot + 1, &kend, 10);
            k = isdigit((unsigned char)dot[1]) && !*kend && kk < 1 << 20 ? (int)kk : -1;
            *dot = '\0';
        }
        int id = -1;
        for (int q = 0; q < OBS_COUNT; q++)
            if (!strcmp(OBS[q].name, name))
                id = q;
        if (id < 0 || !o->active[id] || !o->series[id] || k < 0 || k >= o->width[id] ||
            (dot && o->width[id] == 1)) {
            char kept[600] = "";
            for (int q = 0; q < OBS_COUNT; q++)
                if (o->series[q]) {
                    size_t used = strlen(kept);
                    snprintf(kept + used, sizeof kept - used, "%s%s%s", used ? ", " : "",
                             OBS[q].name, o->width[q] > 1 ? ".k" : "");
                }
            snprintf(err, len, "[run] target_error: '%s%s%s' is not a mean this scene keeps; it "
                               "keeps: %s", name, dot ? "." : "", dot ? dot + 1 : "", kept);
            return -1;
        }
        for (int t = 0; t < o->ntargets; t++)
            if (o->target[t].id == id && o->target[t].k == k) {
                snprintf(err, len, "[run] target_error: '%s' is named twice; give each mean one target",
                         item);
                return -1;
            }
        if (o->ntargets == OBS_MAX_TARGETS) {
            snprintf(err, len, "[run] target_error: at most %d targets", OBS_MAX_TARGETS);
            return -1;
        }
        o->target[o->ntargets++] = (mpc_obs_target){id, k, target};
        p += n;
        if (!*p)
            return 0;
    }
}

int obs_targets_met(const mpc_observables *o, char *line, size_t len)
{
    int met = o->ntargets > 0;
    line[0] = '\0';
    for (int t = 0; t < o->ntargets; t++) {
        const mpc_obs_target *g = &o->target[t];
        const mpc_series *v = &o->series[g->id][g->k];
        size_t n = v->n - obs_discarded(o, v->n);
        mpc_mean_error me = kept_error(o, g->id, g->k);
        double e = n >= OBS_TARGET_MIN_SAMPLES ? me.err : NAN;
        met &= e < g->error && !me.too_short;
        char name[112];
        if (o->width[g->id] > 1)
            snprintf(name, sizeof name, "%s.%d", OBS[g->id].name, g->k);
        else
            snprintf(name, sizeof name, "%s", OBS[g->id].name);
        size_t used = strlen(line);
        snprintf(line + used, len - used, "%s%s +-%.4g %s %.4g", t ? ", " : "", name, e,
                 e < g->error ? "<" : ">=", g->error);
    }
    return met;
}

void obs_print_table(FILE *out)
{
    static const char *const WIDTH[] = {"[T]", "[T][2]", "[T][L_y]", "[T][2 (nmax+1)]",
                                        "[T][nmax+1]", "[T][N_p][2]", "[T][7]"};
    static const char *const WHEN[] = {"always", "walls in motion", "walls", "body force",
                                       "vesicle"};
    fprintf(out, "| observable | path in OUTPUT.h5 | shape | unit | written when | filled by | "
                 "combined | summary | meaning |\n|---|---|---|---|---|---|---|---|---|\n");
    for (int id = 0; id < OBS_COUNT; id++) {
        const obs_spec *s = &OBS[id];
        char path[96];
        if (!s->written)
            snprintf(path, sizeof path, "(summary and checkpoint only)");
        else if (s->width == W_BEADS)
            snprintf(path, sizeof path, "`particles/membrane/position/value`");
        else
            snprintf(path, sizeof path, "`observables/%s/value`", s->name);
        char unit[128];
        snprintf(unit, sizeof unit, "%s%s%s%s%s", *s->unit ? "`" : "-", s->unit, *s->unit ? "`" : "",
                 s->columns ? "; " : "", s->columns ? s->columns : "");
        fprintf(out, "| `%s` | %s | %s | %s | %s | %s | %s | %s | %s |\n", s->name, path,
                WIDTH[s->width], unit, WHEN[s->when], s->stage, REDUCE_TEXT[s->reduce],
                s->summary == SUM_NONE ? (s->kept ? "kept" : "-") : s->label, s->meaning);
    }
}
