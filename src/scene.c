/* scene.c — the key table and the parser built on it (see scene.h).
 *
 * Values are collected as text first (file, then --set overrides), then converted and checked key by
 * key, so that a message can name where a bad value came from. Numbers are parsed strictly: trailing
 * junk, NaN and infinities are errors. A text after '#' or ';' following whitespace is a comment.
 */
#include "scene.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include <ini.h>

#include "error.h"
#include "theory.h"

typedef enum { K_INT, K_LONG, K_REAL, K_REAL_AUTO, K_BOOL, K_STRING, K_ENUM } key_kind;
/* K_REAL_AUTO: a real, or 'auto' (stored as NaN) for a value the program derives. */

typedef struct {
    const char *section, *name;
    key_kind kind;
    const char *def; /* NULL: required */
    double min, max; /* allowed range; open ends flagged below */
    int min_open, max_open;
    const char *choices; /* K_ENUM: "a|b|c", index = stored value */
    const char *unit, *meaning;
    size_t offset;
} key_spec;

#define OFF(f) offsetof(mpc_scene, f)
#define BIG 1e300

static const key_spec KEYS[] = {
    {"box", "cells_x", K_INT, NULL, 1, 1e6, 0, 0, NULL, "cells",
     "channel length L_x along the flow (periodic)", OFF(cells_x)},
    {"box", "cells_y", K_INT, NULL, 2, 1e6, 0, 0, NULL, "cells",
     "channel width L_y between the walls", OFF(cells_y)},

    {"solvent", "density", K_REAL, "10", 1, 1e4, 1, 0, NULL, "particles/cell",
     "mean number n of solvent particles per cell", OFF(density)},
    {"solvent", "dt", K_REAL, "0.1", 0, 10, 1, 0, NULL, "time",
     "collision time step dt_s", OFF(dt)},
    {"solvent", "kT", K_REAL, "1", 0, 1e6, 1, 0, NULL, "energy", "thermal energy", OFF(kT)},
    {"solvent", "collision", K_ENUM, "at+a", 0, 0, 0, 0, "at+a|at-a", "-",
     "collision rule: Andersen thermostat with (at+a) or without (at-a) angular-momentum conservation",
     OFF(collision)},
    {"solvent", "grid_shift", K_BOOL, "true", 0, 0, 0, 0, NULL, "-",
     "random shift of the collision grid each step (Galilean invariance)", OFF(grid_shift)},
    {"solvent", "body_force", K_REAL, "0", -BIG, BIG, 0, 0, NULL, "a/time^2",
     "force per unit mass along x (Poiseuille flow); needs walls", OFF(body_force)},
    {"solvent", "initial_flow", K_ENUM, "steady", 0, 0, 0, 0, "steady|rest", "-",
     "start from the steady profile (Couette line plus Poiseuille parabola) or at rest",
     OFF(initial_flow)},

    {"solvent", "mach", K_REAL_AUTO, "auto", 0, 1, 1, 0, NULL, "-",
     "target Mach number v_wall/sqrt(2 kT/m_out); with a vesicle it sets dt (auto: dt is given)",
     OFF(mach_target)},

    {"walls", "enabled", K_BOOL, "true", 0, 0, 0, 0, NULL, "-",
     "walls at y = 0 and y = L_y; false makes y periodic (bulk fluid)", OFF(walls_enabled)},
    {"walls", "velocity", K_REAL, "0", -BIG, BIG, 0, 0, NULL, "a/time",
     "v_wall: the top wall moves at +v_wall, the bottom one at -v_wall", OFF(wall_velocity)},

    {"run", "steps", K_LONG, NULL, 1, 1e15, 0, 0, NULL, "steps", "number of collision steps",
     OFF(steps)},
    {"run", "seed", K_LONG, "1", 0, 4294967295.0, 0, 0, NULL, "-",
     "random seed; each rank draws from its own stream derived from it", OFF(seed)},
    {"run", "sample_every", K_LONG, "100", 1, 1e15, 0, 0, NULL, "steps",
     "observables are averaged over and written every this many steps", OFF(sample_every)},
    {"run", "profile_every", K_LONG, "10", 1, 1e15, 0, 0, NULL, "steps",
     "the velocity profile is accumulated every this many steps", OFF(profile_every)},
    {"run", "discard", K_REAL, "0.1", 0, 1, 0, 1, NULL, "fraction",
     "leading fraction of samples left out of the end-of-run statistics", OFF(discard)},
    {"run", "progress_interval", K_REAL, "10", 0, 1e9, 1, 0, NULL, "s (wall clock)",
     "a progress line is printed at most this often", OFF(progress_interval)},
    {"run", "output", K_STRING, "mpcves.h5", 0, 0, 0, 0, NULL, "path",
     "H5MD output file (overwritten, 'none' for no file); -o on the command line overrides it",
     OFF(output)},

    {"run", "checkpoint", K_STRING, "auto", 0, 0, 0, 0, NULL, "path",
     "checkpoint file (auto: the output's name with .ckpt.h5; none: no checkpoints)",
     OFF(checkpoint)},
    {"run", "checkpoint_every", K_LONG, "0", 0, 1e15, 0, 0, NULL, "steps",
     "write a checkpoint every this many steps (0: only at the end and when told to stop)",
     OFF(checkpoint_every)},
    {"run", "max_hours", K_REAL, "0", 0, 1e6, 0, 0, NULL, "h (wall clock)",
     "stop with a checkpoint before this much time has passed (0: no limit)", OFF(max_hours)},

    {"run", "fields_every", K_LONG, "0", 0, 1e15, 0, 0, NULL, "steps",
     "write time-averaged flow fields (OUTPUT.fields.h5, OUTPUT.xdmf) every this many steps; "
     "0: none; a multiple of sample_every", OFF(fields_every)},

    {"vesicle", "reduced_area", K_REAL, "0.8", 0.3, 1, 0, 0, NULL, "-",
     "S* = S0 / (pi R0^2)", OFF(reduced_area)},
    {"vesicle", "radius", K_REAL, "7.6", 0, 1e4, 1, 0, NULL, "cells",
     "R0 = L0 / (2 pi), L0 the contour length", OFF(radius)},
    {"vesicle", "beads", K_INT, "480", 8, 1e6, 0, 0, NULL, "-", "N_p, beads on the ring",
     OFF(beads)},
    {"vesicle", "viscosity_contrast", K_REAL, "1", 0, 1e3, 1, 0, NULL, "-",
     "lambda = m_in / m_out, mass of the inner fluid's particles", OFF(viscosity_contrast)},
    {"vesicle", "bending", K_REAL, "6.58", 0, 1e6, 1, 0, NULL, "-", "kappa / (kT R0)",
     OFF(bending)},
    {"vesicle", "reduced_shear_rate", K_REAL, "1", 0, 1e6, 0, 0, NULL, "-",
     "gamma_dot* = gamma_dot tau_c; sets v_wall", OFF(reduced_shear_rate)},
    {"vesicle", "substeps", K_INT, "64", 1, 1e6, 0, 0, NULL, "-",
     "n_sub = dt_s / dt_p, Verlet substeps per collision step", OFF(substeps)},
    {"vesicle", "bead_mass", K_REAL, "3", 0, 1e6, 1, 0, NULL, "m_out", "m_p", OFF(bead_mass)},
    {"vesicle", "bond_stiffness", K_REAL, "300", 0, 1e9, 1, 0, NULL, "kT", "kappa_h",
     OFF(bond_stiffness)},
    {"vesicle", "area_stiffness", K_REAL, "4e-4", 0, 1e9, 0, 0, NULL, "kT", "kappa_S",
     OFF(area_stiffness)},
    {"vesicle", "x0", K_REAL_AUTO, "auto", -1e9, 1e9, 0, 0, NULL, "cells",
     "initial centre x (auto: L_x / 2)", OFF(x0)},
    {"vesicle", "y0", K_REAL_AUTO, "auto", -1e9, 1e9, 0, 0, NULL, "cells",
     "initial centre height (auto: L_y / 2)", OFF(y0)},
    {"vesicle", "eta_out", K_REAL_AUTO, "auto", 0, 1e9, 1, 0, NULL, "m_out/time",
     "reference outer viscosity, e.g. from a matching solvent run (auto: the formula)",
     OFF(eta_out_given)},
    {"vesicle", "eta_out_error", K_REAL, "0", 0, 1e9, 0, 0, NULL, "m_out/time",
     "error bar of vesicle.eta_out; it enters the error bar of <eta_I>", OFF(eta_out_error)},
    {"vesicle", "modes", K_INT, "16", 2, 1e4, 0, 0, NULL, "-",
     "highest Fourier mode of the shape spectrum", OFF(modes)},
    {"vesicle", "disk_radius", K_REAL, "1", 0.5, 5, 0, 0, NULL, "r0",
     "r_v, radius of the beads' rough disks (the paper: r_v = r0)", OFF(disk_factor)},
    {"vesicle", "skip_collision", K_BOOL, "true", 0, 0, 0, 0, NULL, "-",
     "solvent particles that scattered off a bead skip that step's collision (the paper's rule)",
     OFF(skip_collision)},
    {"vesicle", "coupling", K_ENUM, "normal", 0, 0, 0, 0, "paper|normal", "-",
     "when a particle scatters off the membrane: paper, off the nearest bead within r_v it approaches "
     "(lets particles through between beads); normal, whenever it is within r_v of its nearest bond "
     "and heads through it (relative to the bond), particles found across sent back",
     OFF(coupling)},
    {"vesicle", "accept_limits", K_BOOL, "false", 0, 0, 0, 0, NULL, "-",
     "run even if Re > 0.15, Ma > 0.25 or omega dt_p > 0.5 (never past omega dt_p >= 2)",
     OFF(accept_limits)},
};
#define NKEYS ((int)(sizeof KEYS / sizeof KEYS[0]))

typedef struct {
    const char *path;
    char *value[NKEYS];
    char origin[NKEYS][160]; /* "FILE" or "--set section.key" for messages */
    char *err;
    size_t errlen;
    int failed;
    int has_vesicle; /* the text has a [vesicle] header or a vesicle.* override */
} parse_state;

static int given(const parse_state *ps, const char *section, const char *name);

static void fail(parse_state *ps, const char *fmt, ...)
{
    if (ps->failed)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(ps->err, ps->errlen, fmt, ap);
    va_end(ap);
    ps->failed = 1;
}

static char *copy_text(const char *t)
{
    size_t n = strlen(t) + 1;
    return memcpy(mpc_malloc(n), t, n);
}

#define FAIL_RETURN(...)                                                                           \
    do {                                                                                           \
        fail(__VA_ARGS__);                                                                         \
        return;                                                                                    \
    } while (0)

static int find_key(const char *section, const char *name)
{
    for (int k = 0; k < NKEYS; k++)
        if (!strcmp(KEYS[k].section, section) && !strcmp(KEYS[k].name, name))
            return k;
    return -1;
}

static int section_known(const char *section)
{
    for (int k = 0; k < NKEYS; k++)
        if (!strcmp(KEYS[k].section, section))
            return 1;
    return 0;
}

/* "a, b, c" list of the keys of a section, for messages. */
static void section_keys(const char *section, char *buf, size_t len)
{
    buf[0] = '\0';
    for (int k = 0; k < NKEYS; k++) {
        if (strcmp(KEYS[k].section, section))
            continue;
        if (buf[0])
            strncat(buf, ", ", len - strlen(buf) - 1);
        strncat(buf, KEYS[k].name, len - strlen(buf) - 1);
    }
}

static void strip(char *s)
{
    /* inline comment: '#' or ';' after whitespace (or at the start) */
    for (char *p = s; *p; p++)
        if ((*p == '#' || *p == ';') && (p == s || isspace((unsigned char)p[-1]))) {
            *p = '\0';
            break;
        }
    size_t n = strlen(s);
    while (n && isspace((unsigned char)s[n - 1]))
        s[--n] = '\0';
    size_t lead = strspn(s, " \t");
    memmove(s, s + lead, strlen(s + lead) + 1);
}

static void set_value(parse_state *ps, const char *section, const char *name, const char *value,
                      const char *origin)
{
    int k = find_key(section, name);
    if (k < 0) {
        char known[512];
        if (section_known(section)) {
            section_keys(section, known, sizeof known);
            fail(ps, "%s: unknown key '%s' in [%s]; the keys of [%s] are: %s", origin, name,
                 section, section, known);
        } else {
            fail(ps, "%s: unknown section [%s] (key '%s'); sections are [box], [solvent], [walls], [run], [vesicle]",
                 origin, section, name);
        }
        return;
    }
    if (ps->value[k] && !strncmp(origin, ps->path, strlen(ps->path)) &&
        !strncmp(ps->origin[k], ps->path, strlen(ps->path))) {
        fail(ps, "%s: key '%s' appears twice in [%s]; keep one", origin, name, section);
        return;
    }
    free(ps->value[k]);
    ps->value[k] = copy_text(value);
    strip(ps->value[k]);
    snprintf(ps->origin[k], sizeof ps->origin[k], "%s", origin);
}

static int on_ini_entry(void *user, const char *section, const char *name, const char *value)
{
    parse_state *ps = user;
    set_value(ps, section, name, value ? value : "", ps->path);
    return !ps->failed;
}

static void describe_range(const key_spec *ks, char *buf, size_t len)
{
    switch (ks->kind) {
    case K_BOOL: snprintf(buf, len, "true or false"); return;
    case K_REAL_AUTO:
        if (ks->min <= -1e9 && ks->max >= 1e9)
            snprintf(buf, len, "auto or a real");
        else
            snprintf(buf, len, "auto or a real in %c%.10g, %.10g%c", ks->min_open ? '(' : '[',
                     ks->min, ks->max, ks->max_open ? ')' : ']');
        return;
    case K_STRING: snprintf(buf, len, "a non-empty text"); return;
    case K_ENUM: {
        snprintf(buf, len, "one of: ");
        const char *c = ks->choices;
        while (*c) {
            size_t n = strcspn(c, "|");
            strncat(buf, c, n < len - strlen(buf) - 1 ? n : len - strlen(buf) - 1);
            c += n;
            if (*c == '|') {
                strncat(buf, ", ", len - strlen(buf) - 1);
                c++;
            }
        }
        return;
    }
    default: break;
    }
    const char *what = ks->kind == K_REAL ? "a real" : "an integer";
    if (ks->min <= -BIG && ks->max >= BIG)
        snprintf(buf, len, "%s", what);
    else if (ks->max >= BIG)
        snprintf(buf, len, "%s %s %.10g", what, ks->min_open ? ">" : ">=", ks->min);
    else
        snprintf(buf, len, "%s in %c%.10g, %.10g%c", what, ks->min_open ? '(' : '[', ks->min, ks->max,
                 ks->max_open ? ')' : ']');
}

static int parse_real(const char *s, double *out)
{
    if (!*s)
        return -1;
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (*end || errno == ERANGE || !isfinite(v))
        return -1;
    *out = v;
    return 0;
}

static int parse_integer(const char *s, double *out)
{
    if (!*s)
        return -1;
    char *end;
    errno = 0;
    long long v = strtoll(s, &end, 10);
    if (*end || errno == ERANGE)
        return -1;
    *out = (double)v;
    return 0;
}

static void convert(parse_state *ps, int k, mpc_scene *sc)
{
    const key_spec *ks = &KEYS[k];
    const char *s = ps->value[k];
    char *field = (char *)sc + ks->offset;
    char range[256];
    describe_range(ks, range, sizeof range);
    const char *def = ks->def ? ks->def : "";

    if (ks->kind == K_STRING) {
        if (!*s || strlen(s) >= sizeof sc->output)
            fail(ps, "%s: [%s] %s = '%s' is not allowed; expected %s", ps->origin[k], ks->section,
                 ks->name, s, range);
        else
            snprintf(field, sizeof sc->output, "%s", s);
        return;
    }
    if (ks->kind == K_BOOL) {
        if (!strcmp(s, "true") || !strcmp(s, "yes") || !strcmp(s, "1"))
            *(int *)field = 1;
        else if (!strcmp(s, "false") || !strcmp(s, "no") || !strcmp(s, "0"))
            *(int *)field = 0;
        else
            fail(ps, "%s: [%s] %s = '%s' is not a boolean; expected true or false", ps->origin[k],
                 ks->section, ks->name, s);
        return;
    }
    if (ks->kind == K_ENUM) {
        int idx = 0;
        const char *c = ks->choices;
        while (*c) {
            size_t n = strcspn(c, "|");
            if (strlen(s) == n && !strncmp(s, c, n)) {
                *(int *)field = idx;
                return;
            }
            c += n + (c[n] == '|');
            idx++;
        }
        if (!strcmp(ks->name, "collision") && !strcmp(s, "srd"))
            fail(ps, "%s: [solvent] collision = srd is not implemented yet; expected %s",
                 ps->origin[k], range);
        else
            fail(ps, "%s: [%s] %s = '%s' is not allowed; expected %s", ps->origin[k], ks->section,
                 ks->name, s, range);
        return;
    }
    double v;
    if (ks->kind == K_REAL_AUTO && !strcmp(s, "auto")) {
        *(double *)field = NAN;
        return;
    }
    int real = ks->kind == K_REAL || ks->kind == K_REAL_AUTO;
    int bad = real ? parse_real(s, &v) : parse_integer(s, &v);
    if (bad) {
        fail(ps, "%s: [%s] %s = '%s' is not %s number; expected %s (%s), e.g. %s = %s",
             ps->origin[k], ks->section, ks->name, s, real ? "a" : "an integer", range,
             ks->unit, ks->name, *def ? def : "1");
        return;
    }
    int below = ks->min_open ? v <= ks->min : v < ks->min;
    int above = ks->max_open ? v >= ks->max : v > ks->max;
    if (below || above) {
        fail(ps, "%s: [%s] %s = %s is out of range; expected %s (%s)", ps->origin[k], ks->section,
             ks->name, s, range, ks->unit);
        return;
    }
    if (ks->kind == K_INT)
        *(int *)field = (int)v;
    else if (ks->kind == K_LONG)
        *(long *)field = (long)v;
    else
        *(double *)field = v;
}

static int given(const parse_state *ps, const char *section, const char *name)
{
    int k = find_key(section, name);
    return k >= 0 && ps->value[k] && !strstr(ps->origin[k], "(default)");
}

/* Derived parameters of a vesicle scene (paper section 2): the shear follows from gamma_dot*, dt from a
 * target Mach number if one is given; the paper's limits and the integrator's stability are checked. */
static void derive_vesicle(parse_state *ps, mpc_scene *sc)
{
    const char *p = ps->path;
    const double R0 = sc->radius, kT = sc->kT, n = sc->density;
    if (!sc->walls_enabled)
        FAIL_RETURN(ps, "%s: a [vesicle] needs walls; set [walls] enabled = true", p);
    if (given(ps, "walls", "velocity"))
        FAIL_RETURN(ps, "%s: with a [vesicle], v_wall follows from vesicle.reduced_shear_rate; "
                        "remove [walls] velocity", p);
    if (sc->body_force != 0)
        FAIL_RETURN(ps, "%s: [solvent] body_force is not supported with a [vesicle]; set it to 0", p);
    sc->kappa = sc->bending * kT * R0;
    sc->l0 = 2 * M_PI * R0;
    sc->r0 = sc->l0 / sc->beads;
    sc->disk_radius = sc->disk_factor * sc->r0;
    sc->s0 = sc->reduced_area * M_PI * R0 * R0;
    const double ly = sc->cells_y, R3 = R0 * R0 * R0;
    if (!isnan(sc->mach_target)) {
        if (!isnan(sc->eta_out_given))
            FAIL_RETURN(ps, "%s: [solvent] mach derives dt through the formula viscosity; it cannot be "
                            "combined with [vesicle] eta_out: give solvent.dt instead", p);
        /* eta(dt) = A dt + B/dt must equal the eta that gives v_wall = Ma sqrt(2 kT). */
        double A = kT * (n * n / (n - 1) - 0.5 * n), B = (n - 1.4) / 24.0;
        double target = sc->reduced_shear_rate * sc->kappa * ly / (2 * R3 * sc->mach_target * sqrt(2 * kT));
        double disc = target * target - 4 * A * B;
        if (disc < 0)
            FAIL_RETURN(ps, "%s: [solvent] mach = %g cannot be reached: it needs eta = %.4g but the "
                            "formula viscosity at n = %g is at least %.4g; lower the Mach number",
                        p, sc->mach_target, target, n, 2 * sqrt(A * B));
        sc->dt = (target - sqrt(disc)) / (2 * A); /* the small-dt (collisional) branch */
        sc->eta_formula = theory_viscosity(n, sc->dt, kT, 1.0);
    }
    sc->eta_out_from_formula = isnan(sc->eta_out_given);
    sc->eta_out = sc->eta_out_from_formula ? sc->eta_formula : sc->eta_out_given;
    sc->gamma_dot = sc->reduced_shear_rate * sc->kappa / (sc->eta_out * R3);
    sc->wall_velocity = 0.5 * sc->gamma_dot * ly;
    sc->mach = sc->wall_velocity / sqrt(2 * kT);
    sc->tau_c = sc->eta_out * R3 / sc->kappa;
    sc->reynolds = sc->gamma_dot * n * R0 * R0 / sc->eta_out;
    sc->peclet = 4 * M_PI * sc->reduced_shear_rate * sc->bending;
    sc->phi = sc->s0 / (sc->cells_x * ly);
    if (isnan(sc->x0))
        sc->x0 = 0.5 * sc->cells_x;
    if (isnan(sc->y0))
        sc->y0 = 0.5 * ly;

    /* Fastest membrane modes (see DESIGN.md): bonds, bending, area breathing. */
    double mp = sc->bead_mass, r0 = sc->r0;
    double w_bond = 2 * sqrt(sc->bond_stiffness / (r0 * r0) / mp);
    double w_bend = 4 * sqrt(sc->kappa / (mp * r0 * r0 * r0));
    double w_area = r0 * sqrt(sc->beads * sc->area_stiffness / (r0 * r0 * r0 * r0) / mp);
    sc->omega_max = w_bond;
    sc->omega_mode = "bond";
    if (w_bend > sc->omega_max) {
        sc->omega_max = w_bend;
        sc->omega_mode = "bending";
    }
    if (w_area > sc->omega_max) {
        sc->omega_max = w_area;
        sc->omega_mode = "area";
    }
    sc->omega_dtp = sc->omega_max * sc->dt / sc->substeps;

    double half_height = sqrt(sc->reduced_area) * R0 + sc->disk_radius; /* b <= sqrt(S*) R0 */
    if (sc->y0 - half_height <= 0 || sc->y0 + half_height >= ly)
        FAIL_RETURN(ps, "%s: [vesicle] y0 = %g puts the vesicle (half height %.3g) outside the channel "
                        "0 < y < %g; choose y0 in (%.3g, %.3g)",
                    p, sc->y0, half_height, ly, half_height, ly - half_height);
    if (4 * R0 >= sc->cells_x)
        FAIL_RETURN(ps, "%s: [box] cells_x = %d is too short for a vesicle of radius %g; use at least "
                        "%d", p, sc->cells_x, R0, (int)ceil(4 * R0) + 1);
    if (sc->omega_dtp >= 2)
        FAIL_RETURN(ps, "%s: the membrane integrator is unstable: %s mode omega = %.4g, omega dt_p = "
                        "%.3g >= 2; raise [vesicle] substeps to at least %d",
                    p, sc->omega_mode, sc->omega_max, sc->omega_dtp,
                    (int)ceil(sc->omega_max * sc->dt / 0.3));
    if (sc->accept_limits)
        return;
    if (sc->reynolds > 0.15)
        FAIL_RETURN(ps, "%s: Re = %.3g exceeds the paper's limit 0.15; lower the shear (vesicle."
                        "reduced_shear_rate), raise the viscosity (smaller solvent.dt), or set "
                        "[vesicle] accept_limits = true", p, sc->reynolds);
    if (sc->mach > 0.25)
        FAIL_RETURN(ps, "%s: Ma = %.3g exceeds the paper's limit 0.25; use a smaller solvent.dt (or "
                        "solvent.mach), or set [vesicle] accept_limits = true", p, sc->mach);
    if (sc->omega_dtp > 0.5)
        FAIL_RETURN(ps, "%s: the membrane integrator is inaccurate: %s mode omega dt_p = %.3g > 0.5; "
                        "raise [vesicle] substeps to %d, or set [vesicle] accept_limits = true",
                    p, sc->omega_mode, sc->omega_dtp, (int)ceil(sc->omega_max * sc->dt / 0.3));
}

/* Checks between keys, and the derived parameters. */
static void derive(parse_state *ps, mpc_scene *sc)
{
    const char *p = ps->path;
    if (!sc->walls_enabled && sc->wall_velocity != 0)
        fail(ps, "%s: [walls] velocity = %g needs walls; set [walls] enabled = true or velocity = 0", p,
             sc->wall_velocity);
    if (!sc->walls_enabled && sc->body_force != 0)
        fail(ps, "%s: [solvent] body_force = %g needs walls to balance it; set [walls] enabled = true",
             p, sc->body_force);
    if (sc->profile_every > sc->sample_every)
        fail(ps, "%s: [run] profile_every = %ld exceeds sample_every = %ld; the profile is averaged "
                 "over each sample window, so use profile_every <= sample_every",
             p, sc->profile_every, sc->sample_every);
    if (sc->sample_every > sc->steps)
        fail(ps, "%s: [run] sample_every = %ld exceeds steps = %ld; nothing would be sampled", p,
             sc->sample_every, sc->steps);
    if (sc->fields_every && sc->fields_every % sc->sample_every)
        fail(ps, "%s: [run] fields_every = %ld must be a multiple of sample_every = %ld (so that each "
                 "field slice has a membrane sample beside it)", p, sc->fields_every, sc->sample_every);
    if (!sc->has_vesicle && !isnan(sc->mach_target))
        fail(ps, "%s: [solvent] mach derives dt only in a scene with a [vesicle]; give solvent.dt", p);
    sc->eta_formula = theory_viscosity(sc->density, sc->dt, sc->kT, 1.0);
    if (sc->has_vesicle && !ps->failed)
        derive_vesicle(ps, sc);
    sc->gamma_dot = sc->walls_enabled ? 2.0 * sc->wall_velocity / sc->cells_y : 0.0;
    sc->mach = fabs(sc->wall_velocity) / sqrt(2.0 * sc->kT);
    if (!strcmp(sc->checkpoint, "auto")) {
        size_t n = strlen(sc->output);
        if (!strcmp(sc->output, "none"))
            snprintf(sc->checkpoint, sizeof sc->checkpoint, "none");
        else if (n > 3 && !strcmp(sc->output + n - 3, ".h5"))
            snprintf(sc->checkpoint, sizeof sc->checkpoint, "%.*s.ckpt.h5", (int)(n - 3), sc->output);
        else
            snprintf(sc->checkpoint, sizeof sc->checkpoint, "%.500s.ckpt.h5", sc->output);
    }
}

int scene_fingerprint(const mpc_scene *sc, char *buf, size_t len)
{
    buf[0] = '\0';
    for (int k = 0; k < NKEYS; k++) {
        const key_spec *ks = &KEYS[k];
        /* keys that may change between the legs of a run */
        static const char *const free_keys[] = {"steps", "output", "checkpoint", "checkpoint_every",
                                                "max_hours", "progress_interval", NULL};
        int skip = 0;
        for (int f = 0; free_keys[f] && !strcmp(ks->section, "run"); f++)
            skip |= !strcmp(ks->name, free_keys[f]);
        if (skip || (!sc->has_vesicle && !strcmp(ks->section, "vesicle")))
            continue;
        char one[700];
        scene_value(sc, k, one, sizeof one);
        size_t used = strlen(buf);
        int w = snprintf(buf + used, len - used, "%s.%s=%s\n", ks->section, ks->name, one);
        if (w < 0 || (size_t)w >= len - used)
            return -1;
    }
    return 0;
}

int scene_parse(const char *path, const char *text, int noverrides, char *const *overrides,
                mpc_scene *sc, char *err, size_t errlen)
{
    parse_state ps = {.path = path, .err = err, .errlen = errlen};
    memset(sc, 0, sizeof *sc);
    snprintf(sc->path, sizeof sc->path, "%s", path);
    err[0] = '\0';

    int line = ini_parse_string(text, on_ini_entry, &ps);
    if (line > 0 && !ps.failed)
        fail(&ps, "%s:%d: not a 'key = value' line or a [section] header", path, line);

    /* A [vesicle] header (even with no keys under it) or a vesicle.* override turns the vesicle on. */
    for (const char *p = text; (p = strstr(p, "[vesicle]")); p++) {
        const char *q = p;
        while (q > text && (q[-1] == ' ' || q[-1] == '\t'))
            q--;
        if (q == text || q[-1] == '\n')
            ps.has_vesicle = 1;
    }
    for (int i = 0; i < noverrides; i++)
        if (!strncmp(overrides[i], "vesicle.", 8))
            ps.has_vesicle = 1;

    for (int i = 0; i < noverrides && !ps.failed; i++) {
        const char *o = overrides[i];
        const char *dot = strchr(o, '.'), *eq = strchr(o, '=');
        char origin[160];
        snprintf(origin, sizeof origin, "--set %.80s", o);
        if (!dot || !eq || dot > eq || dot == o || eq == dot + 1) {
            fail(&ps, "%s: expected --set section.key=value, e.g. --set solvent.dt=0.1", origin);
            break;
        }
        char section[64], name[64];
        snprintf(section, sizeof section, "%.*s", (int)(dot - o), o);
        snprintf(name, sizeof name, "%.*s", (int)(eq - dot - 1), dot + 1);
        snprintf(origin, sizeof origin, "--set %s.%s", section, name);
        set_value(&ps, section, name, eq + 1, origin);
    }

    for (int k = 0; k < NKEYS && !ps.failed; k++) {
        if (!ps.value[k]) {
            if (!KEYS[k].def) {
                fail(&ps, "%s: required key '%s' is missing from [%s]; add e.g. '%s = ...' (%s: %s)",
                     path, KEYS[k].name, KEYS[k].section, KEYS[k].name, KEYS[k].unit,
                     KEYS[k].meaning);
                break;
            }
            ps.value[k] = copy_text(KEYS[k].def);
            snprintf(ps.origin[k], sizeof ps.origin[k], "%s (default)", path);
        }
        convert(&ps, k, sc);
    }
    sc->has_vesicle = ps.has_vesicle;
    if (!ps.failed)
        derive(&ps, sc);
    for (int k = 0; k < NKEYS; k++)
        free(ps.value[k]);
    return ps.failed ? -1 : 0;
}

void scene_value(const mpc_scene *sc, int k, char *buf, size_t len)
{
    const key_spec *ks = &KEYS[k];
    const char *field = (const char *)sc + ks->offset;
    switch (ks->kind) {
    case K_INT: snprintf(buf, len, "%d", *(const int *)field); break;
    case K_LONG: snprintf(buf, len, "%ld", *(const long *)field); break;
    case K_REAL:
    case K_REAL_AUTO: {
        double v = *(const double *)field;
        if (isnan(v))
            snprintf(buf, len, "auto");
        else
            snprintf(buf, len, "%.15g", v);
        break;
    }
    case K_BOOL: snprintf(buf, len, "%s", *(const int *)field ? "true" : "false"); break;
    case K_STRING: snprintf(buf, len, "%s", field); break;
    case K_ENUM: {
        int idx = *(const int *)field;
        const char *c = ks->choices;
        for (int i = 0; i < idx; i++)
            c += strcspn(c, "|") + 1;
        snprintf(buf, len, "%.*s", (int)strcspn(c, "|"), c);
        break;
    }
    }
}

void scene_visit(const mpc_scene *sc, scene_visit_fn fn, void *user)
{
    for (int k = 0; k < NKEYS; k++) {
        char buf[600];
        scene_value(sc, k, buf, sizeof buf);
        fn(user, KEYS[k].section, KEYS[k].name, buf, KEYS[k].unit, KEYS[k].meaning);
    }
}

void scene_print_keys(FILE *out)
{
    fprintf(out, "| key | default | allowed | unit | meaning |\n|---|---|---|---|---|\n");
    for (int k = 0; k < NKEYS; k++) {
        char range[256];
        describe_range(&KEYS[k], range, sizeof range);
        fprintf(out, "| `%s.%s` | %s | %s | %s | %s |\n", KEYS[k].section, KEYS[k].name,
                KEYS[k].def ? KEYS[k].def : "**required**", range, KEYS[k].unit, KEYS[k].meaning);
    }
}
