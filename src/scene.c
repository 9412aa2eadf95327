/* scene.c — the key table and the parser built on it (see scene.h).
 *
 * Why this file is long (about 1000 lines): the key table (60 entries with their ranges, units and
 * meanings), the line parser and the validation with its one-line messages all read the table
 * and the parse state; they are kept together so the table stays private to them. Splitting it
 * into keys, parser and derivations (each with that state in a private header) is planned.
 *
 * Values are collected as text first (file, then --set overrides), then converted and checked key by
 * key, so that a message can name where a bad value came from. Numbers are parsed strictly: trailing
 * junk, NaN and infinities are errors. A text after '#' or ';' following whitespace is a comment.
 *
 * The file is read by the small line parser below (no line-length limit; inih's 200-character
 * INI_MAX_LINE and its continuation lines are gone, so the inih dependency can be dropped from
 * CMake): lines end in LF, CRLF or a lone CR; a UTF-8 byte-order mark is skipped at the start and
 * refused anywhere else; NUL and other control bytes, a header without its ']', an unknown section
 * (even an empty one) and a key before any section are refused with the line number. Leading
 * whitespace is ignored (there are no continuation lines).
 */
#include "scene.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "couple.h"
#include "error.h"
#include "h5io.h"
#include "solvent.h"
#include "theory.h"

typedef enum {
    K_INT = SCENE_INT,
    K_LONG = SCENE_LONG,
    K_REAL = SCENE_REAL,
    K_REAL_AUTO = SCENE_REAL_AUTO,
    K_BOOL = SCENE_BOOL,
    K_STRING = SCENE_STRING,
    K_ENUM = SCENE_ENUM,
    K_REAL_FILE = SCENE_REAL_FILE
} key_kind;
/* K_REAL_AUTO: a real, or 'auto' (stored as NaN) for a value the program derives.
 * K_REAL_FILE: the same, or the path of a file that holds the value (vesicle.eta_out: a reference
 * file of `mpcves reference`), kept in mpc_scene.eta_out_file; the driver reads the file. */

typedef struct {
    const char *section, *name;
    key_kind kind;
    const char *def; /* NULL: required */
    double min, max; /* allowed range; open ends flagged below */
    int min_open, max_open;
    const char *choices; /* K_ENUM: "a|b|c", index = stored value */
    const char *unit, *meaning;
    size_t offset;
    size_t effective; /* where the run's value is when a scene may derive it from other keys (in
                         mpc_scene.derived), else 0: the key's own */
} key_spec;

/* A key's place in mpc_scene, and for the keys a scene may derive from others, where the run's
 * value is (mpc_scene.derived). */
#define OFF(f) offsetof(mpc_scene, f), 0
#define OFF_DERIVED(f) offsetof(mpc_scene, f), offsetof(mpc_scene, derived.f)
#define BIG 1e300

static const key_spec KEYS[] = {
    {"box", "cells_x", K_INT, NULL, 1, 1e6, 0, 0, NULL, "cells",
     "channel length L_x along the flow (periodic)", OFF(cells_x)},
    {"box", "cells_y", K_INT, NULL, 2, 1e6, 0, 0, NULL, "cells",
     "channel width L_y between the walls", OFF(cells_y)},

    {"solvent", "density", K_REAL, "10", 1, 1e4, 1, 0, NULL, "particles/cell",
     "mean number n of solvent particles per cell", OFF(density)},
    {"solvent", "dt", K_REAL, "0.1", 0, 10, 1, 0, NULL, "time",
     "collision time step dt_s", OFF_DERIVED(dt)},
    {"solvent", "kT", K_REAL, "1", 0, 1e6, 1, 0, NULL, "energy", "thermal energy", OFF(kT)},
    {"solvent", "collision", K_ENUM, "at+a", 0, 0, 0, 0, "at+a|at-a|srd", "-",
     "collision rule: Andersen thermostat with (at+a) or without (at-a) angular-momentum "
     "conservation, or stochastic rotation (srd: conserves energy, not angular momentum)",
     OFF(collision)},
    {"solvent", "srd_angle", K_REAL, "130", 0, 180, 1, 1, NULL, "degrees",
     "srd: rotation angle alpha, by +alpha or -alpha at random per cell (130: the usual choice, "
     "collisional viscosity dominant and Schmidt number large at small dt)", OFF(srd_angle)},
    {"solvent", "srd_thermostat", K_BOOL, "true", 0, 0, 0, 0, NULL, "-",
     "srd: cell-level Maxwell-Boltzmann velocity scaling (SRD alone heats up under shear)",
     OFF(srd_thermostat)},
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
     "v_wall: the top wall moves at +v_wall, the bottom one at -v_wall", OFF_DERIVED(wall_velocity)},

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

    {"run", "target_error", K_STRING, "none", 0, 0, 0, 0, NULL, "observable:error",
     "stop (with a checkpoint, exit 0) once the block error of each named mean is below its target, "
     "e.g. 'eta_intrinsic_strip:0.1, inclination:0.01' (names: mpcves observables; NAME.k for "
     "component k); none: run all steps", OFF(target_error)},
    {"run", "min_steps", K_LONG, "0", 0, 1e15, 0, 0, NULL, "steps",
     "run.target_error is not checked before this step", OFF(min_steps)},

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
    {"vesicle", "eta_out", K_REAL_FILE, "auto", 0, 1e9, 1, 0, NULL, "m_out/time",
     "outer viscosity for gamma_dot, tau_c and eta_I: auto (the formula), a number, or a reference "
     "file REF.h5 of `mpcves reference` (its eta_out and error; its solvent keys must match)",
     OFF(eta_out_given)},
    {"vesicle", "eta_out_error", K_REAL, "0", 0, 1e9, 0, 0, NULL, "m_out/time",
     "error bar of a numeric vesicle.eta_out; it enters the error bars of <eta_I>",
     OFF(eta_out_error)},
    {"vesicle", "modes", K_INT, "16", 2, 1e4, 0, 0, NULL, "-",
     "highest Fourier mode of the shape spectrum", OFF(modes)},
    {"vesicle", "disk_radius", K_REAL, "1", 0.5, 5, 0, 0, NULL, "r0",
     "r_v, radius of the beads' rough disks (the paper: r_v = r0)", OFF(disk_radius)},
    {"vesicle", "strip_margin", K_REAL, "1.5", 0, 1e4, 0, 0, NULL, "cells",
     "strip estimator of eta_I (eta_intrinsic_strip): how far beyond the beads' x- (and y-) range its weight "
     "stays 1 (for the contour: beyond the beads themselves); it must hold the layer where the "
     "solvent meets the membrane (the cells that straddle it), outside which the solvent is the "
     "Newtonian outer fluid; a margin inside the layer of particles the membrane scatters (1.5 r_v + "
     "r0/2 + a step's flight) is refused", OFF(strip_margin)},
    {"vesicle", "strip_ramp", K_REAL, "2", 0.5, 1e4, 0, 0, NULL, "cells",
     "strip estimator of eta_I: the width over which its weight falls from 1 to 0 on each side",
     OFF(strip_ramp)},
    {"vesicle", "strip_region", K_ENUM, "strip", 0, 0, 0, 0, "strip|box|contour", "-",
     "strip estimator of eta_I: its region. strip: wall to wall on every step (exact for any layer "
     "by the channel's momentum balance); box: bounded in y as in x, plus a band along each wall; "
     "contour: in the box's place a region that follows the beads (their set widened by "
     "vesicle.strip_margin along each ray from their centroid), the bands kept. Box and contour run "
     "as the strip on the steps where the box's ramps would meet the walls' bands. On the paper case "
     "the strip's error is 2.5 times below the wall stress's, the box's 2.7, the contour's 2.7 "
     "(docs/stresslet.md)",
     OFF(strip_region)},
    {"vesicle", "bulk_slope", K_REAL, "1", MPC_BULK_SLOPE_MIN, MPC_BULK_SLOPE_MAX, 0, 0, NULL, "-",
     "the pure channel's bulk shear rate over the nominal one (`mpcves reference` measures it, and a "
     "vesicle.eta_out file gives it unless this key is set): the y-ramps of a box or a contour "
     "(vesicle.strip_region) take the bulk fluid's viscosity eta_out / bulk_slope, which removes the "
     "walls' slip from them (docs/stresslet.md); 1: eta_out", OFF(bulk_slope)},
    {"vesicle", "skip_collision", K_BOOL, "false", 0, 0, 0, 0, NULL, "-",
     "solvent particles that scattered off the membrane skip that step's collision (the paper's "
     "rule: left unset, coupling = paper sets it; with the normal coupling it heats the beads)",
     OFF_DERIVED(skip_collision)},
    {"vesicle", "coupling", K_ENUM, "normal", 0, 0, 0, 0, "paper|normal", "-",
     "when a particle scatters off the membrane: paper, off the nearest bead within r_v it approaches "
     "(lets particles through between beads); normal, whenever it is within r_v of its nearest bond "
     "and heads through it (relative to the bond), particles found across sent back",
     OFF(coupling)},
    {"vesicle", "coupling_checks", K_INT, "16", 1, 1e6, 0, 0, NULL, "-",
     "K, normal coupling: overlap checks per collision step, interleaved with the Verlet substeps "
     "(at most substeps; left at its default, it is lowered to substeps when there are fewer; the "
     "paper's coupling checks once)",
     OFF_DERIVED(coupling_checks)},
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
    int line[NKEYS]; /* line of the file that set each key (0: not from the file) */
    int cur_line;    /* line being parsed (0: not in the file) */
    const mpc_eta_reference *ref; /* the values of the file vesicle.eta_out names, or NULL */
} parse_state;

static int given(const parse_state *ps, const char *section, const char *name);

static void fail(parse_state *ps, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    mpc_keep_first_error(&ps->failed, ps->err, ps->errlen, fmt, ap);
    va_end(ap);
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

int scene_key_index(const char *section, const char *name) { return find_key(section, name); }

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

/* Edit distance of two short names (for "did you mean"). */
static int distance(const char *a, const char *b)
{
    size_t la = strlen(a), lb = strlen(b);
    if (la > 40 || lb > 40)
        return 99;
    int d[41][41];
    for (size_t i = 0; i <= la; i++)
        d[i][0] = (int)i;
    for (size_t j = 0; j <= lb; j++)
        d[0][j] = (int)j;
    for (size_t i = 1; i <= la; i++)
        for (size_t j = 1; j <= lb; j++) {
            int sub = d[i - 1][j - 1] + (tolower((unsigned char)a[i - 1]) != tolower((unsigned char)b[j - 1]));
            int del = d[i - 1][j] + 1, ins = d[i][j - 1] + 1;
            d[i][j] = sub < del ? (sub < ins ? sub : ins) : (del < ins ? del : ins);
        }
    return d[la][lb];
}

/* " (did you mean 'x'?)" for the nearest section (key < 0) or key of section, or "". */
static void suggest(const char *section, const char *name, int keys, char *buf, size_t len)
{
    int best = 3;
    const char *pick = NULL;
    for (int k = 0; k < NKEYS; k++) {
        const char *cand = keys ? KEYS[k].name : KEYS[k].section;
        if (keys && strcmp(KEYS[k].section, section))
            continue;
        int d = distance(name, cand);
        if (d < best) {
            best = d;
            pick = cand;
        }
    }
    if (pick && keys)
        snprintf(buf, len, " (did you mean '%s'?)", pick);
    else if (pick)
        snprintf(buf, len, " (did you mean [%s]?)", pick);
    else
        buf[0] = '\0';
}

/* A value for a message: at most 60 characters, longer ones cut with "...". */
static const char *shown(const char *v, char *buf, size_t len)
{
    if (strlen(v) <= 60)
        return v;
    snprintf(buf, len, "%.57s...", v);
    return buf;
}

void scene_strip_line(char *s)
{
    /* inline comment: '#' or ';' after whitespace (or at the start), outside quotes
     * (output = "run #1.h5") */
    char quote = 0;
    for (char *p = s; *p; p++) {
        if (quote) {
            quote = *p == quote ? 0 : quote;
        } else if ((*p == '"' || *p == '\'') && (p == s || isspace((unsigned char)p[-1]) || p[-1] == '=')) {
            quote = *p;
        } else if ((*p == '#' || *p == ';') && (p == s || isspace((unsigned char)p[-1]))) {
            *p = '\0';
            break;
        }
    }
    size_t n = strlen(s);
    while (n && isspace((unsigned char)s[n - 1]))
        s[--n] = '\0';
    size_t lead = strspn(s, " \t");
    memmove(s, s + lead, strlen(s + lead) + 1);
}

int scene_unquote(char *v)
{
    size_t n = strlen(v);
    if (!n || (v[0] != '"' && v[0] != '\''))
        return 0;
    if (n < 2 || v[n - 1] != v[0])
        return -1;
    memmove(v, v + 1, n - 2);
    v[n - 2] = '\0';
    return 0;
}

/* Keys that a later key replaced: the error names the one to use. */
static const struct {
    const char *section, *name, *instead;
} replaced_keys[] = {
    {"vesicle", "strip_box", "vesicle.strip_region (strip | box | contour; strip_box = true was box, "
                             "false strip)"},
};

static void set_value(parse_state *ps, const char *section, const char *name, const char *value,
                      const char *origin)
{
    int k = find_key(section, name);
    char sname[80], hint[80];
    for (size_t r = 0; k < 0 && r < sizeof replaced_keys / sizeof replaced_keys[0]; r++)
        if (!strcmp(section, replaced_keys[r].section) && !strcmp(name, replaced_keys[r].name)) {
            fail(ps, "%s: key '%s' in [%s] was replaced by %s", origin, name, section,
                 replaced_keys[r].instead);
            return;
        }
    if (k < 0) {
        char known[512];
        if (section_known(section)) {
            section_keys(section, known, sizeof known);
            suggest(section, name, 1, hint, sizeof hint);
            fail(ps, "%s: unknown key '%s' in [%s]%s; the keys of [%s] are: %s", origin,
                 shown(name, sname, sizeof sname), section, hint, section, known);
        } else {
            suggest(section, section, 0, hint, sizeof hint);
            fail(ps, "%s: unknown section [%s] (key '%s')%s; sections are [box], [solvent], [walls], "
                     "[run], [vesicle]",
                 origin, shown(section, sname, sizeof sname), name, hint);
        }
        return;
    }
    if (ps->value[k] && ps->cur_line && ps->line[k]) {
        fail(ps, "%s: key '%s' appears twice in [%s] (first at line %d); keep one", origin, name,
             section, ps->line[k]);
        return;
    }
    char *v = mpc_strdup(value);
    scene_strip_line(v);
    if (scene_unquote(v)) {
        fail(ps, "%s: [%s] %s = %s opens a quote that it does not close; close it (%c...%c) or drop "
                 "it", origin, section, name, v, v[0], v[0]);
        free(v);
        return;
    }
    free(ps->value[k]);
    ps->value[k] = v;
    ps->line[k] = ps->cur_line;
    snprintf(ps->origin[k], sizeof ps->origin[k], "%s", origin);
}

/* One line of the file, [b, e), number n; the current section is in cur (empty before any). */
static void parse_line(parse_state *ps, const char *b, const char *e, int n, char *cur, size_t curlen)
{
    const char *path = ps->path;
    for (const char *q = b; q < e; q++) {
        unsigned char c = (unsigned char)*q;
        int col = (int)(q - b) + 1;
        if (c == 0xEF && e - q >= 3 && q[1] == (char)0xBB && q[2] == (char)0xBF)
            FAIL_RETURN(ps, "%s:%d: a UTF-8 byte-order mark (U+FEFF) at column %d (two files joined?); "
                            "remove it, it is allowed only as the file's first bytes", path, n, col);
        if (c == 0)
            FAIL_RETURN(ps, "%s:%d: a NUL byte at column %d; the scene must be a text file (is it "
                            "binary or corrupt?)", path, n, col);
        if (c < 0x20 && c != '\t')
            FAIL_RETURN(ps, "%s:%d: control character 0x%02X at column %d; remove it (the scene must "
                            "be plain text)", path, n, c, col);
        if (c == 0x7F)
            FAIL_RETURN(ps, "%s:%d: control character 0x7F at column %d; remove it", path, n, col);
    }
    size_t len = (size_t)(e - b);
    char *t = mpc_malloc(len + 1), shortv[80];
    memcpy(t, b, len);
    t[len] = '\0';
    scene_strip_line(t);
    if (!*t) {
        free(t);
        return;
    }
    char origin[160];
    snprintf(origin, sizeof origin, "%.140s:%d", path, n);
    if (t[0] == '[') {
        char *close = strchr(t, ']');
        if (!close)
        {
            char fixv[80];
            fail(ps, "%s: section header '%s' lacks its closing ']'; write it as [%s]", origin,
                 shown(t, shortv, sizeof shortv), shown(t + 1 + strspn(t + 1, " \t"), fixv, sizeof fixv));
        }
        else if (close[1])
            fail(ps, "%s: text '%s' after the section header; put keys on lines of their own", origin,
                 shown(close + 1, shortv, sizeof shortv));
        else {
            *close = '\0';
            char *name = t + 1;
            scene_strip_line(name);
            char hint[80];
            suggest("", name, 0, hint, sizeof hint);
            if (!*name)
                fail(ps, "%s: empty section header []; sections are [box], [solvent], [walls], [run], "
                         "[vesicle]", origin);
            else if (!section_known(name))
                fail(ps, "%s: unknown section [%s]%s; sections are [box], [solvent], [walls], [run], "
                         "[vesicle]", origin, shown(name, shortv, sizeof shortv), hint);
            else {
                snprintf(cur, curlen, "%s", name);
                if (!strcmp(name, "vesicle"))
                    ps->has_vesicle = 1;
            }
        }
        free(t);
        return;
    }
    char *eq = strchr(t, '=');
    if (!eq) {
        fail(ps, "%s: '%s' is not a 'key = value' line, a [section] header or a comment (# or ;)",
             origin, shown(t, shortv, sizeof shortv));
        free(t);
        return;
    }
    *eq = '\0';
    char *key = t, *value = eq + 1;
    scene_strip_line(key);
    value += strspn(value, " \t");
    if (!*key)
        fail(ps, "%s: '= %s' has no key; write 'key = value'", origin, shown(value, shortv, sizeof shortv));
    else if (!*cur)
        fail(ps, "%s: key '%s' comes before any [section] header; put it under its section "
                 "(e.g. [solvent] for dt)", origin, shown(key, shortv, sizeof shortv));
    else {
        ps->cur_line = n;
        set_value(ps, cur, key, value, origin);
        ps->cur_line = 0;
    }
    free(t);
}

/* The whole file: lines end in LF, CRLF or a lone CR. */
static void parse_text(parse_state *ps, const char *text, size_t len)
{
    const char *p = text, *end = text + len;
    if (len >= 3 && !memcmp(p, "\xEF\xBB\xBF", 3))
        p += 3; /* a UTF-8 byte-order mark: harmless at the start */
    else if (len >= 2 && (!memcmp(p, "\xFF\xFE", 2) || !memcmp(p, "\xFE\xFF", 2))) {
        fail(ps, "%s:1: the file is UTF-16 (it starts with a UTF-16 byte-order mark); save it as "
                 "UTF-8 or ASCII text", ps->path);
        return;
    }
    char cur[64] = "";
    for (int n = 1; p < end && !ps->failed; n++) {
        const char *e = p;
        while (e < end && *e != '\n' && *e != '\r')
            e++;
        parse_line(ps, p, e, n, cur, sizeof cur);
        if (e < end && *e == '\r' && e + 1 < end && e[1] == '\n')
            e++;
        p = e + 1;
    }
}


static void describe_range(const key_spec *ks, char *buf, size_t len)
{
    switch (ks->kind) {
    case K_BOOL: snprintf(buf, len, "true or false"); return;
    case K_REAL_FILE:
        snprintf(buf, len, "auto, a real in %c%.10g, %.10g%c, or a file path", ks->min_open ? '(' : '[',
                 ks->min, ks->max, ks->max_open ? ')' : ']');
        return;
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
    /* integers are printed as integers: "[1, 1000000000000000]", not "[1, 1e+15]" */
    const char *fmt = ks->kind == K_REAL ? "%s in %c%.10g, %.10g%c" : "%s in %c%.0f, %.0f%c";
    if (ks->min <= -BIG && ks->max >= BIG)
        snprintf(buf, len, "%s", what);
    else if (ks->max >= BIG)
        snprintf(buf, len, ks->kind == K_REAL ? "%s %s %.10g" : "%s %s %.0f", what,
                 ks->min_open ? ">" : ">=", ks->min);
    else
        snprintf(buf, len, fmt, what, ks->min_open ? '(' : '[', ks->min, ks->max,
                 ks->max_open ? ')' : ']');
}

static int parse_real(const char *s, double *out)
{
    /* decimal only: strtod also reads hexadecimal (0x10 = 16) */
    if (!*s || strpbrk(s, "xX"))
        return -1;
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (*end || errno == ERANGE || !isfinite(v))
        return -1;
    *out = v;
    return 0;
}

/* An integer, also in exponent form (1e6, 2.5e3) as long as the value is integral; the range check
 * that follows keeps it within its type (every range is inside +-2^53, where doubles are exact). */
static int parse_integer(const char *s, double *out)
{
    if (!*s)
        return -1;
    char *end;
    errno = 0;
    long long v = strtoll(s, &end, 10);
    if (!*end && errno != ERANGE) {
        *out = (double)v;
        return 0;
    }
    double d;
    if (parse_real(s, &d) || d != floor(d))
        return -1; /* beyond 2^53 every double is integral: the range check refuses it */
    *out = d == 0 ? 0.0 : d; /* -0 is 0 */
    return 0;
}

int scene_parse_number(const char *s, int integer, double *out)
{
    return integer ? parse_integer(s, out) : parse_real(s, out);
}

static void convert(parse_state *ps, int k, mpc_scene *sc)
{
    const key_spec *ks = &KEYS[k];
    const char *s = ps->value[k];
    char *field = (char *)sc + ks->offset;
    char range[256], sv[80];
    const char *s_full = s;
    s = shown(s_full, sv, sizeof sv); /* for messages; s_full is converted */
    describe_range(ks, range, sizeof range);
    const char *def = ks->def ? ks->def : "";

    if (ks->kind == K_STRING) {
        if (!*s_full)
            fail(ps, "%s: [%s] %s is empty; expected %s", ps->origin[k], ks->section, ks->name, range);
        else if (strlen(s_full) >= sizeof sc->output)
            fail(ps, "%s: [%s] %s = '%s' is %zu characters long; use a path of at most %zu",
                 ps->origin[k], ks->section, ks->name, s, strlen(s_full), sizeof sc->output - 1);
        else
            snprintf(field, sizeof sc->output, "%s", s_full);
        return;
    }
    if (ks->kind == K_BOOL) {
        if (!strcmp(s_full, "true") || !strcmp(s_full, "yes") || !strcmp(s_full, "1"))
            *(int *)field = 1;
        else if (!strcmp(s_full, "false") || !strcmp(s_full, "no") || !strcmp(s_full, "0"))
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
            if (strlen(s_full) == n && !strncmp(s_full, c, n)) {
                *(int *)field = idx;
                return;
            }
            c += n + (c[n] == '|');
            idx++;
        }
        fail(ps, "%s: [%s] %s = '%s' is not allowed; expected %s", ps->origin[k], ks->section,
             ks->name, s, range);
        return;
    }
    double v;
    if ((ks->kind == K_REAL_AUTO || ks->kind == K_REAL_FILE) && !strcmp(s_full, "auto")) {
        *(double *)field = NAN;
        return;
    }
    int real = ks->kind == K_REAL || ks->kind == K_REAL_AUTO || ks->kind == K_REAL_FILE;
    int bad = real ? parse_real(s_full, &v) : parse_integer(s_full, &v);
    if (bad && ks->kind == K_REAL_FILE && *s_full) {
        /* not a number: the path of the file that holds the value (the driver reads it) */
        if (strlen(s_full) >= sizeof sc->eta_out_file)
            fail(ps, "%s: [%s] %s = '%s' is %zu characters long; use a path of at most %zu",
                 ps->origin[k], ks->section, ks->name, s, strlen(s_full), sizeof sc->eta_out_file - 1);
        snprintf(sc->eta_out_file, sizeof sc->eta_out_file, "%s", s_full);
        *(double *)field = ps->ref ? ps->ref->eta : NAN;
        return;
    }
    if (bad) {
        if (!*s_full)
            fail(ps, "%s: [%s] %s has no value; expected %s (%s), e.g. %s = %s", ps->origin[k],
                 ks->section, ks->name, range, ks->unit, ks->name, *def ? def : "1");
        else
            fail(ps, "%s: [%s] %s = '%s' is not %s; expected %s (%s), e.g. %s = %s",
                 ps->origin[k], ks->section, ks->name, s, real ? "a number" : "an integer", range,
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

double scene_lightest_mass(const mpc_scene *sc)
{
    return sc->has_vesicle && sc->viscosity_contrast < 1 ? sc->viscosity_contrast : 1.0;
}

double scene_formula_viscosity(const mpc_scene *sc, double dt, double m)
{
    const double n = sc->density, kT = sc->kT;
    switch (sc->collision) {
    case MPC_AT_MINUS_A:
        return theory_viscosity_at_minus_a(n, dt, kT, m);
    case MPC_SRD:
        return theory_viscosity_srd(n, dt, kT, m, sc->srd_angle * M_PI / 180.0);
    default:
        return theory_viscosity_at_plus_a(n, dt, kT, m);
    }
}

static double formula_viscosity(const mpc_scene *sc, double dt)
{
    return scene_formula_viscosity(sc, dt, 1.0);
}

/* The vesicle's size: bending rigidity, contour, bond length, disk radius and area. */
static void vesicle_size(parse_state *ps, mpc_scene *sc)
{
    const char *p = ps->path;
    const double R0 = sc->radius, kT = sc->kT;
    if (!sc->walls_enabled)
        FAIL_RETURN(ps, "%s: a [vesicle] needs walls; set [walls] enabled = true", p);
    if (given(ps, "walls", "velocity"))
        FAIL_RETURN(ps, "%s: with a [vesicle], v_wall follows from vesicle.reduced_shear_rate; "
                        "remove [walls] velocity", p);
    if (sc->body_force != 0)
        FAIL_RETURN(ps, "%s: [solvent] body_force is not supported with a [vesicle]; set it to 0", p);
    sc->derived.kappa = sc->bending * kT * R0;
    sc->derived.l0 = 2 * M_PI * R0;
    sc->derived.r0 = sc->derived.l0 / sc->beads;
    sc->derived.rv = sc->disk_radius * sc->derived.r0;
    /* Too few beads cannot hold the shape (beads = 8 at R0 = 7.6 collapses to <S/S0-1> = -0.94):
     * the bead spacing r0 must resolve the collision cell (r0 <= MPC_MAX_BEAD_SPACING a: the solvent
     * meets the membrane cell by cell, and the area stiffness k_A = kappa_S/r0^4 fades as r0 grows),
     * and the bond angle of the ring, 2 pi/N_p, must stay small (N_p >= MPC_MIN_BEADS: 0.2 rad, where
     * the discrete bending energy matches the continuum one to 0.3 %). */
    int need = (int)ceil(sc->derived.l0 / MPC_MAX_BEAD_SPACING - 1e-9);
    if (need < MPC_MIN_BEADS)
        need = MPC_MIN_BEADS;
    if (sc->beads < need)
        FAIL_RETURN(ps, "%s: [vesicle] beads = %d is too few to hold the shape (bead spacing r0 = 2 pi "
                        "R0/N_p = %.3g cells for radius %g); use beads >= %d (r0 <= %g cells and at "
                        "least %d beads)", p, sc->beads, sc->derived.r0, R0, need, MPC_MAX_BEAD_SPACING,
                    MPC_MIN_BEADS);
    if (sc->modes > sc->beads / 2)
        FAIL_RETURN(ps, "%s: [vesicle] modes = %d exceeds what %d beads resolve (N_p/2 = %d); use "
                        "modes <= %d", p, sc->modes, sc->beads, sc->beads / 2, sc->beads / 2);
    sc->derived.s0 = sc->reduced_area * M_PI * R0 * R0;
}

/* The shear (paper section 2): gamma_dot from gamma_dot*, dt from a target Mach number if one is
 * given, and the numbers that follow (tau_c, Re, Pe, phi, the initial centre). */
static void vesicle_shear(parse_state *ps, mpc_scene *sc)
{
    const char *p = ps->path;
    const double R0 = sc->radius, kT = sc->kT, n = sc->density;
    const double ly = sc->cells_y, R3 = R0 * R0 * R0;
    if (sc->eta_out_file[0] && given(ps, "vesicle", "eta_out_error"))
        FAIL_RETURN(ps, "%s: [vesicle] eta_out = %s takes its error bar from that file; remove "
                        "[vesicle] eta_out_error", p, sc->eta_out_file);
    if (sc->eta_out_file[0] && ps->ref)
        sc->eta_out_error = ps->ref->err;
    if (given(ps, "vesicle", "bulk_slope"))
        sc->derived.bulk_slope_source = "key";
    else if (sc->eta_out_file[0] && ps->ref && !isnan(ps->ref->bulk_slope)) {
        sc->bulk_slope = ps->ref->bulk_slope;
        sc->derived.bulk_slope_source = "reference";
    }
    /* a reference file was measured at the dt the formula gives here, so mach may derive it */
    if (!isnan(sc->mach_target)) {
        if (!isnan(sc->eta_out_given) && !sc->eta_out_file[0])
            FAIL_RETURN(ps, "%s: [solvent] mach derives dt through the formula viscosity; it cannot be "
                            "combined with [vesicle] eta_out: give solvent.dt instead", p);
        /* eta(dt) = A dt + B/dt (every rule's formula has that form: A and B from eta(1), eta(2))
         * must equal the eta that gives v_wall = Ma sqrt(2 kT). */
        double e1 = formula_viscosity(sc, 1.0), e2 = formula_viscosity(sc, 2.0);
        double A = (2 * e2 - e1) / 3, B = e1 - A;
        double target = sc->reduced_shear_rate * sc->derived.kappa * ly / (2 * R3 * sc->mach_target * sqrt(2 * kT));
        double disc = target * target - 4 * A * B;
        if (disc < 0)
            FAIL_RETURN(ps, "%s: [solvent] mach = %g cannot be reached: it needs eta = %.4g but the "
                            "formula viscosity at n = %g is at least %.4g; lower the Mach number",
                        p, sc->mach_target, target, n, 2 * sqrt(A * B));
        sc->derived.dt = (target - sqrt(disc)) / (2 * A); /* the small-dt (collisional) branch */
        sc->derived.eta_formula = formula_viscosity(sc, sc->derived.dt);
    }
    sc->derived.eta_out_from_formula = isnan(sc->eta_out_given);
    sc->derived.eta_out = sc->derived.eta_out_from_formula ? sc->derived.eta_formula : sc->eta_out_given;
    sc->derived.gamma_dot = sc->reduced_shear_rate * sc->derived.kappa / (sc->derived.eta_out * R3);
    sc->derived.wall_velocity = 0.5 * sc->derived.gamma_dot * ly;
    sc->derived.mach = sc->derived.wall_velocity / sqrt(2 * kT);
    sc->derived.tau_c = sc->derived.eta_out * R3 / sc->derived.kappa;
    sc->derived.reynolds = sc->derived.gamma_dot * n * R0 * R0 / sc->derived.eta_out;
    sc->derived.stress_ratio = sc->derived.eta_out * sc->derived.gamma_dot / (n * kT);
    sc->derived.peclet = 4 * M_PI * sc->reduced_shear_rate * sc->bending;
    sc->derived.phi = sc->derived.s0 / (sc->cells_x * ly);
    sc->derived.x0 = isnan(sc->x0) ? 0.5 * sc->cells_x : sc->x0;
    sc->derived.y0 = isnan(sc->y0) ? 0.5 * ly : sc->y0;
}

/* The fastest membrane modes (see DESIGN.md): bonds, bending, area breathing. */
static void vesicle_modes(mpc_scene *sc)
{
    double mp = sc->bead_mass, r0 = sc->derived.r0;
    double w_bond = 2 * sqrt(sc->bond_stiffness / (r0 * r0) / mp);
    double w_bend = 4 * sqrt(sc->derived.kappa / (mp * r0 * r0 * r0));
    double w_area = r0 * sqrt(sc->beads * sc->area_stiffness / (r0 * r0 * r0 * r0) / mp);
    sc->derived.omega_max = w_bond;
    sc->derived.omega_mode = "bond";
    if (w_bend > sc->derived.omega_max) {
        sc->derived.omega_max = w_bend;
        sc->derived.omega_mode = "bending";
    }
    if (w_area > sc->derived.omega_max) {
        sc->derived.omega_max = w_area;
        sc->derived.omega_mode = "area";
    }
    sc->derived.omega_dtp = sc->derived.omega_max * sc->derived.dt / sc->substeps;
}

/* The vesicle fits the box, its integrator is stable, the coupling's keys agree. */
static void vesicle_checks(parse_state *ps, mpc_scene *sc)
{
    const char *p = ps->path;
    const double R0 = sc->radius, ly = sc->cells_y;
    double half_height = sqrt(sc->reduced_area) * R0 + sc->derived.rv; /* b <= sqrt(S*) R0 */
    if (2 * half_height >= ly)
        FAIL_RETURN(ps, "%s: [box] cells_y = %d is too narrow for the vesicle (radius %g, half height "
                        "%.3g with its bead disks): no y0 fits; use cells_y >= %d or a smaller "
                        "[vesicle] radius", p, sc->cells_y, R0, half_height,
                    (int)floor(2 * half_height) + 1);
    if (sc->derived.y0 - half_height <= 0 || sc->derived.y0 + half_height >= ly)
        FAIL_RETURN(ps, "%s: [vesicle] y0 = %g puts the vesicle (half height %.3g) outside the channel "
                        "0 < y < %g; choose y0 in (%.3g, %.3g)",
                    p, sc->derived.y0, half_height, ly, half_height, ly - half_height);
    if (4 * R0 >= sc->cells_x)
        FAIL_RETURN(ps, "%s: [box] cells_x = %d is too short for a vesicle of radius %g; use at least "
                        "%d", p, sc->cells_x, R0, (int)ceil(4 * R0) + 1);
    if (sc->derived.omega_dtp >= 2)
        FAIL_RETURN(ps, "%s: the membrane integrator is unstable: %s mode omega = %.4g, omega dt_p = "
                        "%.3g >= 2; raise [vesicle] substeps to at least %d",
                    p, sc->derived.omega_mode, sc->derived.omega_max, sc->derived.omega_dtp,
                    (int)ceil(sc->derived.omega_max * sc->derived.dt / 0.3));
    /* after the integrator's stability: raising substeps, as that message asks, may settle this too */
    /* the default K needs as many substeps: a scene with fewer that does not name K gets one
     * check per substep */
    if (!given(ps, "vesicle", "coupling_checks") && sc->coupling_checks > sc->substeps)
        sc->derived.coupling_checks = sc->substeps;
    if (sc->coupling == MPC_COUPLING_NORMAL && sc->derived.coupling_checks > sc->substeps)
        FAIL_RETURN(ps, "%s: [vesicle] coupling_checks = %d exceeds substeps = %d (each check follows "
                        "at least one Verlet substep); use coupling_checks <= %d or more substeps",
                    p, sc->derived.coupling_checks, sc->substeps, sc->substeps);
    /* The particles the membrane's owner scatters lie within about COUPLE_RETURN_REACH r_v + r0/2
     * of the beads, plus a step's flight (MPC_FAST_SPEEDS thermal speeds of the lighter species):
     * the strip's weight must be 1 there, as its corrections for them assume (stressstrip.h). */
    double flight = MPC_FAST_SPEEDS * sqrt(sc->kT / scene_lightest_mass(sc)) * sc->derived.dt;
    double layer = COUPLE_RETURN_REACH * sc->derived.rv + 0.5 * sc->derived.r0 + flight;
    if (sc->strip_margin < layer)
        FAIL_RETURN(ps, "%s: [vesicle] strip_margin = %g cells lies inside the layer of particles the "
                        "membrane scatters (%.3g cells from the beads: 1.5 r_v + r0/2 + a step's "
                        "flight), where the strip's weight must be 1; use strip_margin >= %.2f "
                        "(default 1.5)", p, sc->strip_margin, layer, ceil(layer * 100) / 100);
    /* the paper's algorithm whole: its coupling skips the collision of scattered particles */
    if (sc->coupling == MPC_COUPLING_PAPER && !given(ps, "vesicle", "skip_collision"))
        sc->derived.skip_collision = 1;
    if (sc->coupling == MPC_COUPLING_PAPER && given(ps, "vesicle", "coupling_checks") &&
        sc->coupling_checks != 1)
        FAIL_RETURN(ps, "%s: [vesicle] coupling_checks = %d needs coupling = normal (the paper's "
                        "coupling checks once per step); remove the key or set coupling = normal",
                    p, sc->coupling_checks);
}

/* The paper's limits (unless vesicle.accept_limits). */
static void vesicle_paper_limits(parse_state *ps, const mpc_scene *sc)
{
    const char *p = ps->path;
    if (sc->derived.reynolds > 0.15)
        FAIL_RETURN(ps, "%s: Re = %.4g exceeds the paper's limit 0.15; lower the shear (vesicle."
                        "reduced_shear_rate), raise the viscosity (smaller solvent.dt), or set "
                        "[vesicle] accept_limits = true", p, sc->derived.reynolds);
    if (sc->derived.mach > MPC_MAX_MACH)
        FAIL_RETURN(ps, "%s: Ma = %.4g exceeds the paper's limit %g; use a smaller solvent.dt (or "
                        "solvent.mach), or set [vesicle] accept_limits = true", p, sc->derived.mach,
                    MPC_MAX_MACH);
    if (sc->derived.omega_dtp > 0.5)
        FAIL_RETURN(ps, "%s: the membrane integrator is inaccurate: %s mode omega dt_p = %.3g > 0.5; "
                        "raise [vesicle] substeps to %d, or set [vesicle] accept_limits = true",
                    p, sc->derived.omega_mode, sc->derived.omega_dtp, (int)ceil(sc->derived.omega_max * sc->derived.dt / 0.3));
}

/* Derived parameters of a vesicle scene, each part checked before the next is derived. */
static void derive_vesicle(parse_state *ps, mpc_scene *sc)
{
    vesicle_size(ps, sc);
    if (!ps->failed)
        vesicle_shear(ps, sc);
    if (ps->failed)
        return;
    vesicle_modes(sc);
    vesicle_checks(ps, sc);
    if (!ps->failed && !sc->accept_limits)
        vesicle_paper_limits(ps, sc);
}


/* Run-time scales and sizes that make a scene absurd whatever the number of ranks (see scene.h for
 * the bounds and why). */
static void check_limits(parse_state *ps, mpc_scene *sc)
{
    const char *p = ps->path;
    const double dt = sc->derived.dt, kT = sc->kT, ly = sc->cells_y, lx = sc->cells_x;
    /* mean free path of each species (m = 1 outside, viscosity_contrast inside) */
    double m_heavy = sc->has_vesicle && sc->viscosity_contrast > 1 ? sc->viscosity_contrast : 1.0;
    double m_light = scene_lightest_mass(sc);
    double lam_min = dt * sqrt(kT / m_heavy), lam_max = dt * sqrt(kT / m_light);
    if (!(lam_min >= MPC_MIN_MEAN_FREE_PATH))
        FAIL_RETURN(ps, "%s: [solvent] dt = %g gives a mean free path dt sqrt(kT/m) = %.3g cells%s, "
                        "below %g: a particle would take %.3g steps to cross a cell and the viscosity "
                        "(%.3g) is meaningless; use dt >= %.3g", p, dt, lam_min,
                    m_heavy > 1 ? " (inner fluid)" : "", MPC_MIN_MEAN_FREE_PATH, 1 / lam_min,
                    sc->derived.eta_formula, MPC_MIN_MEAN_FREE_PATH / sqrt(kT / m_heavy));
    double lbox = sc->walls_enabled ? fmin(lx, ly) : fmin(lx, ly);
    if (!(lam_max <= lbox))
        FAIL_RETURN(ps, "%s: [solvent] dt = %g gives a mean free path dt sqrt(kT/m) = %.3g cells, more "
                        "than the box (%g cells): particles cross it between collisions (Knudsen number "
                        "> 1, not a fluid); use dt <= %.3g", p, dt, lam_max, lbox,
                    lbox / sqrt(kT / m_light));
    if (sc->walls_enabled && !(fabs(sc->derived.wall_velocity) * dt <= MPC_MAX_WALL_STEP))
        FAIL_RETURN(ps, "%s: [walls] velocity = %g moves the wall %.3g cells per step (v_wall dt with dt "
                        "= %g); a bounce changes a particle's velocity by 2 v_wall, so keep v_wall dt "
                        "<= %g cell: |velocity| <= %.4g", p, sc->derived.wall_velocity,
                    fabs(sc->derived.wall_velocity) * dt, dt, MPC_MAX_WALL_STEP, MPC_MAX_WALL_STEP / dt);
    if (sc->body_force != 0) {
        double g = fabs(sc->body_force);
        double umax = g * sc->density * ly * ly / (8 * sc->derived.eta_formula); /* Poiseuille centre */
        if (!(g * dt * dt <= MPC_MAX_WALL_STEP) || !(umax * dt <= MPC_MAX_WALL_STEP))
            FAIL_RETURN(ps, "%s: [solvent] body_force = %g is too strong: per step it moves a particle "
                            "g dt^2 = %.3g cells and drives a Poiseuille flow of %.3g a/time (%.3g cells "
                            "per step); keep both <= %g cell: |body_force| <= %.3g", p, sc->body_force,
                        g * dt * dt, umax, umax * dt, MPC_MAX_WALL_STEP,
                        MPC_MAX_WALL_STEP / fmax(dt * dt, sc->density * ly * ly * dt /
                                                              (8 * sc->derived.eta_formula)));
    }
    /* integer types: cells are indexed with int (cells.c, fields.c), particle counts travel as int
     * MPI counts (domain.c) */
    double cells = lx * (ly + 2), particles = sc->density * lx * ly;
    if (cells > INT_MAX)
        FAIL_RETURN(ps, "%s: [box] %d x %d cells (%.4g with the wall rows) is more than the %d cells the "
                        "program can index; use a smaller box", p, sc->cells_x, sc->cells_y, cells,
                    INT_MAX);
    if (particles > (double)MPC_MAX_PARTICLES)
        FAIL_RETURN(ps, "%s: [box] %d x %d cells at [solvent] density = %g hold %.4g particles, more than "
                        "the %lld (2^31 - 1) the program can count; use a smaller box or density", p,
                    sc->cells_x, sc->cells_y, sc->density, particles, MPC_MAX_PARTICLES);
    int groups = sc->has_vesicle ? 2 : 1;
    if (sc->fields_every && (lx + 2) * ly * 4 * groups > INT_MAX)
        FAIL_RETURN(ps, "%s: [run] fields_every needs %.4g field accumulators, more than %d; use "
                        "fields_every = 0 or a smaller box", p, (lx + 2) * ly * 4 * groups, INT_MAX);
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
        fail(ps, "%s: [run] sample_every = %ld exceeds steps = %ld; nothing would be sampled: lower "
                 "sample_every or raise steps", p, sc->sample_every, sc->steps);
    if (sc->fields_every && sc->fields_every % sc->sample_every)
        fail(ps, "%s: [run] fields_every = %ld must be a multiple of sample_every = %ld (so that each "
                 "field slice has a membrane sample beside it)", p, sc->fields_every, sc->sample_every);
    if (!sc->has_vesicle && !isnan(sc->mach_target))
        fail(ps, "%s: [solvent] mach derives dt only in a scene with a [vesicle]; give solvent.dt", p);
    sc->derived.dt = sc->dt;
    sc->derived.wall_velocity = sc->wall_velocity;
    sc->derived.coupling_checks = sc->coupling_checks;
    sc->derived.skip_collision = sc->skip_collision;
    sc->derived.eta_formula = formula_viscosity(sc, sc->derived.dt);
    if (sc->has_vesicle && !ps->failed)
        derive_vesicle(ps, sc);
    sc->derived.gamma_dot = sc->walls_enabled ? 2.0 * sc->derived.wall_velocity / sc->cells_y : 0.0;
    sc->derived.momentum_diffusion_time =
        sc->density * sc->cells_y * sc->cells_y / sc->derived.eta_formula;
    sc->derived.mach = fabs(sc->derived.wall_velocity) / sqrt(2.0 * sc->kT);
    if (!ps->failed)
        check_limits(ps, sc);
    if (!strcmp(sc->checkpoint, "auto")) {
        if (!strcmp(sc->output, "none"))
            snprintf(sc->checkpoint, sizeof sc->checkpoint, "none");
        else
            h5io_sibling(sc->output, ".ckpt.h5", sc->checkpoint, sizeof sc->checkpoint);
    }
}

int scene_fingerprint(const mpc_scene *sc, char *buf, size_t len)
{
    buf[0] = '\0';
    for (int k = 0; k < NKEYS; k++) {
        const key_spec *ks = &KEYS[k];
        /* keys that may change between the legs of a run */
        static const char *const free_keys[] = {"steps", "output", "checkpoint", "checkpoint_every",
                                                "max_hours", "progress_interval", "target_error",
                                                "min_steps", NULL};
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
    return scene_parse_text(path, text, strlen(text), noverrides, overrides, sc, err, errlen);
}

int scene_parse_text(const char *path, const char *text, size_t len, int noverrides,
                     char *const *overrides, mpc_scene *sc, char *err, size_t errlen)
{
    return scene_parse_reference(path, text, len, noverrides, overrides, NULL, sc, err, errlen);
}

int scene_parse_reference(const char *path, const char *text, size_t len, int noverrides,
                          char *const *overrides, const mpc_eta_reference *ref, mpc_scene *sc,
                          char *err, size_t errlen)
{
    parse_state ps = {.path = path, .err = err, .errlen = errlen, .ref = ref};
    memset(sc, 0, sizeof *sc);
    snprintf(sc->path, sizeof sc->path, "%s", path);
    err[0] = '\0';

    /* A [vesicle] header (even with no keys under it) or a vesicle.* override turns the vesicle on:
     * the parser sets has_vesicle when it meets the header. */
    parse_text(&ps, text, len);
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
        for (const char *q = o; *q; q++)
            if ((unsigned char)*q < 0x20 || *q == 0x7F) {
                fail(&ps, "--set %.*s: the value contains control character 0x%02X; give plain text",
                     (int)(eq - o), o, (unsigned char)*q);
                break;
            }
        if (ps.failed)
            break;
        /* blanks around the key and the value are dropped, as in a scene file
         * (--set "solvent.dt = 0.05") */
        char section[64], name[64], value[1024];
        const char *s0 = o, *s1 = dot, *n0 = dot + 1, *n1 = eq, *v0 = eq + 1, *v1 = eq + strlen(eq);
        while (s0 < s1 && isspace((unsigned char)*s0)) s0++;
        while (n0 < n1 && isspace((unsigned char)*n0)) n0++;
        while (n1 > n0 && isspace((unsigned char)n1[-1])) n1--;
        while (v0 < v1 && isspace((unsigned char)*v0)) v0++;
        while (v1 > v0 && isspace((unsigned char)v1[-1])) v1--;
        snprintf(section, sizeof section, "%.*s", (int)(s1 - s0), s0);
        snprintf(name, sizeof name, "%.*s", (int)(n1 - n0), n0);
        if (v1 - v0 >= (long)sizeof value || s1 - s0 >= (long)sizeof section || n1 - n0 >= (long)sizeof name) {
            fail(&ps, "--set %.*s: the key or its value is too long (at most %zu characters); give a "
                      "shorter one", (int)(eq - o > 80 ? 80 : eq - o), o, sizeof value - 1);
            break;
        }
        snprintf(value, sizeof value, "%.*s", (int)(v1 - v0), v0);
        snprintf(origin, sizeof origin, "--set %s.%s", section, name);
        set_value(&ps, section, name, value, origin);
    }

    for (int k = 0; k < NKEYS && !ps.failed; k++) {
        if (!ps.value[k]) {
            if (!KEYS[k].def) {
                fail(&ps, "%s: required key '%s' is missing from [%s]; add e.g. '%s = ...' (%s: %s)",
                     path, KEYS[k].name, KEYS[k].section, KEYS[k].name, KEYS[k].unit,
                     KEYS[k].meaning);
                break;
            }
            ps.value[k] = mpc_strdup(KEYS[k].def);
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
    const char *field = (const char *)sc + (ks->effective ? ks->effective : ks->offset);
    switch (ks->kind) {
    case K_INT: snprintf(buf, len, "%d", *(const int *)field); break;
    case K_LONG: snprintf(buf, len, "%ld", *(const long *)field); break;
    case K_REAL_FILE:
        if (sc->eta_out_file[0]) {
            snprintf(buf, len, "%s", sc->eta_out_file);
            break;
        }
        /* fall through */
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

void scene_visit_derived(const mpc_scene *sc, scene_derived_fn fn, void *user)
{
    const mpc_derived *d = &sc->derived;
    fn(user, "gamma_dot", d->gamma_dot, 0, 0);
    fn(user, "eta_formula", d->eta_formula, 0, 0);
    fn(user, "mach", d->mach, 0, 0);
    fn(user, "momentum_diffusion_time", d->momentum_diffusion_time, 0, 0);
    if (!sc->has_vesicle)
        return;
    fn(user, "kappa", d->kappa, 0, 0);
    fn(user, "eta_out", d->eta_out, 0, 0);
    fn(user, "eta_out_from_formula", d->eta_out_from_formula, 1, 1);
    fn(user, "wall_velocity", d->wall_velocity, 0, 0);
    fn(user, "dt", d->dt, 0, 0);
    fn(user, "tau_c", d->tau_c, 0, 0);
    fn(user, "reynolds", d->reynolds, 0, 0);
    fn(user, "stress_ratio", d->stress_ratio, 0, 0);
    fn(user, "peclet", d->peclet, 0, 0);
    fn(user, "phi", d->phi, 0, 0);
    fn(user, "r0", d->r0, 0, 0);
    fn(user, "disk_radius", d->rv, 0, 0);
    fn(user, "s0", d->s0, 0, 0);
    fn(user, "l0", d->l0, 0, 0);
    fn(user, "omega_dtp", d->omega_dtp, 0, 0);
    fn(user, "x0", d->x0, 0, 0);
    fn(user, "y0", d->y0, 0, 0);
}

void scene_visit(const mpc_scene *sc, scene_visit_fn fn, void *user)
{
    for (int k = 0; k < NKEYS; k++) {
        char buf[600];
        scene_value(sc, k, buf, sizeof buf);
        fn(user, KEYS[k].section, KEYS[k].name, (scene_kind)KEYS[k].kind, buf, KEYS[k].unit,
           KEYS[k].meaning);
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

