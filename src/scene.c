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

typedef enum { K_INT, K_LONG, K_REAL, K_BOOL, K_STRING, K_ENUM } key_kind;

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
     "H5MD output file (overwritten); -o on the command line overrides it", OFF(output)},
};
#define NKEYS ((int)(sizeof KEYS / sizeof KEYS[0]))

typedef struct {
    const char *path;
    char *value[NKEYS];
    char origin[NKEYS][160]; /* "FILE" or "--set section.key" for messages */
    char *err;
    size_t errlen;
    int failed;
} parse_state;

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
            fail(ps, "%s: unknown section [%s] (key '%s'); sections are [box], [solvent], [walls], [run]",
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
    int bad = ks->kind == K_REAL ? parse_real(s, &v) : parse_integer(s, &v);
    if (bad) {
        fail(ps, "%s: [%s] %s = '%s' is not %s number; expected %s (%s), e.g. %s = %s",
             ps->origin[k], ks->section, ks->name, s, ks->kind == K_REAL ? "a" : "an integer", range,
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
    sc->gamma_dot = sc->walls_enabled ? 2.0 * sc->wall_velocity / sc->cells_y : 0.0;
    sc->eta_formula = theory_viscosity(sc->density, sc->dt, sc->kT, 1.0);
    sc->mach = fabs(sc->wall_velocity) / sqrt(2.0 * sc->kT);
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
    if (!ps.failed)
        derive(&ps, sc);
    for (int k = 0; k < NKEYS; k++)
        free(ps.value[k]);
    return ps.failed ? -1 : 0;
}

void scene_visit(const mpc_scene *sc, scene_visit_fn fn, void *user)
{
    for (int k = 0; k < NKEYS; k++) {
        const key_spec *ks = &KEYS[k];
        const char *field = (const char *)sc + ks->offset;
        char buf[600];
        switch (ks->kind) {
        case K_INT: snprintf(buf, sizeof buf, "%d", *(const int *)field); break;
        case K_LONG: snprintf(buf, sizeof buf, "%ld", *(const long *)field); break;
        case K_REAL: snprintf(buf, sizeof buf, "%.17g", *(const double *)field); break;
        case K_BOOL: snprintf(buf, sizeof buf, "%s", *(const int *)field ? "true" : "false"); break;
        case K_STRING: snprintf(buf, sizeof buf, "%s", field); break;
        case K_ENUM: {
            int idx = *(const int *)field;
            const char *c = ks->choices;
            for (int i = 0; i < idx; i++)
                c += strcspn(c, "|") + 1;
            snprintf(buf, sizeof buf, "%.*s", (int)strcspn(c, "|"), c);
            break;
        }
        }
        fn(user, ks->section, ks->name, buf, ks->unit, ks->meaning);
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
