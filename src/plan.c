/* plan.c — what a run will cost before it runs: `mpcves bench` measures this machine,
 * `mpcves plan` predicts a scene's time and error bars from that measurement.
 *
 * Cost model (per collision step, on N ranks): the slowest slab,
 *     t_step = max_r [ N_s c_solvent cols_r / L_x + (r == 0) N_p (n_sub c_bead + c_couple) ],
 * c_solvent the solvent stages' cost per particle and step (stream, migrate, bin, collide,
 * observe, output; measured on the bench's ranks, so it includes their communication), c_bead
 * the membrane's cost per bead and substep (measured with the paper's coupling, whose membrane
 * stage is the Verlet substeps alone), c_couple the rest of the coupling per bead and step (the
 * default coupling's pick, streaming and K checks: its couple stage less the substeps), both on
 * one rank, where no stage waits for another rank; cols_r the split of domain.c, which narrows
 * rank 0 (the owner) by the membrane's cost down to a floor.
 *
 * c_solvent is measured for each collision rule (the SRD collision costs less than half of AT+a's).
 *
 * Error models (T the run's length after run.discard; each checked against 8 seeds of the paper
 * case, docs/plan.md):
 *   eta:      WALL_NOISE times the Green-Kubo bound of a T-long mean of the wall stress of the
 *             channel (area V), Var = 2 eta kT / (V T), divided by the shear rate;
 *   eta_I (wall stress): that error over eta_out phi;
 *   eta_I (strip): STRIP_NOISE (BOX_NOISE for the box) times the same bound for the region's
 *             area A (Var = 2 eta kT A / T of its integrated stress), over eta_out gamma_dot S0;
 *             the contour CONTOUR_OVER_STRIP times the strip's (and its step CONTOUR_STEP_COST
 *             times the strip's);
 *   eta_I (stresslet), Theta, A: err = rate / sqrt(T / tau_c), the rates measured on shipped
 *             scenes (RATES below names the run each comes from).
 */
#include "plan.h"

#include <errno.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "domain.h"
#include "error.h"
#include "memory.h"
#include "membrane.h"
#include "setup.h"
#include "sim.h"
#include "stressstrip.h"

/* Error rates per sqrt(tau_c): the rms of the errors 8 seeds of input/paper_pe82.sweep's lambda = 1,
 * S* = 0.80 point quote after 7.84 tau_c (tools/replicas.py, docs/plan.md). */
static const struct {
    const char *name, *from;
    double rate;
} RATES[] = {
    {"eta_intrinsic_stresslet", "paper case, 8 seeds, 7.84 tau_c: 0.170", 0.170 * 2.801},
    /* tank-treading; near and past lambda_c the rate is about 4 times this (input/paper_pe82.sweep:
     * 0.13 rad after 14.5 tau_c at lambda = 3, 0.16 after 7.9 at lambda = 7) */
    {"inclination", "paper case, 8 seeds, 7.84 tau_c: 0.0549 rad", 0.0549 * 2.801},
    {"asphericity", "paper case, 8 seeds, 7.84 tau_c: 0.00214", 0.00214 * 2.801},
};

/* What the runs quote over the Green-Kubo bound of their area (8 seeds of the same point, errors
 * with a window of at least 1 tau_c; docs/plan.md): the wall-stress eta 0.465 against 0.393, its
 * error taken without the change of the channel's momentum moment (the seeds scatter by 0.364);
 * the strip's eta_I, with the collisions' mean virial, 0.38 against 0.343 for its area (they
 * scatter by 0.425). */
#define WALL_NOISE 1.18
#define STRIP_NOISE 1.11
/* the box (vesicle.strip_region = box), 6 seeds of the same point: 0.321 against 0.279 for the box's
 * area as strip_area below counts it (they scatter by 0.284) */
#define BOX_NOISE 1.15
/* the contour (vesicle.strip_region = contour): its error over the strip's on the same trajectories,
 * 17 seeds of the paper case (0.297 against 0.343, docs/stresslet.md) */
#define CONTOUR_OVER_STRIP 0.866
/* ... and its step over the strip's: the weight for each particle in its zone, in the particles'
 * sum and the collision's levers (paper case, one rank, 7 pairs of whole runs: median 1.10) */
#define CONTOUR_STEP_COST 1.10

/* The area of the vesicle's stress strip: the weight's width and height around the initial ellipse,
 * its long axis taken along x for the width and along y for the height (a tumbling vesicle stands
 * up), the widest the vesicle gets each way. */
static double strip_area(const mpc_scene *sc, mpc_strip_region region, int *box)
{
    mpc_membrane m;
    membrane_init(&m, sc->beads);
    membrane_ellipse(&m, sc->radius, sc->reduced_area, 0.5 * sc->cells_x, 0.5 * sc->cells_y);
    double *upright = mpc_malloc((size_t)m.n * sizeof *upright);
    for (int i = 0; i < m.n; i++)
        upright[i] = m.x[i] - 0.5 * sc->cells_x + 0.5 * sc->cells_y;
    mpc_stress_strip b;
    stress_strip_around(&b, m.n, m.x, upright, sc->strip_margin, sc->strip_ramp, sc->cells_x,
                        sc->walls_enabled ? sc->cells_y : 0, region, sc->derived.dt);
    free(upright);
    membrane_destroy(&m);
    *box = !b.full_y;
    return stress_strip_width(&b) * stress_strip_height(&b, sc->cells_y);
}

/* The collision rules in mpc_collision_rule order: the bench scene's key and the calibration's. */
static const struct {
    const char *rule, *key;
} RULES[] = {{"at+a", "solvent_ns_per_particle_step"},
             {"at-a", "solvent_ns_per_particle_step_at-a"},
             {"srd", "solvent_ns_per_particle_step_srd"}};
#define NRULES (int)(sizeof RULES / sizeof RULES[0])

typedef struct {
    double solvent_ns[NRULES];   /* per particle step, for each collision rule (0: not measured) */
    double bead_ns, couple_ns;   /* per bead substep, per bead step */
    int ranks;
    char when[64], host[64];
} calibration;

/* The cost model plan uses without a calibration file: mpcves bench on the 2-core development
 * machine (an AMD EPYC virtual machine, 1 rank, 2026-12-17, after issue 20; its host ran slow that
 * day, so these overstate an idle node's times). A machine of one's own is measured with bench. */
static const calibration BUILTIN = {.solvent_ns = {52.77, 34.42, 28.45}, .bead_ns = 7.323,
                                    .couple_ns = 1827, .ranks = 1, .when = "2026-12-17",
                                    .host = "the 2-core development machine"};

/* the paper channel; %s: the collision rule */
static const char BENCH_SOLVENT[] =
    "[box]\ncells_x = 144\ncells_y = 44\n[solvent]\ndensity = 10\ndt = 0.016\ncollision = %s\n"
    "[walls]\nvelocity = 0.3\n[run]\nsteps = 600\nsample_every = 100\noutput = none\n";
static const char BENCH_VESICLE[] =
    "[box]\ncells_x = 32\ncells_y = 16\n[solvent]\ndensity = 10\ndt = 0.015\n[vesicle]\n"
    "radius = 3\nbeads = 96\nsubsteps = 16\narea_stiffness = 0.05\n[run]\nsteps = 1500\n"
    "sample_every = 100\noutput = none\n";
static const char BENCH_VESICLE_PAPER[] =
    "[box]\ncells_x = 32\ncells_y = 16\n[solvent]\ndensity = 10\ndt = 0.015\n[vesicle]\n"
    "radius = 3\nbeads = 96\nsubsteps = 16\narea_stiffness = 0.05\ncoupling = paper\n[run]\n"
    "steps = 1500\nsample_every = 100\noutput = none\n";

static mpc_run_record bench_one(const mpc_comm *c, const char *name, const char *text)
{
    mpc_scene sc;
    char err[MPC_SCENE_ERRLEN];
    if (scene_parse(name, text, 0, NULL, &sc, err, sizeof err))
        MPC_DIE("built-in bench scene refused: %s", err);
    mpc_sim *sim = sim_create(c, &sc, text, 0, NULL, 0, NULL);
    mpc_run_record r;
    sim_run(sim, &r);
    sim_destroy(&sim);
    return r;
}

static double solvent_seconds(const mpc_run_record *r)
{
    static const int ids[] = {TIMER_STREAM, TIMER_MIGRATE, TIMER_BIN, TIMER_COLLIDE, TIMER_OBSERVE,
                              TIMER_OUTPUT};
    double t = 0;
    for (size_t k = 0; k < sizeof ids / sizeof ids[0]; k++)
        t += r->stage_seconds[ids[k]];
    return t;
}

#define CALIBRATION_HEADER "# mpcves calibration"

/* A cost of the calibration: a finite number >= 0 (> 0 for the required ones). */
static int parse_cost(const char *v, double *out, int required)
{
    char *end;
    *out = strtod(v, &end);
    return end != v && !*end && isfinite(*out) && (required ? *out > 0 : *out >= 0) ? 0 : -1;
}

/* Whether path is a regular file or nothing: checked before an open, since opening a FIFO would
 * wait for a writer. */
static int regular_or_missing(const char *path)
{
    struct stat st;
    return stat(path, &st) || S_ISREG(st.st_mode);
}

/* 0, or 1 when there is no file at path, or -1 with the line in why when it is not a
 * calibration that mpcves bench wrote or holds a value that is not a cost. */
static int read_calibration(const char *path, calibration *cal, char *why, size_t len)
{
    if (!regular_or_missing(path)) {
        snprintf(why, len, "cannot read the calibration %s: it is not a regular file", path);
        return -1;
    }
    FILE *f = fopen(path, "r");
    if (!f && errno == ENOENT)
        return 1;
    if (!f) {
        snprintf(why, len, "cannot read the calibration %s: %s", path, strerror(errno));
        return -1;
    }
    char line[256];
    int found = 0, n = 0, bad = 0;
    memset(cal, 0, sizeof *cal);
    while (!bad && fgets(line, sizeof line, f)) {
        line[strcspn(line, "\n")] = '\0';
        if (n++ == 0 && strncmp(line, CALIBRATION_HEADER, strlen(CALIBRATION_HEADER))) {
            snprintf(why, len, "%s is not a calibration of mpcves bench (its first line is not '%s'); "
                               "give the file bench wrote, or a new path for bench to write",
                     path, CALIBRATION_HEADER);
            bad = 1;
            break;
        }
        char *eq = strstr(line, " = ");
        if (line[0] == '#' || !eq)
            continue;
        *eq = '\0';
        const char *v = eq + 3;
        int rule = -1, rc = 0;
        for (int k = 0; k < NRULES; k++)
            if (!strcmp(line, RULES[k].key))
                rule = k;
        if (rule >= 0) {
            rc = parse_cost(v, &cal->solvent_ns[rule], rule == 0);
            found += rule == 0;
        } else if (!strcmp(line, "membrane_ns_per_bead_substep")) {
            rc = parse_cost(v, &cal->bead_ns, 1);
            found++;
        } else if (!strcmp(line, "couple_ns_per_bead_step")) {
            rc = parse_cost(v, &cal->couple_ns, 0);
            found++;
        } else if (!strcmp(line, "ranks")) {
            double r;
            rc = parse_cost(v, &r, 1) || r != floor(r) || r > 1 << 24 ? -1 : 0;
            cal->ranks = rc ? 0 : (int)r;
            found++;
        } else if (!strcmp(line, "when")) {
            snprintf(cal->when, sizeof cal->when, "%s", v);
        } else if (!strcmp(line, "host")) {
            snprintf(cal->host, sizeof cal->host, "%s", v);
        }
        if (rc) {
            snprintf(why, len, "%s: %s = %s is not a cost (a finite number above 0); run mpcves "
                               "bench --calibration %s again", path, line, v, path);
            bad = 1;
        }
    }
    fclose(f);
    if (!bad && n == 0) {
        snprintf(why, len, "%s is empty, not a calibration of mpcves bench; give the file bench "
                           "wrote, or a new path for bench to write", path);
        bad = 1;
    }
    if (!bad && found != 4) {
        snprintf(why, len, "%s lacks some of the costs of mpcves bench; run mpcves bench "
                           "--calibration %s again", path, path);
        bad = 1;
    }
    return bad ? -1 : 0;
}

/* Rank 0: whether bench may write path: a new file, or a calibration (why says why not). */
static int may_overwrite(const char *path, char *why, size_t len)
{
    if (!regular_or_missing(path)) {
        snprintf(why, len, "%s is not a regular file; give bench --calibration a file's path", path);
        return 0;
    }
    FILE *f = fopen(path, "r");
    if (!f) { /* a new file: its directory must take it, checked before the measurement */
        int fd = open(path, O_WRONLY | O_CREAT | O_EXCL, 0644);
        if (fd < 0) {
            snprintf(why, len, "bench: cannot create the calibration %s (%s); give a writable "
                               "path with --calibration FILE", path, strerror(errno));
            return 0;
        }
        close(fd);
        unlink(path);
        return 1;
    }
    char line[64] = "";
    int ours = fgets(line, sizeof line, f) &&
               !strncmp(line, CALIBRATION_HEADER, strlen(CALIBRATION_HEADER));
    fclose(f);
    if (!ours)
        snprintf(why, len, "--calibration %s exists and is not a calibration of mpcves bench; it is "
                           "left as it is: give another path", path);
    return ours;
}

/* The --target names plan predicts for sc (predict's), or 1 after the line that refuses one. */
static int check_targets(const mpc_scene *sc, int ntargets, char *const *targets)
{
    const char *names[6];
    int n = 0;
    if (sc->derived.gamma_dot != 0) {
        names[n++] = "viscosity";
        if (sc->has_vesicle) {
            names[n++] = "eta_intrinsic_strip";
            names[n++] = "eta_intrinsic";
        }
    }
    if (sc->has_vesicle) {
        names[n++] = "eta_intrinsic_stresslet";
        names[n++] = "inclination";
        names[n++] = "asphericity";
    }
    char list[256] = "";
    for (int k = 0; k < n; k++)
        snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", k ? ", " : "", names[k]);
    for (int t = 0; t < ntargets; t++) {
        const char *tg = targets[t];
        size_t len = strcspn(tg, ":");
        int known = 0;
        for (int k = 0; k < n; k++)
            known |= strlen(names[k]) == len && !strncmp(tg, names[k], len);
        char *end;
        double want = strtod(tg + len + 1, &end);
        if (!known) {
            fprintf(stderr, "mpcves: error: --target %s: the plan predicts no '%.*s' for %s; it "
                            "predicts: %s (e.g. --target %s:0.01)\n", tg, (int)len, tg, sc->path,
                    n ? list : "nothing (no walls in motion, no vesicle)", n ? names[0] : "inclination");
            return 1;
        }
        if (end == tg + len + 1 || *end || !isfinite(want) || !(want > 0)) {
            fprintf(stderr, "mpcves: error: --target %s: '%s' is not an error bar (a number above "
                            "0); e.g. --target %.*s:0.01\n", tg, tg + len + 1, (int)len, tg);
            return 1;
        }
    }
    return 0;
}

int plan_bench(const mpc_comm *c, const char *path)
{
    char why[1200] = "";
    int ok = c->rank == 0 ? may_overwrite(path, why, sizeof why) : 1;
    comm_bcast(c, &ok, sizeof ok, 0);
    if (!ok)
        comm_fail_all(c, "%s", why);
    double t0 = comm_time();
    calibration cal = {.ranks = c->size};
    for (int k = 0; k < NRULES; k++) {
        char text[sizeof BENCH_SOLVENT + 16], name[64];
        snprintf(text, sizeof text, BENCH_SOLVENT, RULES[k].rule);
        snprintf(name, sizeof name, "bench: solvent, %s", RULES[k].rule);
        mpc_run_record sol = bench_one(c, name, text);
        /* per core: a rank holds particles_start / size particles */
        double per_rank = (double)sol.particles_start / c->size;
        cal.solvent_ns[k] = 1e9 * solvent_seconds(&sol) / (per_rank * (double)sol.step);
    }
    mpc_run_record ves, paper;
    if (c->rank == 0) {
        mpc_comm self = comm_self();
        paper = bench_one(&self, "bench: vesicle, paper coupling", BENCH_VESICLE_PAPER);
        ves = bench_one(&self, "bench: vesicle", BENCH_VESICLE);
    }
    comm_bcast(c, &paper, sizeof paper, 0);
    comm_bcast(c, &ves, sizeof ves, 0);
    cal.bead_ns = 1e9 * paper.stage_seconds[TIMER_MEMBRANE] / (96.0 * 16.0 * paper.step);
    double couple = ves.stage_seconds[TIMER_COUPLE] + ves.stage_seconds[TIMER_MEMBRANE];
    cal.couple_ns = fmax(0.0, 1e9 * couple / (96.0 * ves.step) - 16.0 * cal.bead_ns);
    if (c->rank)
        return 0;
    time_t now = time(NULL);
    strftime(cal.when, sizeof cal.when, "%Y-%m-%d %H:%M UTC", gmtime(&now));
    if (gethostname(cal.host, sizeof cal.host))
        snprintf(cal.host, sizeof cal.host, "unknown");
    FILE *f = fopen(path, "w");
    if (!f) {
        fprintf(stderr, "mpcves: error: cannot write the calibration %s (%s); give a writable path "
                        "with --calibration FILE\n", path, strerror(errno));
        return 1;
    }
    fprintf(f, "# mpcves calibration (calibrate on an idle node: the costs are wall-clock times)\n");
    fprintf(f, "# written by mpcves bench on %s, %s, %d rank%s (%.0f s)\n",
            cal.host, cal.when, c->size, c->size > 1 ? "s" : "", comm_time() - t0);
    for (int k = 0; k < NRULES; k++)
        fprintf(f, "%s = %.6g\n", RULES[k].key, cal.solvent_ns[k]);
    fprintf(f, "membrane_ns_per_bead_substep = %.6g\ncouple_ns_per_bead_step = %.6g\nranks = %d\n"
               "when = %s\nhost = %s\n", cal.bead_ns, cal.couple_ns, cal.ranks, cal.when, cal.host);
    fclose(f);
    printf("calibration written to %s: solvent %.4g ns per particle step (at-a %.4g, srd %.4g), "
           "membrane %.4g ns per bead substep, couple %.4g ns per bead step (%d rank%s)\n",
           path, cal.solvent_ns[0], cal.solvent_ns[1], cal.solvent_ns[2], cal.bead_ns,
           cal.couple_ns, c->size, c->size > 1 ? "s" : "");
    return 0;
}

static double rate_of(const char *name)
{
    for (size_t k = 0; k < sizeof RATES / sizeof RATES[0]; k++)
        if (!strcmp(RATES[k].name, name))
            return RATES[k].rate;
    return NAN;
}

/* Prints one predicted error and, for a target, the run it needs. */
static void predict(const char *label, const char *name, double err, double T, double tstep,
                    double dt, int ranks, int ntargets, char *const *targets)
{
    printf("  %-34s +- %.3g after the run\n", label, err);
    for (int t = 0; t < ntargets; t++) {
        size_t n = strcspn(targets[t], ":");
        if (strlen(name) != n || strncmp(targets[t], name, n) || !targets[t][n])
            continue;
        double want = atof(targets[t] + n + 1);
        if (!(want > 0))
            continue;
        double Tneed = T * (err / want) * (err / want), steps = Tneed / dt;
        printf("    target +- %g: about %.3g steps (%.3g time units), %.3g core-hours on %d rank%s\n",
               want, steps, Tneed, steps * tstep * ranks / 3600.0, ranks, ranks > 1 ? "s" : "");
    }
}

/* The error bars the scene's run should reach, each with the run a target needs (models:
 * docs/plan.md). */
static void predict_errors(const mpc_scene *sc, double area, double tstep, int ranks, int ntargets,
                           char *const *targets)
{
    const mpc_derived *d = &sc->derived;
    double T = sc->steps * sc->derived.dt * (1 - sc->discard);
    printf("predicted error bars after %.4g time units%s (models: docs/plan.md):\n", T,
           sc->has_vesicle ? "" : "");
    if (d->gamma_dot != 0) {
        double eta = sc->has_vesicle ? d->eta_out : d->eta_formula;
        double err_eta = WALL_NOISE * sqrt(2 * eta * sc->kT / (area * T)) / fabs(d->gamma_dot);
        predict("eta (wall stress)", "viscosity", err_eta, T, tstep, sc->derived.dt, ranks, ntargets,
                targets);
        if (sc->has_vesicle)
            predict("<eta_I> (wall stress)", "eta_intrinsic", err_eta / (d->eta_out * d->phi), T,
                    tstep, sc->derived.dt, ranks, ntargets, targets);
    }
    if (sc->has_vesicle && d->gamma_dot != 0) {
        /* the strip's noise is the Green-Kubo bound of its area's stress, as the wall's of the channel */
        int box, contour = sc->strip_region == STRIP_REGION_CONTOUR;
        double A = strip_area(sc, contour ? STRIP_REGION_BOX : (mpc_strip_region)sc->strip_region, &box);
        double noise = (box ? BOX_NOISE : STRIP_NOISE) * sqrt(2 * d->eta_out * sc->kT * A / T);
        if (contour && box) /* the contour, where it fits, against the strip */
            noise = CONTOUR_OVER_STRIP * STRIP_NOISE *
                    sqrt(2 * d->eta_out * sc->kT * strip_area(sc, STRIP_REGION_STRIP, &box) / T);
        predict("<eta_I> (strip)", "eta_intrinsic_strip", noise / (d->eta_out * d->gamma_dot * d->s0),
                T, tstep, sc->derived.dt, ranks, ntargets, targets);
    }
    if (sc->has_vesicle) {
        double tc = T / d->tau_c;
        predict("<eta_I> (stresslet)", "eta_intrinsic_stresslet",
                rate_of("eta_intrinsic_stresslet") / sqrt(tc), T, tstep, sc->derived.dt, ranks, ntargets,
                targets);
        predict("<Theta> [rad]", "inclination", rate_of("inclination") / sqrt(tc), T, tstep, sc->derived.dt,
                ranks, ntargets, targets);
        predict("<A>", "asphericity", rate_of("asphericity") / sqrt(tc), T, tstep, sc->derived.dt, ranks,
                ntargets, targets);
    }
}

int plan_print(const mpc_comm *c, const mpc_scene *sc, int ranks, int ntargets,
               char *const *targets, const char *calibration_path, const char *named_by)
{
    if (c->rank)
        return 0;
    if (check_targets(sc, ntargets, targets))
        return 1;
    calibration cal; /* read first: a bad one is refused before the plan is printed */
    char why[1200];
    int got = read_calibration(calibration_path, &cal, why, sizeof why);
    if (got < 0) {
        fprintf(stderr, "mpcves: error: %s\n", why);
        return 1;
    }
    if (got > 0 && named_by) {
        fprintf(stderr, "mpcves: error: the calibration %s (%s) does not exist; make it with `mpcves bench "
                        "--calibration %s`, or name no calibration to plan with the built-in costs\n",
                calibration_path, named_by, calibration_path);
        return 1;
    }
    const mpc_derived *d = &sc->derived;
    int *cols = mpc_malloc((size_t)(ranks + 1) * sizeof *cols);
    char err[MPC_SCENE_ERRLEN];
    if (domain_split(sc->cells_x, ranks, setup_max_columns_per_step(sc), setup_owner_load(sc), cols,
                     err, sizeof err)) {
        fprintf(stderr, "mpcves: error: %s: %s\n", sc->path, err);
        free(cols);
        return 1;
    }
    double phys = memory_physical();
    if (memory_check(sc, ranks, ranks, phys, err, sizeof err))
        printf("warning: %s: %s (if all %d ranks share one node)\n", sc->path, err, ranks);

    double area = (double)sc->cells_x * sc->cells_y, particles = sc->density * area;
    printf("plan for %s on %d rank%s\n", sc->path, ranks, ranks > 1 ? "s" : "");
    printf("  box %d x %d cells, %.0f particles, dt = %g, %ld steps; slabs of", sc->cells_x,
           sc->cells_y, particles, sc->derived.dt, sc->steps);
    for (int r = 0; r < ranks; r++)
        printf("%s%d", r ? "/" : " ", cols[r + 1] - cols[r]);
    printf(" columns; memory about %.3g MB per rank\n", memory_estimate(sc, ranks) / 1e6);
    if (sc->walls_enabled)
        printf("  v_wall = %.5g, shear rate %.5g, Ma = %.4f, eta (formula) = %.5g\n", sc->derived.wall_velocity,
               d->gamma_dot, d->mach, d->eta_formula);
    int stages[TIMER_COUNT], ns = sim_stages(sc, ranks, stages);
    printf("  stages:");
    for (int k = 0; k < ns; k++)
        printf(" %s", TIMER_NAMES[stages[k]]);
    printf("\n");
    if (sc->has_vesicle)
        printf("  Re = %.4f, Ma = %.4f, Pe = %.3g, tau_c = %.5g = %.0f steps; omega dt_p = %.3f "
               "(%s mode; stable below 2, accurate below 0.5: margin %.2fx)\n",
               d->reynolds, d->mach, d->peclet, d->tau_c, d->tau_c / sc->derived.dt, d->omega_dtp,
               d->omega_mode, 0.5 / d->omega_dtp);
    if (sc->has_vesicle) {
        char note[160] = "";
        if (d->stress_ratio > MPC_COMPRESSION_NOTE)
            snprintf(note, sizeof note, ": above %g the flow compresses the solvent enough to lift "
                     "eta_I (strip) above the wall stress (docs/stresslet.md)", MPC_COMPRESSION_NOTE);
        printf("  viscous stress / pressure eta_out gamma_dot / (n kT) = %.3g%s\n", d->stress_ratio, note);
    }

    if (got > 0) {
        printf("  no calibration in %s: the times below are the built-in costs of the development "
               "machine; `mpirun -n %d mpcves bench --calibration %s` (about 30 s) measures this one\n",
               calibration_path, ranks, calibration_path);
        cal = BUILTIN;
    }
    double beads = sc->has_vesicle ? sc->beads : 0, substeps = sc->has_vesicle ? sc->substeps : 0;
    double owner = 1e-9 * beads * (substeps * cal.bead_ns + cal.couple_ns);
    int rule = sc->collision >= 0 && sc->collision < NRULES ? sc->collision : 0;
    double solvent_ns = cal.solvent_ns[rule] > 0 ? cal.solvent_ns[rule] : cal.solvent_ns[0];
    /* the slowest slab sets the step: rank 0 holds the vesicle and the columns the split leaves it
     * (never below the split's floor, so a small box cannot hide the membrane behind the others) */
    double tstep = 0;
    for (int r = 0; r < ranks; r++) {
        double t = 1e-9 * particles * solvent_ns * (cols[r + 1] - cols[r]) / sc->cells_x +
                   (r == 0 ? owner : 0);
        tstep = t > tstep ? t : tstep;
    }
    if (sc->has_vesicle && sc->strip_region == STRIP_REGION_CONTOUR)
        tstep *= CONTOUR_STEP_COST;
    free(cols);
    printf("  cost model %s%s (%s, %s, %d rank%s): %.4g ns per particle step (%s%s), %.4g ns "
           "per bead substep\n", got > 0 ? "built in" : "from ", got > 0 ? "" : calibration_path,
           cal.host, cal.when, cal.ranks,
           cal.ranks > 1 ? "s" : "", solvent_ns, RULES[rule].rule,
           cal.solvent_ns[rule] > 0 ? "" : ": not in the calibration, at+a's cost; rerun bench",
           cal.bead_ns);
    if (ranks > 1 && owner > 0.5 * tstep)
        printf("  note: the owner's membrane (%.3g ms per step) is most of the step; fewer ranks "
               "per run use the cores better\n", 1e3 * owner);
    double run_s = tstep * sc->steps;
    printf("  predicted: %.3g ms per step, %.3g s per run (%.3g core-hours)", 1e3 * tstep, run_s,
           run_s * ranks / 3600.0);
    if (sc->has_vesicle)
        printf(", %.3g s per tau_c", tstep * d->tau_c / sc->derived.dt);
    printf("\n");

    predict_errors(sc, area, tstep, ranks, ntargets, targets);
    return 0;
}
