/* sweep.c — the directories `mpcves sweep` writes (see sweep.h, docs/sweeps.md), from a sweep
 * file (sweep_file.c parses it). The points are the Cartesian product of the axes in file order,
 * the last axis fastest, then the replicas (seeds 1..N) fastest of all.
 *
 * Every point is checked here as `mpcves run` would take it in its directory (the scene parser,
 * a reference file it names, the split on [sweep] ranks, the target names), so that a point that
 * cannot run is refused before anything is written, and so that the references follow the
 * effective solvent of each point (dt may follow from solvent.mach and the vesicle keys): one
 * reference run per distinct (n, kT, dt, channel, collision rule). -o DIR must be new, empty or
 * a sweep's own. A point keeps its directory across rewrites of the sweep: its run is kept when
 * the scene and the overrides that are not run control (run.steps, run.target_error,
 * run.min_steps, run.max_hours, run.checkpoint_every) are unchanged; when only the run control
 * changed, its "done" marker is dropped so that the next leg continues from the checkpoint with
 * the new settings; a directory with a run of other physics is refused, never overwritten. The
 * job scripts are sweep_scripts.c's.
 *
 * The files are written by one process, so this module needs no MPI (a reference file is read
 * on comm_self).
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
#include "sweep_file.h"
#include "sweep_scripts.h"
#include "textfile.h"

/* One point: its overrides (the axes' and the seed), then the run settings of the sweep. */
typedef struct {
    int nvary;       /* overrides from [vary] and the replica seed */
    char **over;     /* nvary + run settings (+ the reference) */
    int nover;
    int ref;         /* reference index, -1 for none */
    long steps;      /* its run.steps */
} sweep_point;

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
    mpc_text keys = {0};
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
    char *tsv = entries && !join(path, sizeof path, dir, "points.tsv") ? text_read(path, NULL) : NULL;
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
    b->text = text_read(sweep_path, &b->len);
    if (!b->text) {
        snprintf(sp->err, sp->errlen, "cannot read sweep file %s: %s; give the path of a .sweep file "
                                      "(see input/)", sweep_path, text_read_error(errno));
        sp->failed = 1;
        return -1;
    }
    if (memchr(b->text, '\0', b->len))
        sweep_fail(sp, "%s: holds a NUL byte; the sweep file must be plain text", sweep_path);
    else
        sweep_parse(sp, b->text, b->len);
    if (!sp->failed && !sp->line[SK_BASE])
        sweep_fail(sp, "%s: required key 'base' is missing from [sweep]; add 'base = SCENE.ini' (a "
                       "path relative to the sweep file)", sweep_path);
    char why[MPC_SCENE_ERRLEN];
    if (!sp->failed) {
        b->base_text = text_read(sp->base, &b->base_len);
        if (!b->base_text)
            sweep_fail(sp, "%s:%d: [sweep] base = %s cannot be read: %s", sweep_path,
                       sp->line[SK_BASE], sp->base, text_read_error(errno));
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
        char *old = text_read(args_path, NULL), *old_scene = text_read(scene_path, NULL);
        mpc_text now = {0};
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
    mpc_text t = {0};
    int bad = join(path, sizeof path, dir, "scene.ini") ||
              text_write(path, b->base_text, b->base_len, 0, err, errlen) ||
              join(path, sizeof path, dir, "source.sweep") ||
              text_write(path, b->text, b->len, 0, err, errlen) ||
              join(path, sizeof path, dir, "logs") || make_dir(path, err, errlen) ||
              join(path, sizeof path, dir, "refs") || make_dir(path, err, errlen);
    text_add(&t, SWEEP_POINTS_HEADER "\n");
    for (long i = 0; i < b->npoints; i++) {
        text_add(&t, "%ld\tp%0*ld\t", i, b->width, i);
        for (int k = 0; k < b->pts[i].nvary; k++)
            text_add(&t, "%s%s", k ? " " : "", b->pts[i].over[k]);
        text_add(&t, "\n");
    }
    bad = bad || join(path, sizeof path, dir, "points.tsv") || text_write(path, t.s, t.len, 0, err, errlen);
    t.len = 0;
    text_add(&t, "id\tfile\toverrides\n");
    for (int r = 0; r < b->nrefs && !bad; r++) {
        long first = 0;
        while (b->pts[first].ref != r)
            first++;
        text_add(&t, "%d\tr%02d.h5\t", r, r);
        mpc_text args = {0};
        text_add(&args, "%s", "");
        for (int k = 0; k < b->pts[first].nvary; k++) {
            text_add(&t, "%s%s", k ? " " : "", b->pts[first].over[k]);
            text_add(&args, "%s\n", b->pts[first].over[k]);
        }
        text_add(&t, "\n");
        char name[32];
        snprintf(name, sizeof name, "refs/r%02d.args", r);
        bad = join(path, sizeof path, dir, name) || text_write(path, args.s, args.len, 0, err, errlen);
        free(args.s);
        if (!bad)
            tighter_reference(b, dir, r);
    }
    bad = bad || join(path, sizeof path, dir, "refs.tsv") || text_write(path, t.s, t.len, 0, err, errlen);
    free(t.s);
    return bad ? -1 : 0;
}

/* Each point's directory: its overrides, the base scene, its markers cleared (a finished point
 * is kept, *kept, unless its run control changed and it is not past the new run.steps, *reset). */
static int write_point_dirs(const sweep_build *b, const char *dir, int *kept, int *reset, char *err,
                            size_t errlen)
{
    mpc_text t = {0};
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
        char *old = join(f, sizeof f, pd, "point.args") ? NULL : text_read(f, NULL);
        if (text_write(f, t.s, t.len, 0, err, errlen)) {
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
        bad = join(f, sizeof f, pd, "scene.ini") || text_write(f, b->base_text, b->base_len, 0, err, errlen);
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
    sweep_settings settings = {.ranks = sp->ranks, .time_limit = sp->time_limit,
                               .reference_error = sp->reference_error, .launcher = sp->launcher};
    if (!sp->failed && (make_dir(dir, err, errlen) || write_tables(&b, dir, err, errlen) ||
                        write_point_dirs(&b, dir, &kept, &reset, err, errlen) ||
                        sweep_write_scripts(dir, &settings, (int)b.npoints, b.nrefs, mpcves, err,
                                            errlen)))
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
    sweep_spec_free(sp);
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
