/* sweep.c — sweep files and the directories `mpcves sweep` writes (see sweep.h, docs/sweeps.md).
 *
 * The sweep file is INI, read by the small strict parser below in the manner of the scene parser
 * (scene.c): lines end in LF, CRLF or CR; '#' or ';' at the start or after whitespace starts a
 * comment; every bad line is refused with FILE:LINE and the fix. [sweep] holds the run settings
 * of every point, [vary] the axes: `key = v1, v2, ...` for one scene key, or
 * `key1 key2 = a1 a2, b1 b2, ...` for keys that change together (one axis). The points are the
 * Cartesian product of the axes in file order, the last axis fastest, then the replicas (seeds
 * 1..N) fastest of all.
 *
 * Every point is checked here as `mpcves run` would take it in its directory (the scene parser,
 * a reference file it names, the split on [sweep] ranks, the target names), so that a point that
 * cannot run is refused before anything is written, and so that the references follow the
 * effective solvent of each point (dt may follow from solvent.mach and the vesicle keys): one
 * reference run per distinct (n, kT, dt, channel, collision rule). -o DIR must be new, empty or
 * a sweep's own. The scripts hold paths single-quoted, so that no character of them is run. A point keeps its directory across rewrites of the sweep: its run is kept when
 * the scene and the overrides that are not run control (run.steps, run.target_error,
 * run.min_steps, run.max_hours, run.checkpoint_every) are unchanged; when only the run control
 * changed, its "done" marker is dropped so that the next leg continues from the checkpoint with
 * the new settings; a directory with a run of other physics is refused, never overwritten.
 *
 * The files are written by one process, so this module needs no MPI (a reference file is read
 * on comm_self).
 *
 * Why it is over 1000 lines: the sweep file's strict parser, the points' Cartesian product with
 * linked axes, the references by effective solvent, and the writers of the point directories and
 * of three job scripts; splitting the parser and the script writers into files of their own is the
 * next clean-up.
 */
#include "sweep.h"

#include <ctype.h>
#include <dirent.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <hdf5.h>

#include "domain.h"
#include "error.h"
#include "memory.h"
#include "h5io.h"
#include "observables.h"
#include "reference.h"
#include "scene.h"
#include "setup.h"

#define SWEEP_MAX_AXES 32
#define SWEEP_MAX_LINKED 8
#define SWEEP_MAX_POINTS 100000
#define SWEEP_PATH 4096
/* What Open MPI prints when a srun without its PMI plugin starts it, and the scripts' hint then
 * (a shell string: $* the launcher). */
#define SWEEP_PMI_FAILURE "direct launched using|PMI support|PMIX ERROR|PMIx_Init"
#define SWEEP_PMI_HINT "the launcher '$*' could not start the MPI ranks; under SLURM without " \
                       "MpiDefault=pmix set [sweep] launcher = srun --mpi=pmix (or MPCVES_LAUNCH)"
/* SLURM's SIGUSR1 comes this many seconds before --time, at most: after run.max_hours, which
 * stops the points first (time_limit less a quarter of it, at most 10 minutes), so it is the
 * second line (and the only one of a reference run). */
#define SWEEP_SIGNAL_LEAD 300

typedef struct {
    int nkeys, nvalues, line;
    char *key[SWEEP_MAX_LINKED];
    char **value; /* nvalues rows of nkeys */
} sweep_axis;

enum { SK_BASE, SK_RANKS, SK_TIME, SK_TARGET, SK_MIN_STEPS, SK_REPLICAS, SK_REFERENCE, SK_CKPT,
       SK_REF_ERROR, SK_LAUNCHER, SK_COUNT };
static const char *const SWEEP_KEYS[SK_COUNT] = {"base",     "ranks",      "time_limit",
                                                 "target_error", "min_steps", "replicas",
                                                 "reference", "checkpoint_every", "reference_error",
                                                 "launcher"};
static const char SWEEP_KEY_LIST[] = "base, ranks, time_limit, target_error, min_steps, replicas, "
                                     "reference, checkpoint_every, reference_error, launcher";

typedef struct {
    const char *path;
    char base[SWEEP_PATH];
    int ranks, replicas, reference;
    double time_limit;     /* hours per job; 0: no limit */
    double reference_error; /* relative target of the reference runs; 0: mpcves reference's own */
    char target_error[512];
    char launcher[512];    /* the SLURM scripts' command that starts the ranks */
    long min_steps, checkpoint_every;
    int line[SK_COUNT];    /* line that gave each [sweep] key, 0: default */
    int naxes;
    sweep_axis axis[SWEEP_MAX_AXES];
    char *err;
    size_t errlen;
    int failed;
} sweep_spec;

/* One point: its overrides (the axes' and the seed), then the run settings of the sweep. */
typedef struct {
    int nvary;       /* overrides from [vary] and the replica seed */
    char **over;     /* nvary + run settings (+ the reference) */
    int nover;
    int ref;         /* reference index, -1 for none */
    long steps;      /* its run.steps */
} sweep_point;

static void sweep_fail(sweep_spec *sp, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void sweep_fail(sweep_spec *sp, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    mpc_keep_first_error(&sp->failed, sp->err, sp->errlen, fmt, ap);
    va_end(ap);
}

/* A growing text. */
typedef struct {
    char *s;
    size_t len, cap;
} sweep_text;

static void text_add(sweep_text *t, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void text_add(sweep_text *t, const char *fmt, ...)
{
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        size_t room = t->cap - t->len;
        int n = vsnprintf(t->s ? t->s + t->len : NULL, t->s ? room : 0, fmt, ap);
        va_end(ap);
        if (n < 0)
            MPC_DIE("vsnprintf failed");
        if (t->s && (size_t)n < room) {
            t->len += (size_t)n;
            return;
        }
        t->cap = 2 * (t->len + (size_t)n + 64);
        t->s = mpc_realloc(t->s, t->cap);
    }
}

/* The whole file (NUL-terminated; *len its length), or NULL with errno set (EISDIR, or EINVAL
 * for a device or pipe, which is no sweep file or scene either). */
/* read_file's errno in words */
static const char *read_error(int err) { return err == EINVAL ? "not a regular file" : strerror(err); }

static char *read_file(const char *path, size_t *len)
{
    /* checked before the open: opening a FIFO would wait for a writer */
    struct stat st;
    int bad = stat(path, &st) ? errno : S_ISDIR(st.st_mode) ? EISDIR : S_ISREG(st.st_mode) ? 0 : EINVAL;
    if (bad) {
        errno = bad;
        return NULL;
    }
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    sweep_text t = {0};
    text_add(&t, "%s", "");
    char buf[65536];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, f)) > 0) {
        if (t.len + n + 1 > t.cap) {
            t.cap = 2 * (t.len + n + 1);
            t.s = mpc_realloc(t.s, t.cap);
        }
        memcpy(t.s + t.len, buf, n);
        t.len += n;
        t.s[t.len] = '\0';
    }
    bad = ferror(f);
    fclose(f);
    if (bad) {
        free(t.s);
        errno = EIO;
        return NULL;
    }
    if (len)
        *len = t.len;
    return t.s;
}

/* Writes path through path.tmp and a rename: a script that a runner is executing when the sweep is
 * written again keeps its old text (bash reads a script as it goes; a rewrite in place would feed
 * it the new file from the old offset), and a crash leaves the old file or the new one. */
static int write_file(const char *path, const char *data, size_t len, int executable, char *err,
                      size_t errlen)
{
    char tmp[4200];
    if (snprintf(tmp, sizeof tmp, "%s.tmp", path) >= (int)sizeof tmp) {
        snprintf(err, errlen, "%s: path too long", path);
        return -1;
    }
    FILE *f = fopen(tmp, "wb");
    int bad = !f;
    if (f) {
        bad = fwrite(data, 1, len, f) != len;
        bad |= fclose(f) != 0;
    }
    if (bad) {
        snprintf(err, errlen, "cannot write %s: %s; check that the directory is writable", tmp,
                 strerror(errno));
        if (f)
            remove(tmp);
        return -1;
    }
    if (executable && chmod(tmp, 0755)) {
        snprintf(err, errlen, "cannot make %s executable: %s", tmp, strerror(errno));
        remove(tmp);
        return -1;
    }
    if (rename(tmp, path)) {
        snprintf(err, errlen, "cannot rename %s to %s: %s", tmp, path, strerror(errno));
        remove(tmp);
        return -1;
    }
    return 0;
}

static int exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

static int make_dir(const char *path, char *err, size_t errlen)
{
    if (mkdir(path, 0777) == 0 || errno == EEXIST) {
        struct stat st;
        if (stat(path, &st) == 0 && S_ISDIR(st.st_mode))
            return 0;
        snprintf(err, errlen, "%s exists and is not a directory; choose another -o DIR", path);
        return -1;
    }
    snprintf(err, errlen, "cannot create directory %s: %s; create its parent or choose another -o DIR",
             path, strerror(errno));
    return -1;
}

/* A path from fmt into out; -1 when it does not fit. */
static int pathf(char *out, size_t len, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int pathf(char *out, size_t len, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(out, len, fmt, ap);
    va_end(ap);
    return n < 0 || (size_t)n >= len ? -1 : 0;
}

/* path joined: a/b (fails when too long). */
static int join(char *out, size_t len, const char *a, const char *b)
{
    return pathf(out, len, "%s/%s", a, b);
}

/* A [sweep] number in [min, max], in the scene's syntax. */
static int parse_long(const char *s, long min, long max, long *out)
{
    double v;
    if (scene_parse_number(s, 1, &v) || v < (double)min || v > (double)max)
        return -1;
    *out = (long)v;
    return 0;
}

static int parse_real(const char *s, double min, double max, double *out)
{
    double v;
    if (scene_parse_number(s, 0, &v) || v < min || v > max)
        return -1;
    *out = v;
    return 0;
}

static void set_sweep_key(sweep_spec *sp, const char *key, const char *value, int line)
{
    const char *p = sp->path;
    int k = 0;
    while (k < SK_COUNT && strcmp(SWEEP_KEYS[k], key))
        k++;
    if (k == SK_COUNT) {
        sweep_fail(sp, "%s:%d: unknown key '%.60s' in [sweep]; the keys of [sweep] are: %s", p, line,
                   key, SWEEP_KEY_LIST);
        return;
    }
    if (sp->line[k]) {
        sweep_fail(sp, "%s:%d: key '%s' appears twice in [sweep] (first at line %d); keep one", p, line,
                   key, sp->line[k]);
        return;
    }
    sp->line[k] = line;
    if (!*value) {
        sweep_fail(sp, "%s:%d: [sweep] %s has no value; write '%s = ...'", p, line, key, key);
        return;
    }
    long l = 0;
    switch (k) {
    case SK_BASE:
        if (value[0] == '/' || !strchr(sp->path, '/')) {
            if (pathf(sp->base, sizeof sp->base, "%s", value))
                sweep_fail(sp, "%s:%d: [sweep] base is too long", p, line);
        } else {
            const char *slash = strrchr(sp->path, '/');
            if (pathf(sp->base, sizeof sp->base, "%.*s/%s", (int)(slash - sp->path), sp->path, value))
                sweep_fail(sp, "%s:%d: [sweep] base is too long", p, line);
        }
        break;
    case SK_RANKS:
        if (parse_long(value, 1, 1 << 20, &l))
            sweep_fail(sp, "%s:%d: [sweep] ranks = '%.60s' is not a whole number of ranks in [1, %d]; "
                           "e.g. ranks = 8", p, line, value, 1 << 20);
        sp->ranks = (int)l;
        break;
    case SK_TIME:
        if (parse_real(value, 0, 1e5, &sp->time_limit))
            sweep_fail(sp, "%s:%d: [sweep] time_limit = '%.60s' is not a number of hours in [0, 1e5] "
                           "(0: no limit); e.g. time_limit = 24", p, line, value);
        break;
    case SK_TARGET:
        if (snprintf(sp->target_error, sizeof sp->target_error, "%s", value) >=
            (int)sizeof sp->target_error)
            sweep_fail(sp, "%s:%d: [sweep] target_error is longer than %zu characters", p, line,
                       sizeof sp->target_error - 1);
        break;
    case SK_MIN_STEPS:
    case SK_CKPT:
        if (parse_long(value, 0, 1000000000000000L, &l))
            sweep_fail(sp, "%s:%d: [sweep] %s = '%.60s' is not a whole number of steps >= 0", p, line,
                       key, value);
        *(k == SK_CKPT ? &sp->checkpoint_every : &sp->min_steps) = l;
        break;
    case SK_REPLICAS:
        if (parse_long(value, 1, 10000, &l))
            sweep_fail(sp, "%s:%d: [sweep] replicas = '%.60s' is not a whole number in [1, 10000] (runs "
                           "of each point with seeds 1..N)", p, line, value);
        sp->replicas = (int)l;
        break;
    case SK_REF_ERROR:
        if (parse_real(value, 1e-6, 0.5, &sp->reference_error))
            sweep_fail(sp, "%s:%d: [sweep] reference_error = '%.60s' is not a relative error in "
                           "[1e-6, 0.5]; e.g. reference_error = 0.003 (0.3 %%)", p, line, value);
        break;
    case SK_LAUNCHER:
        if (snprintf(sp->launcher, sizeof sp->launcher, "%s", value) >= (int)sizeof sp->launcher)
            sweep_fail(sp, "%s:%d: [sweep] launcher is longer than %zu characters", p, line,
                       sizeof sp->launcher - 1);
        break;
    case SK_REFERENCE:
        if (!strcmp(value, "true"))
            sp->reference = 1;
        else if (!strcmp(value, "false"))
            sp->reference = 0;
        else
            sweep_fail(sp, "%s:%d: [sweep] reference = '%.60s' is not true or false", p, line, value);
        break;
    }
}

/* `k1 [k2 ...] = entry, entry, ...`: one axis. */
static void add_axis(sweep_spec *sp, char *keys, char *values, int line)
{
    const char *p = sp->path;
    if (sp->naxes == SWEEP_MAX_AXES) {
        sweep_fail(sp, "%s:%d: more than %d [vary] lines; join keys that change together", p, line,
                   SWEEP_MAX_AXES);
        return;
    }
    sweep_axis *ax = &sp->axis[sp->naxes];
    memset(ax, 0, sizeof *ax);
    ax->line = line;
    for (char *tok = strtok(keys, " \t"); tok; tok = strtok(NULL, " \t")) {
        if (ax->nkeys == SWEEP_MAX_LINKED) {
            sweep_fail(sp, "%s:%d: more than %d keys on one [vary] line", p, line, SWEEP_MAX_LINKED);
            return;
        }
        ax->key[ax->nkeys++] = mpc_strdup(tok);
    }
    sp->naxes++; /* owned from here on, freed with the spec */
    if (!*values) {
        sweep_fail(sp, "%s:%d: [vary] %s has no values; write e.g. '%s = 1, 2, 3'", p, line,
                   ax->key[0], ax->key[0]);
        return;
    }
    int entries = 1;
    for (const char *c = values; *c; c++)
        entries += *c == ',';
    ax->value = mpc_calloc((size_t)entries * (size_t)ax->nkeys, sizeof *ax->value);
    char *save = values;
    for (int e = 0; e < entries; e++) {
        char *comma = strchr(save, ',');
        if (comma)
            *comma = '\0';
        char *entry = save;
        save = comma ? comma + 1 : save + strlen(save);
        scene_strip_line(entry);
        if (!*entry) {
            sweep_fail(sp, "%s:%d: [vary] %s: value %d of the list is empty (two commas, or one at "
                           "an end?)", p, line, ax->key[0], e + 1);
            return;
        }
        int got = 0;
        char *tokens = entry;
        for (char *tok = strtok(tokens, " \t"); tok; tok = strtok(NULL, " \t")) {
            if (got < ax->nkeys)
                ax->value[e * ax->nkeys + got] = mpc_strdup(tok);
            got++;
        }
        if (got != ax->nkeys) {
            if (ax->nkeys == 1)
                sweep_fail(sp, "%s:%d: [vary] %s: value %d has spaces in it; separate the values with "
                               "commas", p, line, ax->key[0], e + 1);
            else
                sweep_fail(sp, "%s:%d: [vary] value %d gives %d value%s for the %d keys of the line "
                               "(one each, separated by spaces; the entries by commas)", p, line, e + 1,
                           got, got == 1 ? "" : "s", ax->nkeys);
            return;
        }
        ax->nvalues++;
    }
}

static void parse_sweep(sweep_spec *sp, char *text, size_t len)
{
    const char *p = sp->path;
    char section[16] = "";
    char *s = text, *end = text + len;
    if (len >= 3 && !memcmp(s, "\xEF\xBB\xBF", 3))
        s += 3;
    for (int n = 1; s < end && !sp->failed; n++) {
        char *e = s;
        while (e < end && *e != '\n' && *e != '\r')
            e++;
        char *next = e + (e < end && *e == '\r' && e + 1 < end && e[1] == '\n' ? 2 : 1);
        for (char *q = s; q < e; q++)
            if (((unsigned char)*q < 0x20 && *q != '\t') || *q == 0x7F) {
                sweep_fail(sp, "%s:%d: control character 0x%02X at column %d; the sweep file must be "
                               "plain text", p, n, (unsigned char)*q, (int)(q - s) + 1);
                return;
            }
        *e = '\0';
        scene_strip_line(s);
        if (!*s) {
            s = next;
            continue;
        }
        if (s[0] == '[') {
            char *close = strchr(s, ']');
            if (!close || close[1]) {
                sweep_fail(sp, "%s:%d: '%.60s' is not a section header; write [sweep] or [vary] on a "
                               "line of its own", p, n, s);
                return;
            }
            *close = '\0';
            char *name = s + 1;
            scene_strip_line(name);
            if (strcmp(name, "sweep") && strcmp(name, "vary")) {
                sweep_fail(sp, "%s:%d: unknown section [%.60s]; a sweep file has [sweep] and [vary]",
                           p, n, name);
                return;
            }
            snprintf(section, sizeof section, "%s", name);
            s = next;
            continue;
        }
        char *eq = strchr(s, '=');
        if (!eq) {
            sweep_fail(sp, "%s:%d: '%.60s' is not a 'key = value' line, a [section] header or a "
                           "comment (# or ;)", p, n, s);
            return;
        }
        *eq = '\0';
        char *key = s, *value = eq + 1;
        scene_strip_line(key);
        scene_strip_line(value);
        if (!*key)
            sweep_fail(sp, "%s:%d: '= %.60s' has no key; write 'key = value'", p, n, value);
        else if (!*section)
            sweep_fail(sp, "%s:%d: key '%.60s' comes before any [section] header; put it under [sweep] "
                           "or [vary]", p, n, key);
        else if (!strcmp(section, "sweep"))
            set_sweep_key(sp, key, value, n);
        else
            add_axis(sp, key, value, n);
        s = next;
    }
}

static void free_spec(sweep_spec *sp)
{
    for (int a = 0; a < sp->naxes; a++) {
        sweep_axis *ax = &sp->axis[a];
        for (int k = 0; k < ax->nkeys; k++)
            free(ax->key[k]);
        for (int v = 0; ax->value && v < ax->nvalues * ax->nkeys; v++)
            free(ax->value[v]);
        free(ax->value);
    }
}

/* The keys a scene has, "section.key\n" each, for checking the [vary] keys. */
static void collect_key(void *user, const char *section, const char *key, scene_kind kind,
                        const char *value, const char *unit, const char *meaning)
{
    text_add(user, "%s.%s\n", section, key);
}

static int key_known(const char *list, const char *key)
{
    size_t n = strlen(key);
    for (const char *l = list; (l = strstr(l, key)); l++)
        if ((l == list || l[-1] == '\n') && l[n] == '\n')
            return 1;
    return 0;
}

/* Whether two [vary] values are the same: equal text, or equal numbers (1 and 1.0). */
static int same_value(const char *a, const char *b)
{
    double x, y;
    return !strcmp(a, b) || (!scene_parse_number(a, 0, &x) && !scene_parse_number(b, 0, &y) && x == y);
}

/* No axis may list one entry twice: the points would share their seed and be averaged as if
 * they were replicas. */
static void check_duplicates(sweep_spec *sp)
{
    for (int a = 0; a < sp->naxes && !sp->failed; a++) {
        const sweep_axis *ax = &sp->axis[a];
        for (int e = 1; e < ax->nvalues && !sp->failed; e++)
            for (int f = 0; f < e && !sp->failed; f++) {
                int same = 1;
                for (int k = 0; k < ax->nkeys; k++)
                    same &= same_value(ax->value[e * ax->nkeys + k], ax->value[f * ax->nkeys + k]);
                if (same)
                    sweep_fail(sp, "%s:%d: [vary] %s: values %d and %d are the same (%s); remove one "
                                   "(replicas = N runs each point with N seeds)", sp->path, ax->line,
                               ax->key[0], f + 1, e + 1, ax->value[e * ax->nkeys]);
            }
    }
}

/* The [vary] keys: scene keys, not twice, none that the sweep sets itself. */
static void check_axes(sweep_spec *sp, const mpc_scene *base)
{
    sweep_text keys = {0};
    scene_visit(base, collect_key, &keys);
    static const struct {
        const char *key;
        int sweep_key; /* -1: always the sweep's */
    } OWN[] = {{"run.output", -1},          {"run.checkpoint", -1},
               {"run.seed", SK_REPLICAS},   {"run.max_hours", SK_TIME},
               {"run.target_error", SK_TARGET}, {"run.min_steps", SK_MIN_STEPS},
               {"run.checkpoint_every", SK_CKPT}};
    for (int a = 0; a < sp->naxes && !sp->failed; a++)
        for (int k = 0; k < sp->axis[a].nkeys && !sp->failed; k++) {
            const char *key = sp->axis[a].key[k];
            int line = sp->axis[a].line;
            if (!key_known(keys.s, key)) {
                sweep_fail(sp, "%s:%d: [vary] '%.60s' is not a scene key; write section.key as in "
                               "`mpcves keys` (e.g. vesicle.viscosity_contrast)", sp->path, line, key);
                break;
            }
            for (size_t o = 0; o < sizeof OWN / sizeof OWN[0]; o++)
                if (!strcmp(key, OWN[o].key) &&
                    (OWN[o].sweep_key < 0 || sp->line[OWN[o].sweep_key])) {
                    if (OWN[o].sweep_key < 0)
                        sweep_fail(sp, "%s:%d: [vary] %s is set by the sweep for every point (each "
                                       "point writes its own); remove it", sp->path, line, key);
                    else
                        sweep_fail(sp, "%s:%d: [vary] %s is also set by [sweep] %s; keep one", sp->path,
                                   line, key, SWEEP_KEYS[OWN[o].sweep_key]);
                }
            if (!sp->failed && sp->reference && !strcmp(key, "vesicle.eta_out"))
                sweep_fail(sp, "%s:%d: [vary] vesicle.eta_out is set by the sweep to each point's "
                               "measured reference (reference = true, the default); set [sweep] "
                               "reference = false to vary it", sp->path, line);
            for (int b = 0; b <= a && !sp->failed; b++)
                for (int j = 0; j < (b == a ? k : sp->axis[b].nkeys); j++)
                    if (!strcmp(sp->axis[b].key[j], key))
                        sweep_fail(sp, "%s:%d: [vary] %s is varied twice (line %d too); keep one",
                                   sp->path, line, key, sp->axis[b].line);
        }
    free(keys.s);
}

/* The solvent a reference run measures: what eta_out depends on, with the effective dt. */
static void solvent_signature(const mpc_scene *sc, char *buf, size_t len)
{
    int n = snprintf(buf, len, "n=%.15g kT=%.15g dt=%.15g box=%dx%d collision=%d grid_shift=%d",
                     sc->density, sc->kT, sc->derived.dt, sc->cells_x, sc->cells_y, sc->collision,
                     sc->grid_shift);
    if (sc->collision == MPC_SRD && n > 0 && (size_t)n < len)
        snprintf(buf + n, len - (size_t)n, " srd_angle=%.15g srd_thermostat=%d", sc->srd_angle,
                 sc->srd_thermostat);
}

/* Run control: may change between the legs of a point without making it another run. */
static int run_control(const char *line)
{
    static const char *const keys[] = {"run.steps=", "run.target_error=", "run.min_steps=",
                                       "run.max_hours=", "run.checkpoint_every="};
    for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++)
        if (!strncmp(line, keys[k], strlen(keys[k])))
            return 1;
    return 0;
}

/* The first line of a (one override a line) that b lacks, ignoring run control; NULL if none. */
static const char *first_missing(const char *a, const char *b, char *buf, size_t len)
{
    for (const char *l = a; *l;) {
        size_t n = strcspn(l, "\n");
        snprintf(buf, len, "%.*s", (int)n, l);
        l += n + (l[n] == '\n');
        if (!*buf || run_control(buf))
            continue;
        int found = 0;
        for (const char *m = b; *m && !found;) {
            size_t k = strcspn(m, "\n");
            found = k == strlen(buf) && !strncmp(m, buf, k);
            m += k + (m[k] == '\n');
        }
        if (!found)
            return buf;
    }
    return NULL;
}

static void format_hms(double hours, char *buf, size_t len)
{
    long minutes = (long)ceil(hours * 60 - 1e-9);
    snprintf(buf, len, "%ld:%02ld:00", minutes / 60, minutes % 60);
}

/* s as one shell word in single quotes (a ' as '\''): nothing in it is expanded or run. */
static void text_quoted(sweep_text *t, const char *s)
{
    text_add(t, "'");
    for (; *s; s++)
        text_add(t, *s == '\'' ? "'\\''" : "%c", *s);
    text_add(t, "'");
}

/* The shell functions of a claim on the file $claimfile, one runner per point or reference, as
 * the ensemble claims a point (sweep.h): a claim whose process is gone from this host, or that an
 * earlier run of this SLURM job left (a requeue), is stale and taken over. */
#define CLAIM_FUNCTIONS \
    "me=\"$(basename \"$0\") on $(hostname), pid $$${SLURM_JOB_ID:+, slurm job $SLURM_JOB_ID restart ${SLURM_RESTART_COUNT:-0}}\"\n" \
    "claim() { (set -o noclobber; printf '%s\\n' \"$me\" > \"$claimfile\") 2> /dev/null; }\n" \
    "stale() {\n" \
    "    if [ -n \"${SLURM_JOB_ID:-}\" ] && [[ $1 =~ ,\\ slurm\\ job\\ ([^ ]+)\\ restart\\ ([0-9]+) ]] &&\n" \
    "       [ \"${BASH_REMATCH[1]}\" = \"$SLURM_JOB_ID\" ] && [ \"${BASH_REMATCH[2]}\" != \"${SLURM_RESTART_COUNT:-0}\" ]; then\n" \
    "        return 0\n" \
    "    fi\n" \
    "    [[ $1 =~ \\ on\\ ([^,]*),\\ pid\\ ([0-9]+) ]] && [ \"${BASH_REMATCH[1]}\" = \"$(hostname)\" ] &&\n" \
    "        [ -d /proc/self ] || return 1\n" \
    "    # gone, or a zombie (a rank killed by MPI_Abort, not reaped yet)\n" \
    "    [ ! -d \"/proc/${BASH_REMATCH[2]}\" ] || [[ $(cat \"/proc/${BASH_REMATCH[2]}/stat\" 2> /dev/null) =~ \\)\\ Z ]]\n" \
    "}\n" \
    "# One takeover at a time, under a lock (mkdir is atomic): the claim must still be the one that\n" \
    "# was read. The lock is held for two commands; one that a killed runner left is cleared after a\n" \
    "# minute.\n" \
    "take_stale() {\n" \
    "    if ! mkdir \"$claimfile.takeover\" 2> /dev/null; then\n" \
    "        [ -n \"$(find \"$claimfile.takeover\" -maxdepth 0 -mmin +1 2> /dev/null)\" ] &&\n" \
    "            rmdir \"$claimfile.takeover\" 2> /dev/null && mkdir \"$claimfile.takeover\" 2> /dev/null || return 1\n" \
    "    fi\n" \
    "    local taken=1\n" \
    "    if [ \"$(head -n 1 \"$claimfile\" 2> /dev/null)\" = \"$1\" ]; then rm -f \"$claimfile\"; claim && taken=0; fi\n" \
    "    rmdir \"$claimfile.takeover\"\n" \
    "    return $taken\n" \
    "}\n" \
    "take_claim() { # $1 names the point or reference, $2 what its holder does: exit 73 if one holds it\n" \
    "    if ! claim; then\n" \
    "        old=$(head -n 1 \"$claimfile\" 2> /dev/null)\n" \
    "        if stale \"$old\" && take_stale \"$old\"; then\n" \
    "            echo \"$1: took over the stale claim '$old' (its process is gone)\"\n" \
    "        else\n" \
    "            echo \"$1: $2 by $old; it runs there (if that job is gone, remove $PWD/$claimfile)\" >&2\n" \
    "            exit 73\n" \
    "        fi\n" \
    "    fi\n" \
    "    trap 'rm -f \"$claimfile\"' EXIT\n" \
    "}\n"

/* The start of run_point.sh and run_ref.sh: the usage comment, the program, and the ID's entry of
 * TSV (column 2) in $VAR, which must match the pattern (a name inside the sweep directory); what
 * names the entries in messages. */
static void script_head(sweep_text *t, const char *usage, const char *mpcves, const char *script,
                        const char *what, const char *tsv, const char *var, const char *pattern)
{
    text_add(t, "#!/usr/bin/env bash\n# %s\n# Written by mpcves sweep.\nset -u\n"
                "here=$(CDPATH='' cd -- \"$(dirname -- \"${BASH_SOURCE[0]}\")\" > /dev/null && pwd)\n"
                "# the program's path, single-quoted: nothing in it is expanded\n"
                "# shellcheck disable=SC2016\nprogram=", usage);
    text_quoted(t, mpcves);
    text_add(t, "\nMPCVES=${MPCVES:-$program}\n"
                "if [ $# -lt 1 ]; then echo \"usage: $0 ID [LAUNCHER...]\" >&2; exit 2; fi\n"
                "id=$1\nshift\n"
                "%s=$(awk -F'\\t' -v id=\"$id\" 'NR > 1 && $1 == id { print $2 }' \"$here/%s\")\n"
                "if [ -z \"$%s\" ]; then echo \"%s: no %s $id in $here/%s\" >&2; exit 2; fi\n"
                "if ! [[ $%s =~ %s ]]; then\n"
                "    echo \"%s: $here/%s: %s $id names '$%s', not a name inside the sweep; write the "
                "directory again with mpcves sweep\" >&2\n    exit 2\nfi\n",
             var, tsv, var, script, what, tsv, var, pattern, script, tsv, what, var);
}

/* run_point.sh: the claim the ensemble takes too (sweep.h), then one leg of the point. */
static void point_script(sweep_text *t, const char *mpcves)
{
    script_head(t, "run_point.sh ID [LAUNCHER...]: runs point ID of points.tsv in its directory with\n"
                   "# LAUNCHER (srun; mpirun -n 8; nothing for one process): its first leg, or the next one from\n"
                   "# its checkpoint. Exit status: 0 finished (marker 'done'), 75 stopped with a checkpoint to\n"
                   "# continue from (a signal or run.max_hours), 73 another runner holds the point's claim,\n"
                   "# other: failed (marker 'failed' says why).",
                mpcves, "run_point.sh", "point", "points.tsv", "dir", "^p[0-9]+$");
    text_add(t, "%s",
             "cd \"$here/$dir\" || exit 2\n"
             "if [ -f \"" SWEEP_DONE "\" ]; then echo \"point $id ($dir): finished before\"; exit 0; fi\n"
             "claimfile=" SWEEP_CLAIM "\n"
             CLAIM_FUNCTIONS
             "take_claim \"point $id ($dir)\" \"claimed\"\n"
             "# a runner that finished it may have let go of its claim just before this one took it\n"
             "if [ -f \"" SWEEP_DONE "\" ]; then echo \"point $id ($dir): finished before\"; exit 0; fi\n"
             "sets=()\n"
             "# (a last line without its newline counts too)\n"
             "while IFS= read -r line || [ -n \"$line\" ]; do [ -n \"$line\" ] && sets+=(--set \"$line\"); done < point.args\n"
             "while IFS= read -r ref || [ -n \"$ref\" ]; do\n"
             "    # auto or a number (a decimal real, as the scene reads it) names no file\n"
             "    [ \"$ref\" = auto ] && continue\n"
             "    [[ $ref =~ ^[+-]?([0-9]+\\.?[0-9]*|\\.[0-9]+)([eE][+-]?[0-9]+)?$ ]] && continue\n"
             "    if [ ! -f \"$ref\" ] && [ -f \"${ref%.h5}.claim\" ]; then\n"
             "        echo \"point $id ($dir): its reference $ref is being measured ($(head -n 1 \"${ref%.h5}.claim\")); run it after that\" >&2\n"
             "        exit 73\n"
             "    fi\n"
             "    if [ ! -f \"$ref\" ]; then\n"
             "        echo \"its reference $ref is missing; run run_ref.sh first\" > " SWEEP_FAILED "\n"
             "        echo \"point $id ($dir): its reference $ref is missing; run $here/run_ref.sh first\" >&2\n"
             "        exit 2\n"
             "    fi\n"
             "done < <(sed -n 's/^vesicle\\.eta_out=//p' point.args)\n"
             "restart=()\n"
             "[ -f out.ckpt.h5 ] && restart=(--restart out.ckpt.h5)\n"
             "first=1\n"
             "[ -f run.log ] && first=$(($(wc -l < run.log) + 1))\n"
             "rm -f " SWEEP_FAILED "\n"
             "\"$@\" \"$MPCVES\" run scene.ini \"${sets[@]}\" ${restart[@]+\"${restart[@]}\"} >> run.log 2>&1\n"
             "rc=$?\n"
             "# a leg that wrote its stop line stopped with a checkpoint, whatever the launcher says\n"
             "# (Open MPI's mpirun exits 1 when it is itself sent the SIGTERM it passes on)\n"
             "# (anywhere in the line: a launcher may tag each line, as mpirun --tag-output and srun --label do)\n"
             "if tail -n +\"$first\" run.log | grep -q '" SWEEP_STOPPED_LINE "'; then\n"
             "    echo \"point $id ($dir): stopped with a checkpoint; run it again to continue\"\n"
             "    exit 75\n"
             "fi\n"
             "if [ $rc -ne 0 ]; then\n"
             "    echo \"exit status $rc; see $dir/run.log\" > " SWEEP_FAILED "\n"
             "    echo \"point $id ($dir): failed with exit status $rc (see $here/$dir/run.log)\" >&2\n"
             "    # Open MPI started by a srun without its PMI plugin: one line on the fix\n"
             "    if [ $# -gt 0 ] && tail -n +\"$first\" run.log | grep -Eq '" SWEEP_PMI_FAILURE "'; then\n"
             "        hint=\"" SWEEP_PMI_HINT "\"\n"
             "        echo \"$hint\" >> " SWEEP_FAILED "\n"
             "        echo \"point $id ($dir): hint: $hint\" >&2\n"
             "    fi\n"
             "    exit $rc\n"
             "fi\n"
             "date '+finished %F %T' > \"" SWEEP_DONE "\"\n"
             "echo \"point $id ($dir): finished\"\n");
}

static void ref_script(sweep_text *t, const sweep_spec *sp, const char *mpcves)
{
    script_head(t, "run_ref.sh ID [LAUNCHER...]: the reference run ID of refs.tsv (mpcves reference: eta_out of\n"
                   "# the points' solvent), in refs/. Exit status 0 when refs/rNN.h5 is written, 75 when a\n"
                   "# signal stopped it with a checkpoint (run it again to continue), 73 when another runner\n"
                   "# measures it (its claim refs/rNN.claim).",
                mpcves, "run_ref.sh", "reference", "refs.tsv", "file", "^r[0-9]+\\.h5$");
    text_add(t, "%s",
             "cd \"$here/refs\" || exit 2\n"
             "stem=${file%.h5}\n"
             "if [ -f \"$stem.done\" ]; then echo \"reference $id ($file): measured before\"; exit 0; fi\n"
             "claimfile=$stem.claim\n"
             CLAIM_FUNCTIONS
             "take_claim \"reference $id ($file)\" \"measured\"\n"
             "if [ -f \"$stem.done\" ]; then echo \"reference $id ($file): measured before\"; exit 0; fi\n"
             "sets=()\n"
             "while IFS= read -r line || [ -n \"$line\" ]; do [ -n \"$line\" ] && sets+=(--set \"$line\"); done < \"$stem.args\"\n");
    if (sp->reference_error > 0) /* [sweep] reference_error */
        text_add(t, "sets+=(--target-error %g)\n", sp->reference_error);
    text_add(t, "%s",
             "first=1\n"
             "[ -f \"$stem.log\" ] && first=$(($(wc -l < \"$stem.log\") + 1))\n"
             "\"$@\" \"$MPCVES\" reference ../scene.ini ${sets[@]+\"${sets[@]}\"} -o \"$file\" >> \"$stem.log\" 2>&1\n"
             "rc=$?\n"
             "# 3: --max-steps ended it above its target error; the file holds the error reached, which\n"
             "# enters the points' error bars\n"
             "if [ $rc -eq 3 ]; then echo \"reference $id ($file): above its target error (see refs/$stem.log)\"; rc=0; fi\n"
             "if [ $rc -eq 75 ]; then echo \"reference $id ($file): stopped with a checkpoint; run it again to continue\"; exit 75; fi\n"
             "if [ $rc -ne 0 ]; then\n"
             "    echo \"reference $id ($file): failed with exit status $rc (see $here/refs/$stem.log)\" >&2\n"
             "    # Open MPI started by a srun without its PMI plugin: one line on the fix\n"
             "    if [ $# -gt 0 ] && tail -n +\"$first\" \"$stem.log\" | grep -Eq '" SWEEP_PMI_FAILURE "'; then\n"
             "        echo \"reference $id ($file): hint: " SWEEP_PMI_HINT "\" >&2\n"
             "    fi\n"
             "    exit $rc\n"
             "fi\n"
             "date '+measured %F %T' > \"$stem.done\"\n"
             "echo \"reference $id ($file): measured\"\n");
}

/* slurm.sh (the points) or refs.slurm: one array task per entry, the same resources per task. The
 * directory's absolute path is written in, so that sbatch may be called from anywhere. */
static void slurm_script(sweep_text *t, const sweep_spec *sp, int refs, int n, const char *hms,
                         const char *absdir)
{
    text_add(t, "#!/bin/bash\n");
    text_add(t, "#SBATCH --job-name=%s\n", refs ? "mpcves-refs" : "mpcves-sweep");
    text_add(t, "#SBATCH --array=0-%d\n", n - 1);
    text_add(t, "#SBATCH --ntasks=%d\n", sp->ranks);
    if (hms[0])
        text_add(t, "#SBATCH --time=%s\n", hms);
    /* an eighth of a short limit, so that the signal does not stop every leg at its start */
    long lead = sp->time_limit > 0 ? (long)fmin(SWEEP_SIGNAL_LEAD, sp->time_limit * 3600 / 8) : SWEEP_SIGNAL_LEAD;
    text_add(t, "#SBATCH --signal=USR1@%ld\n#SBATCH --requeue\n#SBATCH --open-mode=append\n",
             lead > 1 ? lead : 1);
    /* #SBATCH lines take no quotes: a path with other characters relies on the submit directory */
    if (strspn(absdir, "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789/._+-") ==
        strlen(absdir))
        text_add(t, "#SBATCH --chdir=%s\n", absdir);
    else
        text_add(t, "# (no --chdir: the sweep's path has characters an #SBATCH line cannot hold; "
                    "submit from the sweep directory, as submit.sh does)\n");
    text_add(t, "#SBATCH --output=logs/%s-%%A_%%a.out\n", refs ? "ref" : "point");
    if (refs)
        text_add(t, "# One task per reference run of refs.tsv (submit.sh submits it before the "
                    "points).\n");
    else
        text_add(t, "# One task per point of points.tsv (submit.sh makes it wait for the references). "
                    "A task\n# whose run stops with a checkpoint (SIGUSR1 300 s before --time, or "
                    "run.max_hours) requeues\n# itself and continues from the checkpoint; a finished "
                    "point ends at once.\n");
    text_add(t, "# MPCVES_LAUNCH (default: [sweep] launcher) starts the ranks, MPCVES the program. Written "
                "by mpcves sweep.\nset -u\n# SLURM sends its USR1 to the job steps (the ranks under srun); one sent to\n"
                "# this shell too (scancel --full, --signal=B:USR1) must not end it: the run stops with its\n"
                "# checkpoint, and this script requeues the task (srun, mpirun and mpcves set their own handlers)\n"
                "trap '' USR1\n# the sweep directory, single-quoted: nothing in it is "
                "expanded\n# shellcheck disable=SC2016\nhere=");
    text_quoted(t, absdir);
    text_add(t, "\nlaunch=(");
    char words[sizeof sp->launcher];
    snprintf(words, sizeof words, "%s", sp->launcher);
    for (char *w = strtok(words, " \t"), *first = w; w; w = strtok(NULL, " \t")) {
        text_add(t, "%s", w == first ? "" : " ");
        text_quoted(t, w);
    }
    text_add(t, ")\n");
    text_add(t, "%s",
             "if [ -n \"${MPCVES_LAUNCH:-}\" ]; then read -r -a launch <<< \"$MPCVES_LAUNCH\"; fi\n"
             "id=${SLURM_ARRAY_TASK_ID:?this is a job array script: submit it with submit.sh or sbatch}\n");
    text_add(t, "if [ ! -f \"$here/%s\" ]; then echo \"%s: $here/%s is missing (was the sweep "
                "directory moved? write it again with mpcves sweep)\" >&2; exit 2; fi\n",
             refs ? "refs.tsv" : "points.tsv", refs ? "refs.slurm" : "slurm.sh",
             refs ? "refs.tsv" : "points.tsv");
    if (refs) {
        text_add(t, "%s", "\"$here/run_ref.sh\" \"$id\" \"${launch[@]}\"\n"
                          "rc=$?\n"
                          "if [ $rc -eq 75 ]; then\n"
                          "    scontrol requeue \"${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}\" && exit 0\n"
                          "    echo \"refs.slurm: scontrol requeue failed; run submit.sh again to continue\" >&2\n"
                          "    exit 1\n"
                          "fi\n"
                          "exit $rc\n");
    } else {
        text_add(t, "%s",
                 "\"$here/run_point.sh\" \"$id\" \"${launch[@]}\"\n"
                 "rc=$?\n"
                 "if [ $rc -eq 75 ]; then\n"
                 "    scontrol requeue \"${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}\" && exit 0\n"
                 "    echo \"slurm.sh: scontrol requeue failed; run submit.sh again to continue\" >&2\n"
                 "    exit 1\n"
                 "fi\n"
                 "# 73: another runner holds the point; it finishes it\n"
                 "[ $rc -eq 73 ] && exit 0\n"
                 "exit $rc\n");
    }
}

/* The SLURM scripts and the plain runner (docs/sweeps.md describes them). */
static int write_scripts(const char *dir, const sweep_spec *sp, int npoints, int nrefs,
                         const char *mpcves, char *err, size_t errlen)
{
    char path[SWEEP_PATH], hms[32] = "", absdir[PATH_MAX];
    if (sp->time_limit > 0)
        format_hms(sp->time_limit, hms, sizeof hms);
    if (!realpath(dir, absdir)) {
        snprintf(err, errlen, "%s: %s", dir, strerror(errno));
        return -1;
    }
    sweep_text t = {0};
    point_script(&t, mpcves);
    if (join(path, sizeof path, dir, "run_point.sh") || write_file(path, t.s, t.len, 1, err, errlen))
        goto fail;
    t.len = 0;
    ref_script(&t, sp, mpcves);
    if (join(path, sizeof path, dir, "run_ref.sh") || write_file(path, t.s, t.len, 1, err, errlen))
        goto fail;
    for (int refs = 0; refs < 2; refs++) {
        if (refs && !nrefs)
            break;
        t.len = 0;
        slurm_script(&t, sp, refs, refs ? nrefs : npoints, hms, absdir);
        if (join(path, sizeof path, dir, refs ? "refs.slurm" : "slurm.sh") ||
            write_file(path, t.s, t.len, 1, err, errlen))
            goto fail;
    }

    t.len = 0;
    text_add(&t, "%s",
             "#!/usr/bin/env bash\n"
             "# Submits the sweep to SLURM: the reference runs not measured yet (refs.slurm), then the job\n"
             "# array of the points (slurm.sh), which waits until every reference has succeeded. Written by\n"
             "# mpcves sweep.\n"
             "set -eu\n"
             "cd \"$(dirname \"$0\")\"\n"
             "mkdir -p logs\n"
             "dependency=()\n");
    if (nrefs)
        text_add(&t, "%s",
                 "missing=0\n"
                 "for a in refs/*.args; do [ -f \"${a%.args}.done\" ] || missing=1; done\n"
                 "if [ $missing -eq 1 ]; then\n"
                 "    refjob=$(sbatch --parsable refs.slurm)\n"
                 "    refjob=${refjob%%;*}\n"
                 "    echo \"references: job $refjob\"\n"
                 "    # a reference that fails cancels the points instead of leaving them pending\n"
                 "    dependency=(--dependency=afterok:\"$refjob\" --kill-on-invalid-dep=yes)\n"
                 "fi\n");
    text_add(&t, "%s", "sbatch ${dependency[@]+\"${dependency[@]}\"} slurm.sh\n");
    if (join(path, sizeof path, dir, "submit.sh") || write_file(path, t.s, t.len, 1, err, errlen))
        goto fail;

    t.len = 0;
    text_add(&t, "#!/usr/bin/env bash\n"
                 "# Runs the whole sweep on this machine: the references, then every point not finished yet,\n"
                 "# each on RANKS ranks started with MPIRUN (defaults: %d, mpirun --bind-to none). Run it again\n"
                 "# to continue the points that stopped. Unbound: Open MPI binds a small job to the first cores,\n"
                 "# so two runners side by side would share them. Written by mpcves sweep.\n"
                 "set -u\n"
                 "here=$(CDPATH='' cd -- \"$(dirname -- \"${BASH_SOURCE[0]}\")\" > /dev/null && pwd)\n"
                 "RANKS=${RANKS:-%d}\n", sp->ranks, sp->ranks);
    text_add(&t, "%s",
             "read -r -a mpirun <<< \"${MPIRUN:-mpirun --bind-to none}\"\n"
             "finished=0 stopped=0 busy=0 failed=0\n"
             "# the lists are read first: mpirun passes its standard input to the ranks\n"
             "mapfile -t refs < <(awk -F'\\t' 'NR > 1 { print $1 }' \"$here/refs.tsv\")\n"
             "mapfile -t points < <(awk -F'\\t' 'NR > 1 { print $1 }' \"$here/points.tsv\")\n"
             "for id in ${refs[@]+\"${refs[@]}\"}; do\n"
             "    \"$here/run_ref.sh\" \"$id\" \"${mpirun[@]}\" -n \"$RANKS\"\n"
             "    case $? in 0 | 73) ;; *) failed=$((failed + 1)) ;; esac # 73: another runner measures it\n"
             "done\n"
             "for id in \"${points[@]}\"; do\n"
             "    \"$here/run_point.sh\" \"$id\" \"${mpirun[@]}\" -n \"$RANKS\"\n"
             "    case $? in\n"
             "    0) finished=$((finished + 1)) ;;\n"
             "    75) stopped=$((stopped + 1)) ;;\n"
             "    73) busy=$((busy + 1)) ;;\n"
             "    *) failed=$((failed + 1)) ;;\n"
             "    esac\n"
             "done\n"
             "echo \"run_all.sh: $finished points finished, $stopped stopped (run again to continue), $busy run by another runner, $failed failed\"\n"
             "[ $failed -eq 0 ]\n");
    if (join(path, sizeof path, dir, "run_all.sh") || write_file(path, t.s, t.len, 1, err, errlen))
        goto fail;
    free(t.s);
    return 0;
fail:
    if (!err[0])
        snprintf(err, errlen, "%s: path too long", dir);
    free(t.s);
    return -1;
}

static void add_override(sweep_point *pt, int cap, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void add_override(sweep_point *pt, int cap, const char *fmt, ...)
{
    if (pt->nover >= cap)
        MPC_DIE("too many overrides for a point (a bug)");
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    char *s = mpc_malloc((size_t)n + 1);
    va_start(ap, fmt);
    vsnprintf(s, (size_t)n + 1, fmt, ap);
    va_end(ap);
    pt->over[pt->nover++] = s;
}

void sweep_default_dir(const char *sweep_path, char *dir, size_t len)
{
    const char *name = strrchr(sweep_path, '/');
    name = name ? name + 1 : sweep_path;
    size_t n = strlen(name);
    if (n > 6 && !strcmp(name + n - 6, ".sweep"))
        n -= 6;
    snprintf(dir, len, "%.*s", (int)n, name);
}

void sweep_program_path(const char *argv0, char *buf, size_t len)
{
    char real[PATH_MAX];
    if (realpath("/proc/self/exe", real) || realpath(argv0, real))
        snprintf(buf, len, "%s", real);
    else
        snprintf(buf, len, "%s", argv0);
}

int sweep_check_point(const mpc_scene *sc, int ranks, char *why, size_t len)
{
    int *cols = mpc_malloc((size_t)(ranks + 1) * sizeof *cols);
    char err[MPC_SCENE_ERRLEN];
    int bad = domain_split(sc->cells_x, ranks, setup_max_columns_per_step(sc), setup_owner_load(sc),
                           cols, err, sizeof err);
    free(cols);
    if (bad) {
        snprintf(why, len, "%s: %s", sc->path, err);
        return -1;
    }
    /* as the driver would refuse it on one node */
    if (memory_check(sc, ranks, 1, memory_physical(), err, sizeof err)) {
        snprintf(why, len, "%s: %s", sc->path, err);
        return -1;
    }
    mpc_observables o;
    obs_init(&o, sc, obs_nmodes(sc));
    bad = obs_targets_parse(&o, sc->target_error, err, sizeof err);
    obs_destroy(&o);
    if (bad)
        snprintf(why, len, "%s: %s", sc->path, err);
    return bad ? -1 : 0;
}

/* Point pt as `mpcves run` would take it in its directory DIR/pNNNN: the scene parser, a
 * reference file it names (read from there), the split on [sweep] ranks and the target errors.
 * psc gets its scene (without the reference the sweep measures). 0, or -1 with the line in why. */
static int check_point(const sweep_spec *sp, const char *dir, const char *base_text, size_t base_len,
                       const sweep_point *pt, mpc_scene *psc, char *why, size_t len)
{
    if (scene_parse_text(sp->base, base_text, base_len, pt->nover, pt->over, psc, why, len))
        return -1;
    if (psc->eta_out_file[0] && !(sp->reference && psc->has_vesicle)) {
        /* a file of the user's, read in the point's directory */
        char file[sizeof psc->eta_out_file];
        snprintf(file, sizeof file, "%s", psc->eta_out_file);
        if (file[0] != '/') {
            snprintf(why, len, "[vesicle] eta_out = %s is a relative path, which each point reads in "
                               "its own directory %s/pNNNN/; give its absolute path, or let the sweep "
                               "measure the reference (reference = true)", file, dir);
            return -1;
        }
        mpc_comm self = comm_self();
        if (reference_resolve(&self, sp->base, base_text, pt->nover, pt->over, psc, why, len))
            return -1;
    }
    return sweep_check_point(psc, sp->ranks, why, len);
}

/* -o DIR must be new, empty, or a directory that mpcves sweep wrote: nothing else is overwritten. */
static void check_target_dir(sweep_spec *sp, const char *dir)
{
    struct stat st;
    if (stat(dir, &st))
        return; /* new (make_dir reports what else it may be) */
    if (!S_ISDIR(st.st_mode)) {
        sweep_fail(sp, "-o %s exists and is not a directory; choose another -o DIR", dir);
        return;
    }
    DIR *d = opendir(dir);
    int entries = 0;
    for (struct dirent *e; d && (e = readdir(d));)
        entries += strcmp(e->d_name, ".") && strcmp(e->d_name, "..");
    if (d)
        closedir(d);
    char path[SWEEP_PATH];
    char *tsv = entries && !join(path, sizeof path, dir, "points.tsv") ? read_file(path, NULL) : NULL;
    int ours = tsv && !strncmp(tsv, SWEEP_POINTS_HEADER "\n", strlen(SWEEP_POINTS_HEADER) + 1) &&
               !join(path, sizeof path, dir, "source.sweep") && exists(path);
    free(tsv);
    if (entries && !ours)
        sweep_fail(sp, "-o %s holds files and is not a directory of mpcves sweep (no points.tsv and "
                       "source.sweep of a sweep); nothing was written; choose a new or empty -o DIR",
                   dir);
}

/* The step of a point's checkpoint, -1 if there is none to read. */
static long long checkpoint_step(const char *path)
{
    long long step = -1;
    hid_t f = h5io_open_read(path);
    if (f >= 0) {
        if (h5io_read_attr_llong(f, "step", &step))
            step = -1;
        H5Fclose(f);
    }
    return step;
}

/* A sweep being written: its file, its base scene and its points. */
typedef struct {
    sweep_spec sp;
    char *text, *base_text; /* the sweep file and the base scene */
    size_t len, base_len;
    mpc_scene sc;           /* the base scene */
    sweep_point *pts;
    long npoints;
    int width;              /* digits of the point directories' numbers */
    int nrefs;
    char (*sigs)[256];      /* the references' effective solvents */
} sweep_build;

/* Reads and checks the sweep file and its base scene; returns -1 with b->sp.err set. */
static int read_sweep(sweep_build *b, const char *sweep_path)
{
    sweep_spec *sp = &b->sp;
    b->text = read_file(sweep_path, &b->len);
    if (!b->text) {
        snprintf(sp->err, sp->errlen, "cannot read sweep file %s: %s; give the path of a .sweep file "
                                      "(see input/)", sweep_path, read_error(errno));
        sp->failed = 1;
        return -1;
    }
    if (memchr(b->text, '\0', b->len))
        sweep_fail(sp, "%s: holds a NUL byte; the sweep file must be plain text", sweep_path);
    else
        parse_sweep(sp, b->text, b->len);
    if (!sp->failed && !sp->line[SK_BASE])
        sweep_fail(sp, "%s: required key 'base' is missing from [sweep]; add 'base = SCENE.ini' (a "
                       "path relative to the sweep file)", sweep_path);
    char why[MPC_SCENE_ERRLEN];
    if (!sp->failed) {
        b->base_text = read_file(sp->base, &b->base_len);
        if (!b->base_text)
            sweep_fail(sp, "%s:%d: [sweep] base = %s cannot be read: %s", sweep_path,
                       sp->line[SK_BASE], sp->base, read_error(errno));
        else if (scene_parse_text(sp->base, b->base_text, b->base_len, 0, NULL, &b->sc, why, sizeof why))
            sweep_fail(sp, "%s:%d: [sweep] base: %s", sweep_path, sp->line[SK_BASE], why);
    }
    if (!sp->failed)
        check_axes(sp, &b->sc);
    check_duplicates(sp);
    b->npoints = sp->replicas;
    for (int a = 0; a < sp->naxes && !sp->failed; a++) {
        b->npoints *= sp->axis[a].nvalues;
        if (b->npoints > SWEEP_MAX_POINTS)
            sweep_fail(sp, "%s:%d: the sweep has more than %d points; split it", sweep_path,
                       sp->axis[a].line, SWEEP_MAX_POINTS);
    }
    b->width = 4;
    while (b->npoints > 1 && pow(10, b->width) < (double)b->npoints)
        b->width++;
    return sp->failed ? -1 : 0;
}

/* The overrides of point i: the axes' values and the replica seed, then the run settings. */
static void point_overrides(const sweep_spec *sp, long i, int cap, sweep_point *pt)
{
    pt->over = mpc_calloc((size_t)cap, sizeof *pt->over);
    long rest = i / sp->replicas;
    int choice[SWEEP_MAX_AXES];
    for (int a = sp->naxes - 1; a >= 0; a--) {
        choice[a] = (int)(rest % sp->axis[a].nvalues);
        rest /= sp->axis[a].nvalues;
    }
    for (int a = 0; a < sp->naxes; a++)
        for (int k = 0; k < sp->axis[a].nkeys; k++)
            add_override(pt, cap, "%s=%s", sp->axis[a].key[k],
                         sp->axis[a].value[choice[a] * sp->axis[a].nkeys + k]);
    if (sp->replicas > 1)
        add_override(pt, cap, "run.seed=%ld", i % sp->replicas + 1);
    pt->nvary = pt->nover;
    add_override(pt, cap, "run.output=out.h5");
    add_override(pt, cap, "run.checkpoint=out.ckpt.h5");
    if (sp->line[SK_TARGET])
        add_override(pt, cap, "run.target_error=%s", sp->target_error);
    if (sp->line[SK_MIN_STEPS])
        add_override(pt, cap, "run.min_steps=%ld", sp->min_steps);
    if (sp->line[SK_CKPT])
        add_override(pt, cap, "run.checkpoint_every=%ld", sp->checkpoint_every);
    if (sp->time_limit > 0) /* before SLURM's limit: the start and the checkpoint need time */
        add_override(pt, cap, "run.max_hours=%.6g",
                     sp->time_limit - fmin(0.25 * sp->time_limit, 1.0 / 6.0));
}

/* The points, each checked by the scene parser (without the reference, which it reads from a
 * file); the references by effective solvent. */
static void build_points(sweep_build *b, const char *sweep_path, const char *dir)
{
    sweep_spec *sp = &b->sp;
    b->pts = mpc_calloc((size_t)b->npoints, sizeof *b->pts);
    b->sigs = mpc_calloc((size_t)b->npoints, sizeof *b->sigs);
    int cap = 8;
    for (int a = 0; a < sp->naxes; a++)
        cap += sp->axis[a].nkeys;
    for (long i = 0; i < b->npoints; i++) {
        sweep_point *pt = &b->pts[i];
        point_overrides(sp, i, cap, pt);
        mpc_scene psc;
        pt->ref = -1;
        char pwhy[2 * MPC_SCENE_ERRLEN];
        if (check_point(sp, dir, b->base_text, b->base_len, pt, &psc, pwhy, sizeof pwhy)) {
            sweep_fail(sp, "%s: point %ld (p%0*ld) cannot run: %s; change the sweep or its base "
                           "scene (nothing was written)", sweep_path, i, b->width, i, pwhy);
            return;
        }
        pt->steps = psc.steps;
        if (sp->reference && psc.has_vesicle) {
            char (*sig)[256] = &b->sigs[b->nrefs];
            solvent_signature(&psc, *sig, sizeof *sig);
            int r = 0;
            while (r < b->nrefs && strcmp(b->sigs[r], *sig))
                r++;
            if (r == b->nrefs)
                b->nrefs++;
            pt->ref = r;
            add_override(pt, cap, "vesicle.eta_out=../refs/r%02d.h5", r);
        }
    }
}

/* Before anything is written: no point directory of DIR holds a run of other settings. */
static void check_existing_points(sweep_build *b, const char *sweep_path, const char *dir)
{
    sweep_spec *sp = &b->sp;
    char path[SWEEP_PATH], pdir[64], line[1024];
    for (long i = 0; i < b->npoints && !sp->failed; i++) {
        pathf(pdir, sizeof pdir, "p%0*ld", b->width, i);
        char args_path[SWEEP_PATH], scene_path[SWEEP_PATH], out_path[SWEEP_PATH], ck_path[SWEEP_PATH];
        if (join(path, sizeof path, dir, pdir) || join(args_path, sizeof args_path, path, "point.args") ||
            join(scene_path, sizeof scene_path, path, "scene.ini") ||
            join(out_path, sizeof out_path, path, "out.h5") ||
            join(ck_path, sizeof ck_path, path, "out.ckpt.h5")) {
            sweep_fail(sp, "%s: path too long", dir);
            return;
        }
        if (!exists(out_path) && !exists(ck_path))
            continue;
        char *old = read_file(args_path, NULL), *old_scene = read_file(scene_path, NULL);
        sweep_text now = {0};
        for (int k = 0; k < b->pts[i].nover; k++)
            text_add(&now, "%s\n", b->pts[i].over[k]);
        const char *diff = NULL;
        if (!old)
            diff = "(no point.args)";
        else if (!old_scene || strcmp(old_scene, b->base_text))
            diff = "(its scene.ini is not the base scene)";
        else if (!(diff = first_missing(now.s, old, line, sizeof line)))
            diff = first_missing(old, now.s, line, sizeof line);
        if (diff)
            sweep_fail(sp, "%s holds a run of other settings than point %ld of %s (%s); write the "
                           "sweep to a new directory, or remove %s", path, i, sweep_path, diff, path);
        free(old);
        free(old_scene);
        free(now.s);
    }
}

/* A reference measured before to a looser target than the sweep now asks (reference_error) is
 * measured again: its done marker goes, and run_ref.sh runs it. */
static void tighter_reference(const sweep_build *b, const char *dir, int r)
{
    char name[32], file[SWEEP_PATH], done[SWEEP_PATH];
    snprintf(name, sizeof name, "refs/r%02d.h5", r);
    if (join(file, sizeof file, dir, name))
        return;
    snprintf(name, sizeof name, "refs/r%02d.done", r);
    if (join(done, sizeof done, dir, name) || !exists(done))
        return;
    double want = b->sp.reference_error > 0 ? b->sp.reference_error : REFERENCE_DEFAULT_TARGET, had = 0;
    hid_t f = h5io_open_read(file);
    if (f < 0)
        return;
    int got = !h5io_read_attr_double(f, "target_error", &had);
    H5Fclose(f);
    if (got && had > want * (1 + 1e-9)) {
        unlink(done);
        printf("reference %d (r%02d.h5): measured to %g, the sweep asks %g: run_ref.sh measures it "
               "again\n", r, r, had, want);
    }
}

/* DIR's own files: the base scene, the sweep file, logs/, refs/ with each reference's
 * overrides, points.tsv and refs.tsv. */
static int write_tables(const sweep_build *b, const char *dir, char *err, size_t errlen)
{
    char path[SWEEP_PATH];
    sweep_text t = {0};
    int bad = join(path, sizeof path, dir, "scene.ini") ||
              write_file(path, b->base_text, b->base_len, 0, err, errlen) ||
              join(path, sizeof path, dir, "source.sweep") ||
              write_file(path, b->text, b->len, 0, err, errlen) ||
              join(path, sizeof path, dir, "logs") || make_dir(path, err, errlen) ||
              join(path, sizeof path, dir, "refs") || make_dir(path, err, errlen);
    text_add(&t, SWEEP_POINTS_HEADER "\n");
    for (long i = 0; i < b->npoints; i++) {
        text_add(&t, "%ld\tp%0*ld\t", i, b->width, i);
        for (int k = 0; k < b->pts[i].nvary; k++)
            text_add(&t, "%s%s", k ? " " : "", b->pts[i].over[k]);
        text_add(&t, "\n");
    }
    bad = bad || join(path, sizeof path, dir, "points.tsv") || write_file(path, t.s, t.len, 0, err, errlen);
    t.len = 0;
    text_add(&t, "id\tfile\toverrides\n");
    for (int r = 0; r < b->nrefs && !bad; r++) {
        long first = 0;
        while (b->pts[first].ref != r)
            first++;
        text_add(&t, "%d\tr%02d.h5\t", r, r);
        sweep_text args = {0};
        text_add(&args, "%s", "");
        for (int k = 0; k < b->pts[first].nvary; k++) {
            text_add(&t, "%s%s", k ? " " : "", b->pts[first].over[k]);
            text_add(&args, "%s\n", b->pts[first].over[k]);
        }
        text_add(&t, "\n");
        char name[32];
        snprintf(name, sizeof name, "refs/r%02d.args", r);
        bad = join(path, sizeof path, dir, name) || write_file(path, args.s, args.len, 0, err, errlen);
        free(args.s);
        if (!bad)
            tighter_reference(b, dir, r);
    }
    bad = bad || join(path, sizeof path, dir, "refs.tsv") || write_file(path, t.s, t.len, 0, err, errlen);
    free(t.s);
    return bad ? -1 : 0;
}

/* Each point's directory: its overrides, the base scene, its markers cleared (a finished point
 * is kept, *kept, unless its run control changed and it is not past the new run.steps, *reset). */
static int write_point_dirs(const sweep_build *b, const char *dir, int *kept, int *reset, char *err,
                            size_t errlen)
{
    sweep_text t = {0};
    int bad = 0;
    for (long i = 0; i < b->npoints && !bad; i++) {
        char pdir[64], pd[SWEEP_PATH], f[SWEEP_PATH];
        pathf(pdir, sizeof pdir, "p%0*ld", b->width, i);
        if (join(pd, sizeof pd, dir, pdir) || make_dir(pd, err, errlen)) {
            bad = 1;
            break;
        }
        t.len = 0;
        for (int k = 0; k < b->pts[i].nover; k++)
            text_add(&t, "%s\n", b->pts[i].over[k]);
        char *old = join(f, sizeof f, pd, "point.args") ? NULL : read_file(f, NULL);
        if (write_file(f, t.s, t.len, 0, err, errlen)) {
            free(old);
            bad = 1;
            break;
        }
        join(f, sizeof f, pd, SWEEP_DONE);
        if (exists(f)) {
            char ck[SWEEP_PATH];
            /* run control changed: the next leg continues, unless the run is already at or past the
             * new run.steps (it has nothing left to run) */
            if (old && strcmp(old, t.s) &&
                (join(ck, sizeof ck, pd, "out.ckpt.h5") || checkpoint_step(ck) < b->pts[i].steps)) {
                unlink(f);
                (*reset)++;
            } else {
                (*kept)++;
            }
        }
        free(old);
        /* the claim stays: a runner may hold it now (an ensemble started with the sweep file rewrites
         * a directory that another job works on); a stale one is taken over by the next runner */
        join(f, sizeof f, pd, SWEEP_FAILED);
        unlink(f);
        bad = join(f, sizeof f, pd, "scene.ini") || write_file(f, b->base_text, b->base_len, 0, err, errlen);
    }
    free(t.s);
    return bad ? -1 : 0;
}

int sweep_write(const char *sweep_path, const char *dir, const char *mpcves, char *err, size_t errlen)
{
    sweep_build b = {.sp = {.path = sweep_path, .ranks = 1, .replicas = 1, .reference = 1,
                            .err = err, .errlen = errlen}};
    sweep_spec *sp = &b.sp;
    snprintf(sp->target_error, sizeof sp->target_error, "none");
    snprintf(sp->launcher, sizeof sp->launcher, "srun");
    err[0] = '\0';
    int kept = 0, reset = 0;
    if (read_sweep(&b, sweep_path) == 0)
        build_points(&b, sweep_path, dir);
    if (!sp->failed)
        check_target_dir(sp, dir);
    if (!sp->failed)
        check_existing_points(&b, sweep_path, dir);
    if (!sp->failed && (make_dir(dir, err, errlen) || write_tables(&b, dir, err, errlen) ||
                        write_point_dirs(&b, dir, &kept, &reset, err, errlen) ||
                        write_scripts(dir, sp, (int)b.npoints, b.nrefs, mpcves, err, errlen)))
        sp->failed = 1;
    if (!sp->failed) {
        printf("wrote %s: %ld point%s, %d reference run%s", dir, b.npoints, b.npoints == 1 ? "" : "s",
               b.nrefs, b.nrefs == 1 ? "" : "s");
        if (kept)
            printf("; %d point%s finished before, kept", kept, kept == 1 ? "" : "s");
        if (reset)
            printf("; %d finished before with other run control, to continue", reset);
        printf("\n");
        printf("run it with %s/run_all.sh (this machine), %s/submit.sh (SLURM), or\n"
               "  mpirun -n N %s ensemble %s --ranks-per-member K\n", dir, dir, mpcves, dir);
    }
    for (long i = 0; b.pts && i < b.npoints; i++) {
        for (int k = 0; k < b.pts[i].nover; k++)
            free(b.pts[i].over[k]);
        free(b.pts[i].over);
    }
    free(b.pts);
    free(b.sigs);
    free(b.base_text);
    free(b.text);
    free_spec(sp);
    return sp->failed ? -1 : 0;
}

int sweep_command(const mpc_comm *world, int argc, char **argv)
{
    const char *path = NULL, *dir = NULL;
    for (int i = 2; i < argc; i++) {
        if (!strcmp(argv[i], "-o")) {
            if (i + 1 == argc)
                comm_fail_all(world, "-o needs a directory, e.g. -o runs/grid");
            dir = argv[++i];
        } else if (argv[i][0] == '-' || path) {
            comm_fail_all(world, "unexpected argument '%s'; usage: mpcves sweep SWEEP [-o DIR]", argv[i]);
        } else {
            path = argv[i];
        }
    }
    if (!path)
        comm_fail_all(world, "no sweep file given; usage: mpcves sweep SWEEP [-o DIR] (see input/*.sweep)");
    char def[SWEEP_PATH], err[2 * MPC_SCENE_ERRLEN] = "", prog[SWEEP_PATH];
    if (!dir) {
        sweep_default_dir(path, def, sizeof def);
        dir = def;
    }
    int rc = 0;
    if (world->rank == 0) {
        sweep_program_path(argv[0], prog, sizeof prog);
        rc = sweep_write(path, dir, prog, err, sizeof err);
    }
    comm_bcast(world, &rc, sizeof rc, 0);
    if (rc)
        comm_fail_all(world, "%s", err);
    return 0;
}
