/* reference.c — the measured outer viscosity (see reference.h and docs/reference.md).
 *
 * The run: a solvent-only copy of the scene (the keys that set the viscosity, nothing else) is
 * written as scene text and run with sim_create/sim_run in legs that continue one another through
 * a checkpoint beside REF.h5 (removed at the end). The first leg's length follows from the
 * Green-Kubo bound on the noise of the mean wall stress, Var(<sigma>) = 2 eta kT / (V T), V = L_x L_y:
 * with sigma = eta gamma_dot, a relative error e needs T = 2 kT / (eta V gamma_dot^2 e^2). The real
 * block error is larger (the wall stress is the noisiest place to read the stress), so each leg
 * ends with the error measured and, if it is above the target, the run is extended to
 * T (err/target)^2, 10 % more, up to --max-steps. The fastest shear wins: the error at a fixed
 * time falls as 1/v_wall, and an MPC fluid's viscosity does not depend on the shear rate
 * (tests/test_reference.sh checks that at two wall velocities).
 */
#include "reference.h"

#include <errno.h>
#include <hdf5.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "checkpoint.h"
#include "error.h"
#include "h5io.h"
#include "sim.h"

#define REFERENCE_KIND "mpcves reference"
/* The first leg spans at least this many slowest-mode momentum relaxation times L_y^2 n/(pi^2 eta):
 * the block error needs a series much longer than the wall stress's correlation time. */
#define REFERENCE_MIN_RELAXATIONS 20.0
/* Samples in the first leg (the blocking levels need a few hundred). */
#define REFERENCE_SAMPLES 512
/* Default cap: this many times the first leg (a block error 5x the Green-Kubo bound). */
#define REFERENCE_CAP_FACTOR 25
/* The most steps a reference may run (--max-steps, or what its target error asks for): far
 * beyond any machine, and far below a long's range. */
#define REFERENCE_MAX_STEPS 1e15
/* The most particle updates the first leg may ask for: about 900 core-hours at 3e7 updates/s a
 * core (the paper channel on one core of the development machine). A target error that needs
 * more is a typo or a box to split into sweep points. */
#define REFERENCE_MAX_UPDATES 1e14
#define REFERENCE_UPDATES_PER_CORE_SECOND 3e7
/* Exit status of a run stopped by a signal with its checkpoint (sysexits' EX_TEMPFAIL, as the
 * sweep scripts take it). */
#define REFERENCE_STOPPED 75

/* What a reference file holds, as rank 0 read it (broadcast as bytes). */
typedef struct {
    double eta, err, density, kT, dt, srd_angle, wall_velocity;
    double bulk_slope; /* NaN where the file does not hold it (written before it was measured) */
    long long steps, cells_x, cells_y, srd_thermostat, grid_shift;
    char collision[16];
    char why[600]; /* "" when read */
} ref_values;

static const char *bool_text(int b) { return b ? "true" : "false"; }

/* The text of scene key section.name (its effective value). */
static void key_text(const mpc_scene *sc, const char *section, const char *name, char *buf, size_t len)
{
    scene_value(sc, scene_key_index(section, name), buf, len);
}

/* The scene text of the solvent alone: the keys that set its viscosity, walls at +-v. */
static char *solvent_text(const mpc_scene *sc, double v, long sample_every, const char *ckpt)
{
    char coll[16];
    key_text(sc, "solvent", "collision", coll, sizeof coll);
    size_t len = 2048 + strlen(ckpt);
    char *t = mpc_malloc(len);
    snprintf(t, len,
             "[box]\ncells_x = %d\ncells_y = %d\n"
             "[solvent]\ndensity = %.17g\ndt = %.17g\nkT = %.17g\ncollision = %s\nsrd_angle = %.17g\n"
             "srd_thermostat = %s\ngrid_shift = %s\ninitial_flow = steady\n"
             "[walls]\nenabled = true\nvelocity = %.17g\n"
             "[run]\nsteps = %ld\nsample_every = %ld\nseed = %ld\noutput = none\ncheckpoint = %s\n"
             "; run.steps is set for each leg (--set run.steps=N)\n",
             sc->cells_x, sc->cells_y, sc->density, sc->derived.dt, sc->kT, coll, sc->srd_angle,
             bool_text(sc->srd_thermostat), bool_text(sc->grid_shift), v, sample_every, sample_every,
             sc->seed, ckpt);
    return t;
}

/* Rank 0: why -o out may not be written ("" if it may): it must not be the scene, and an existing
 * file must be a reference (it is replaced only at the end, from out.tmp, so that a run that
 * fails or is refused leaves it as it was); tmp must be creatable (checked before the run, so
 * that hours are not lost to a typo). */
static void check_output(const char *out, const char *tmp, const char *scene, char *why, size_t len)
{
    struct stat so, ss;
    why[0] = '\0';
    if (!stat(out, &so)) {
        hid_t f = h5io_open_read(out); /* -1 for anything but a regular file */
        char *kind = NULL;
        int ours = f >= 0 && !h5io_read_attr_string(f, "kind", &kind) && !strcmp(kind, REFERENCE_KIND);
        free(kind);
        if (f >= 0)
            H5Fclose(f);
        if (!stat(scene, &ss) && ss.st_dev == so.st_dev && ss.st_ino == so.st_ino)
            snprintf(why, len, "-o %s is the scene file; give the reference another name, e.g. -o "
                               "ref.h5", out);
        else if (!ours)
            snprintf(why, len, "-o %s exists and is not a reference file of mpcves reference; it is "
                               "left as it is: choose another path", out);
        if (why[0])
            return;
    }
    hid_t f;
    H5E_BEGIN_TRY { f = H5Fcreate(tmp, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT); }
    H5E_END_TRY;
    if (f < 0) {
        snprintf(why, len, "-o %s cannot be created (%s cannot); check that its directory exists and "
                           "is writable", out, tmp);
        return;
    }
    H5Fclose(f);
    remove(tmp);
}

/* Rank 0: the step of a reference's checkpoint ckpt (a run stopped by a signal), -1 if there is
 * none, -2 if it holds a run of another solvent scene (leg: the one this run would continue). */
static long long checkpoint_step(const char *ckpt, const mpc_scene *leg)
{
    long long step = -1;
    hid_t f = h5io_open_read(ckpt);
    if (f < 0)
        return -1;
    char *theirs = NULL, *ours = mpc_malloc(65536);
    if (scene_fingerprint(leg, ours, 65536) || h5io_read_attr_string(f, "fingerprint", &theirs) ||
        strcmp(theirs, ours))
        step = -2;
    else if (h5io_read_attr_llong(f, "step", &step) || step < 0)
        step = -2;
    free(theirs);
    free(ours);
    H5Fclose(f);
    return step;
}

typedef struct {
    double eta, err, slope, slope_err, v, target, seconds, time;
    long steps;
    int legs, ranks;
} ref_result;

/* Rank 0: REF.h5, every value a typed attribute of the root group; -1 if it cannot be created (a
 * failed write is recorded by h5io). */
static int write_reference(const char *out, const mpc_scene *sc, const char *scene_path,
                           const char *text, const ref_result *r)
{
    hid_t f;
    H5E_BEGIN_TRY { f = H5Fcreate(out, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT); }
    H5E_END_TRY;
    if (f < 0)
        return -1;
    char coll[16];
    key_text(sc, "solvent", "collision", coll, sizeof coll);
    h5io_attr_string(f, "kind", REFERENCE_KIND);
    h5io_attr_string(f, "version", MPCVES_VERSION);
    h5io_attr_string(f, "scene", scene_path);
    h5io_attr_string(f, "solvent_scene", text);
    h5io_attr_double(f, "eta_out", r->eta);
    h5io_attr_double(f, "eta_out_error", r->err);
    h5io_attr_double(f, "bulk_slope", r->slope);
    h5io_attr_double(f, "bulk_slope_error", r->slope_err);
    h5io_attr_double(f, "target_error", r->target);
    h5io_attr_llong(f, "steps", r->steps);
    h5io_attr_double(f, "time", r->time);
    h5io_attr_double(f, "wall_velocity", r->v);
    h5io_attr_double(f, "mach", r->v / sqrt(2 * sc->kT));
    h5io_attr_double(f, "eta_formula", sc->derived.eta_formula);
    h5io_attr_double(f, "seconds", r->seconds);
    h5io_attr_int(f, "ranks", r->ranks);
    h5io_attr_double(f, "density", sc->density);
    h5io_attr_double(f, "kT", sc->kT);
    h5io_attr_double(f, "dt", sc->derived.dt);
    h5io_attr_int(f, "cells_x", sc->cells_x);
    h5io_attr_int(f, "cells_y", sc->cells_y);
    h5io_attr_string(f, "collision", coll);
    h5io_attr_double(f, "srd_angle", sc->srd_angle);
    h5io_attr_int(f, "srd_thermostat", sc->srd_thermostat);
    h5io_attr_int(f, "grid_shift", sc->grid_shift);
    H5IO_CHECK(f, H5Fclose(f));
    return 0;
}

/* The value of option opt, a number in [min, max] (whole with integer); example: a valid one. */
static double parse_option(const mpc_comm *comm, const char *opt, const char *s, double min,
                           double max, int integer, const char *example)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || *end || errno || !(v >= min && v <= max) || (integer && v != floor(v)))
        comm_fail_all(comm, "%s %s is not a %s in [%g, %g]; e.g. %s %s", opt, s,
                      integer ? "whole number" : "number", min, max, opt, example);
    return v;
}

/* The scene of a leg to total steps. */
static void leg_scene(const mpc_comm *comm, const char *text, long total, char *over, size_t len,
                      mpc_scene *leg)
{
    char err[MPC_SCENE_ERRLEN];
    snprintf(over, len, "run.steps=%ld", total);
    char *overs[1] = {over};
    if (scene_parse("reference", text, 1, overs, leg, err, sizeof err))
        comm_fail_all(comm, "the solvent-only scene of the reference is invalid: %s", err);
}

/* Collective: one leg, from the checkpoint if resume, to total steps; its record and the
 * statistics of its viscosity (*eta) and of its bulk slope over the nominal shear rate (*slope). */
static void run_leg(const mpc_comm *comm, const char *text, long total, int resume,
                    const char *ckpt, mpc_run_record *res, mpc_obs_stat *eta, mpc_obs_stat *slope)
{
    char over[64];
    mpc_scene leg;
    leg_scene(comm, text, total, over, sizeof over, &leg);
    char *overs[1] = {over};
    mpc_sim *sim = sim_create(comm, &leg, text, 1, overs, 0, resume ? ckpt : NULL);
    sim_run(sim, res);
    *eta = sim_stat(sim, OBS_VISCOSITY, 0);
    *slope = sim_stat(sim, OBS_PROFILE_SLOPE, 0);
    sim_destroy(&sim);
}

/* A reference measurement: its options, scene and plan of legs. */
typedef struct {
    const char *path, *out_opt;
    double target, v_opt;
    long cap_opt;
    int quiet, nover;
    char **over;
    mpc_scene sc;
    char out[600], ckpt[620], tmp[620], legfile[640];
    double v, eta0, t_gk, keep;
    long cap, every, total;
} ref_job;

/* The command line into j. */
static void reference_args(const mpc_comm *comm, int argc, char **argv, ref_job *j)
{
    j->target = REFERENCE_DEFAULT_TARGET;
    j->v_opt = NAN;
    j->over = mpc_calloc((size_t)argc + 1, sizeof *j->over);
    for (int i = 2; i < argc; i++) {
        const char *a = argv[i];
        int has = i + 1 < argc;
        if (!strcmp(a, "--set") || !strcmp(a, "-s")) {
            if (!has)
                comm_fail_all(comm, "--set needs an argument section.key=value, e.g. --set solvent.dt=0.1");
            j->over[j->nover++] = argv[++i];
        } else if (!strcmp(a, "-o") || !strcmp(a, "--target-error") || !strcmp(a, "--wall-velocity") ||
                   !strcmp(a, "--max-steps")) {
            if (!has)
                comm_fail_all(comm, "%s needs a value; `mpcves reference --help` shows the usage", a);
            const char *val = argv[++i];
            if (!strcmp(a, "-o"))
                j->out_opt = val;
            else if (!strcmp(a, "--target-error")) /* a relative error, as [sweep] reference_error */
                j->target = parse_option(comm, a, val, 1e-6, 0.5, 0, "0.003");
            else if (!strcmp(a, "--wall-velocity"))
                j->v_opt = parse_option(comm, a, val, 1e-9, 1e3, 0, "0.2");
            else
                j->cap_opt = (long)parse_option(comm, a, val, 160, REFERENCE_MAX_STEPS, 1, "1000000");
        } else if (!strcmp(a, "--quiet")) {
            j->quiet = 1;
        } else if (a[0] == '-' || j->path) {
            comm_fail_all(comm, "unexpected argument '%s'; `mpcves reference --help` shows the usage", a);
        } else {
            j->path = a;
        }
    }
    if (!j->path)
        comm_fail_all(comm, "no scene file given: mpcves reference SCENE.ini ... (`mpcves reference --help` "
                            "shows the usage)");
}

/* The wall velocity and the first leg: the Green-Kubo bound, at least REFERENCE_MIN_RELAXATIONS
 * relaxation times, both for the samples kept after run.discard. */
static void reference_plan(const mpc_comm *comm, ref_job *j)
{
    const mpc_scene *sc = &j->sc;
    /* the fastest wall: Ma = MPC_MAX_MACH, and at most MPC_MAX_WALL_STEP cells per step */
    double v_max = fmin(MPC_MAX_MACH * sqrt(2 * sc->kT), MPC_MAX_WALL_STEP / sc->derived.dt);
    j->v = isnan(j->v_opt) ? v_max : j->v_opt;
    if (j->v > v_max * (1 + 1e-12))
        comm_fail_all(comm, "--wall-velocity = %g exceeds what the limits allow at kT = %g, dt = %g: "
                            "%.6g (Ma <= %g and v_wall dt <= %g cell); give a smaller one or leave "
                            "it out", j->v, sc->kT, sc->derived.dt, v_max, MPC_MAX_MACH, MPC_MAX_WALL_STEP);
    double ly = sc->cells_y, gd = 2 * j->v / ly;
    j->eta0 = sc->derived.eta_formula;
    j->t_gk = 2 * sc->kT / (j->eta0 * sc->cells_x * ly * gd * gd * j->target * j->target);
    double t_relax = ly * ly * sc->density / (M_PI * M_PI * j->eta0);
    j->keep = 1 - sc->discard;
    double first = fmax(j->t_gk, REFERENCE_MIN_RELAXATIONS * t_relax) / j->keep / sc->derived.dt;
    if (!(first <= REFERENCE_MAX_STEPS / REFERENCE_CAP_FACTOR))
        comm_fail_all(comm, "--target-error %g at v_wall = %.4g needs a first leg of about %.3g steps, "
                            "beyond the limit of %.3g; give a larger target error or a faster wall",
                      j->target, j->v, first, REFERENCE_MAX_STEPS / REFERENCE_CAP_FACTOR);
    double updates = first * sc->density * sc->cells_x * sc->cells_y;
    if (!(updates <= REFERENCE_MAX_UPDATES))
        comm_fail_all(comm, "--target-error %g at v_wall = %.4g needs a first leg of about %.3g steps "
                            "(%.3g particle updates, some %.3g core-hours), beyond the limit of %.0e "
                            "updates; give a larger target error or a faster wall",
                      j->target, j->v, first, updates,
                      updates / REFERENCE_UPDATES_PER_CORE_SECOND / 3600, REFERENCE_MAX_UPDATES);
    j->cap = j->cap_opt ? j->cap_opt : REFERENCE_CAP_FACTOR * (long)ceil(first);
    first = fmin(first, (double)j->cap);
    j->every = (long)fmax(10, ceil(first / REFERENCE_SAMPLES));
    j->total = (long)ceil(first / j->every) * j->every;
    if (j->total > j->cap)
        j->total -= j->every;
    if (j->total < 16 * j->every)
        comm_fail_all(comm, "--max-steps = %ld is too short for a block error (%ld samples of %ld "
                            "steps); allow at least %d", j->cap, j->total / j->every, j->every, 16 * 10);
}

/* A run that a signal stopped continues from its checkpoint, at least to its step, in the leg it
 * was in (REF.ckpt.h5.leg), so that it ends as the run would have without the stop: plan gets the
 * leg and its steps; returns the checkpoint's step, or -1 for a new run. Collective. */
static long long reference_resume(const mpc_comm *comm, ref_job *j, const char *text, long plan[2])
{
    char over1[64];
    mpc_scene first_leg;
    leg_scene(comm, text, j->total, over1, sizeof over1, &first_leg);
    long long resumed = comm->rank == 0 ? checkpoint_step(j->ckpt, &first_leg) : -1;
    comm_bcast(comm, &resumed, sizeof resumed, 0);
    if (resumed == -2)
        comm_fail_all(comm, "%s holds a stopped reference run of other settings (another scene, "
                            "--set, --target-error or --wall-velocity); continue it with the options "
                            "it was started with, or remove it to start anew", j->ckpt);
    plan[0] = 1;
    plan[1] = j->total;
    if (comm->rank == 0 && resumed >= 0) {
        FILE *f = fopen(j->legfile, "r");
        long l, t;
        if (f && fscanf(f, "leg %ld steps %ld", &l, &t) == 2 && l >= 1 && t >= resumed && t <= j->cap) {
            plan[0] = l;
            plan[1] = t;
        } else if (resumed > j->total) {
            plan[1] = (long)fmin((double)j->cap, ceil((double)resumed / j->every) * j->every);
        }
        if (f)
            fclose(f);
    }
    comm_bcast(comm, plan, 2 * sizeof plan[0], 0);
    j->total = plan[1];
    return resumed;
}

/* The legs, each longer than the last until the target or the cap; r gets the result. Returns
 * REFERENCE_STOPPED when a signal stopped a leg, else 0. Collective. */
static int reference_legs(const mpc_comm *comm, ref_job *j, const char *text, const long plan[2],
                          long long resumed, ref_result *r)
{
    const mpc_scene *sc = &j->sc;
    mpc_run_record res;
    mpc_obs_stat st, slope;
    for (int leg = (int)plan[0];; leg++) {
        FILE *lf = comm->rank == 0 ? fopen(j->legfile, "w") : NULL;
        if (lf) {
            fprintf(lf, "leg %d steps %ld\n", leg, j->total);
            fclose(lf);
        }
        run_leg(comm, text, j->total, leg > plan[0] || resumed >= 0, j->ckpt, &res, &st, &slope);
        if (res.stopped) {
            if (comm->rank == 0)
                printf("reference: stopped by a signal at step %ld (leg %d); checkpoint %s; %s is "
                       "not written (an earlier one is kept); run the same command again to "
                       "continue\n", res.step, leg, j->ckpt, j->out);
            fflush(stdout);
            return REFERENCE_STOPPED;
        }
        r->seconds += res.seconds;
        r->legs = leg;
        double eta = st.mean, eta_err = obs_whole_error(st);
        double rel = eta_err / eta;
        int done = rel <= j->target, capped = !done && j->total >= j->cap;
        long next = j->total;
        if (!done && !capped) {
            next = (long)ceil(j->total * 1.1 * (rel / j->target) * (rel / j->target) / j->every) * j->every;
            if (next > j->cap)
                next = j->cap;
        }
        if (comm->rank == 0 && !j->quiet) {
            printf("  leg %d: %ld steps, eta = %.6g +- %.3g (%.3g %%), %.0f s", leg, j->total, eta,
                   eta_err, 100 * rel, res.seconds);
            if (next > j->total) {
                double per_step = res.seconds * sc->density * sc->cells_x * sc->cells_y / res.updates;
                printf("; extending to %ld steps (about %.0f s more)", next, per_step * (next - j->total));
            }
            printf("\n");
            fflush(stdout);
        }
        if (res.particles_start != res.particles_end || !(res.momentum_residual < 1e-8))
            comm_fail_all(comm, "reference run failed its self-check (particles %lld -> %lld, "
                                "momentum residual %.3g): a bug; report it with the scene",
                          res.particles_start, res.particles_end, res.momentum_residual);
        r->eta = eta;
        r->err = eta_err;
        r->slope = slope.mean;
        r->slope_err = obs_whole_error(slope);
        if (done || capped)
            return 0;
        j->total = next;
    }
}

/* The reference file, written by rank 0 through its .tmp, and the closing lines. A write that
 * fails (a full disk) stops every rank with one line and leaves an earlier REF.h5 as it was; the
 * last leg's checkpoint stays, so the same command writes the file without running again.
 * Collective. */
static void reference_finish(const mpc_comm *comm, const ref_job *j, const char *text,
                             const ref_result *r)
{
    int reached = r->err / r->eta <= j->target;
    int created = comm->rank != 0 || !write_reference(j->tmp, &j->sc, j->path, text, r);
    if (comm_any(comm, !created))
        comm_fail_all(comm, "cannot create %s (check that its directory still exists and is "
                            "writable); %s is left as it was and the measurement is kept in %s: "
                            "run the same command again to write it", j->tmp, j->out, j->ckpt);
    if (comm_any(comm, h5io_failed())) {
        if (comm->rank == 0)
            remove(j->tmp);
        ckpt_fault_exit(comm, NULL); /* names the file and the checkpoint that holds the legs */
    }
    int renamed = comm->rank != 0 || !h5io_replace(j->tmp, j->out), why = errno;
    if (comm_any(comm, !renamed))
        comm_fail_all(comm, "cannot rename %s to %s: %s; the measurement is kept in %s: run the "
                            "same command again to write it", j->tmp, j->out, strerror(why), j->ckpt);
    if (comm->rank != 0)
        return;
    remove(j->ckpt);
    remove(j->legfile);
    if (!reached)
        printf("reference: stopped at the cap of %ld steps (--max-steps) at %.3g %%, above the "
               "target %.3g %%; %s holds that error bar; for the target allow about %.3g steps\n",
               j->cap, 100 * r->err / r->eta, 100 * j->target, j->out,
               j->total * (r->err / r->eta / j->target) * (r->err / r->eta / j->target));
    printf("reference: eta_out = %.6g +- %.3g (%.3g %%; formula %.6g, %+.2f %%) at v_wall = %.4g "
           "after %ld steps = %.4g time units, %d leg%s, %.3g core-hours on %d rank%s; wrote %s\n",
           r->eta, r->err, 100 * r->err / r->eta, j->eta0, 100 * (r->eta / j->eta0 - 1), j->v,
           r->steps, r->time, r->legs, r->legs > 1 ? "s" : "", r->seconds * comm->size / 3600,
           comm->size, comm->size > 1 ? "s" : "", j->out);
    printf("reference: bulk slope / nominal shear rate = %.5f +- %.2g (the walls' slip; "
           "vesicle.bulk_slope of a run that reads this file)\n", r->slope, r->slope_err);
    fflush(stdout);
}

int reference_command(const mpc_comm *comm, int argc, char **argv, reference_read_fn read)
{
    /* first: a signal while the scene is read stops the first leg at once, with its checkpoint */
    signal(SIGUSR1, sim_request_stop);
    signal(SIGTERM, sim_request_stop);
    ref_job j = {0};
    reference_args(comm, argc, argv, &j);
    size_t len;
    char *scene_text = read(comm, j.path, &len);
    char err[MPC_SCENE_ERRLEN];
    if (scene_parse_text(j.path, scene_text, len, j.nover, j.over, &j.sc, err, sizeof err))
        comm_fail_all(comm, "%s", err);
    if (j.out_opt)
        snprintf(j.out, sizeof j.out, "%s", j.out_opt);
    else if (!strcmp(j.sc.output, "none"))
        comm_fail_all(comm, "%s: [run] output = none names no reference file; give one with -o REF.h5",
                      j.path);
    else
        h5io_sibling(j.sc.output, ".ref.h5", j.out, sizeof j.out);
    h5io_sibling(j.out, ".ckpt.h5", j.ckpt, sizeof j.ckpt);
    snprintf(j.tmp, sizeof j.tmp, "%s.tmp", j.out);
    snprintf(j.legfile, sizeof j.legfile, "%s.leg", j.ckpt);
    reference_plan(comm, &j);
    char why[1600];
    if (comm->rank == 0)
        check_output(j.out, j.tmp, j.path, why, sizeof why);
    comm_bcast(comm, why, sizeof why, 0);
    if (why[0])
        comm_fail_all(comm, "%s", why);
    char *text = solvent_text(&j.sc, j.v, j.every, j.ckpt);
    long plan[2];
    long long resumed = reference_resume(comm, &j, text, plan);
    const mpc_scene *sc = &j.sc;
    if (comm->rank == 0 && !j.quiet)
        printf("reference for %s: %d x %d cells, n = %g, kT = %g, dt = %.6g, collision %s; v_wall = "
               "%.6g (Ma %.3g); target %.3g %% (Green-Kubo bound: %.4g steps; first leg %ld, cap "
               "%ld)\n", j.path, sc->cells_x, sc->cells_y, sc->density, sc->kT, sc->derived.dt,
               sc->collision == MPC_AT_PLUS_A ? "at+a" : sc->collision == MPC_SRD ? "srd" : "at-a",
               j.v, j.v / sqrt(2 * sc->kT), 100 * j.target, j.t_gk / j.keep / sc->derived.dt, j.total, j.cap);
    if (comm->rank == 0 && !j.quiet && resumed >= 0)
        printf("  continuing from %s at step %lld\n", j.ckpt, resumed);
    fflush(stdout); /* a log being followed shows the start at once */
    ref_result r = {.v = j.v, .target = j.target, .ranks = comm->size};
    int rc = reference_legs(comm, &j, text, plan, resumed, &r);
    if (rc == 0) {
        r.steps = j.total;
        r.time = j.total * sc->derived.dt;
        reference_finish(comm, &j, text, &r);
        rc = r.err / r.eta <= j.target ? 0 : 3;
    }
    free(text);
    free(scene_text);
    free(j.over);
    return rc;
}

/* ---- reading a reference file for vesicle.eta_out ---- */

/* Rank 0: fills rv, or rv->why with the reason it cannot. */
static void read_reference(const char *file, ref_values *rv)
{
    hid_t f = h5io_open_read(file);
    if (f < 0) {
        snprintf(rv->why, sizeof rv->why, "it is neither auto, a number nor a readable HDF5 file (%s)",
                 errno == EIO      ? "not HDF5, or damaged"
                 : errno == EINVAL ? "not a regular file"
                                   : strerror(errno));
        return;
    }
    char *kind = NULL, *coll = NULL;
    const char *missing = NULL;
    struct {
        const char *name;
        double *d;
    } reals[] = {{"eta_out", &rv->eta},        {"eta_out_error", &rv->err}, {"density", &rv->density},
                 {"kT", &rv->kT},               {"dt", &rv->dt},             {"srd_angle", &rv->srd_angle},
                 {"wall_velocity", &rv->wall_velocity}};
    struct {
        const char *name;
        long long *i;
    } ints[] = {{"steps", &rv->steps},       {"cells_x", &rv->cells_x},
                {"cells_y", &rv->cells_y},   {"srd_thermostat", &rv->srd_thermostat},
                {"grid_shift", &rv->grid_shift}};
    if (h5io_read_attr_string(f, "kind", &kind) || strcmp(kind, REFERENCE_KIND))
        missing = "kind";
    for (size_t k = 0; !missing && k < sizeof reals / sizeof reals[0]; k++)
        if (h5io_read_attr_double(f, reals[k].name, reals[k].d))
            missing = reals[k].name;
    for (size_t k = 0; !missing && k < sizeof ints / sizeof ints[0]; k++)
        if (h5io_read_attr_llong(f, ints[k].name, ints[k].i))
            missing = ints[k].name;
    if (!missing && h5io_read_attr_string(f, "collision", &coll))
        missing = "collision";
    /* the bulk slope is optional (a file written before it was measured); one that is there must
     * be a slope, the key's range */
    double slope = NAN;
    int slope_rc = missing ? H5IO_MISSING : h5io_read_attr_double(f, "bulk_slope", &slope);
    rv->bulk_slope = slope_rc == 0 ? slope : NAN;
    int bad_slope = slope_rc == H5IO_READ ||
                    (slope_rc == 0 && !(slope >= MPC_BULK_SLOPE_MIN && slope <= MPC_BULK_SLOPE_MAX));
    if (missing)
        snprintf(rv->why, sizeof rv->why, "it is not a reference file of `mpcves reference` (no "
                                          "attribute '%s' = ...)", missing);
    else
        snprintf(rv->collision, sizeof rv->collision, "%s", coll);
    if (!missing && bad_slope)
        snprintf(rv->why, sizeof rv->why, "its bulk_slope = %g is not a bulk slope (a number in "
                                          "[%g, %g]); measure it again with `mpcves reference`",
                 slope, MPC_BULK_SLOPE_MIN, MPC_BULK_SLOPE_MAX);
    else if (!missing && !(isfinite(rv->eta) && rv->eta > 0 && isfinite(rv->err) && rv->err >= 0 &&
                      rv->err < rv->eta))
        snprintf(rv->why, sizeof rv->why, "its eta_out = %g +- %g is not a measured viscosity (a "
                                          "finite value above 0, its error finite and smaller)",
                 rv->eta, rv->err);
    free(kind);
    free(coll);
    H5Fclose(f);
}

static int differ(double a, double b) { return !(fabs(a - b) <= 1e-12 * fmax(fabs(a), fabs(b))); }

int reference_resolve(const mpc_comm *comm, const char *path, const char *text, int noverrides,
                      char *const *overrides, mpc_scene *sc, char *why, size_t len)
{
    ref_values rv;
    memset(&rv, 0, sizeof rv);
    char file[sizeof sc->eta_out_file];
    snprintf(file, sizeof file, "%s", sc->eta_out_file);
    if (comm->rank == 0)
        read_reference(file, &rv);
    comm_bcast(comm, &rv, sizeof rv, 0);
    if (rv.why[0]) {
        snprintf(why, len, "%s: [vesicle] eta_out = %s: %s; give auto, a number, or a file that "
                           "`mpcves reference %s -o REF.h5` wrote", path, file, rv.why, path);
        return -1;
    }
    /* the keys that set the solvent's viscosity, the scene's effective values against the file's */
    char coll[16], what[160] = "";
    key_text(sc, "solvent", "collision", coll, sizeof coll);
    int srd = sc->collision == MPC_SRD;
    if (rv.cells_x != sc->cells_x)
        snprintf(what, sizeof what, "box.cells_x = %lld, the scene has %d", rv.cells_x, sc->cells_x);
    else if (rv.cells_y != sc->cells_y)
        snprintf(what, sizeof what, "box.cells_y = %lld, the scene has %d", rv.cells_y, sc->cells_y);
    else if (differ(rv.density, sc->density))
        snprintf(what, sizeof what, "solvent.density = %.10g, the scene has %.10g", rv.density,
                 sc->density);
    else if (differ(rv.kT, sc->kT))
        snprintf(what, sizeof what, "solvent.kT = %.10g, the scene has %.10g", rv.kT, sc->kT);
    else if (differ(rv.dt, sc->derived.dt))
        snprintf(what, sizeof what, "solvent.dt = %.10g, the scene runs dt = %.10g", rv.dt, sc->derived.dt);
    else if (strcmp(rv.collision, coll))
        snprintf(what, sizeof what, "solvent.collision = %s, the scene has %s", rv.collision, coll);
    else if (srd && differ(rv.srd_angle, sc->srd_angle))
        snprintf(what, sizeof what, "solvent.srd_angle = %.10g, the scene has %.10g", rv.srd_angle,
                 sc->srd_angle);
    else if (srd && rv.srd_thermostat != sc->srd_thermostat)
        snprintf(what, sizeof what, "solvent.srd_thermostat = %s, the scene has %s",
                 bool_text((int)rv.srd_thermostat), bool_text(sc->srd_thermostat));
    else if (rv.grid_shift != sc->grid_shift)
        snprintf(what, sizeof what, "solvent.grid_shift = %s, the scene has %s",
                 bool_text((int)rv.grid_shift), bool_text(sc->grid_shift));
    if (what[0]) {
        snprintf(why, len, "%s: [vesicle] eta_out = %s was measured with %s; measure the scene's "
                           "own with: mpcves reference %s -o REF.h5", path, file, what, path);
        return -1;
    }
    /* a measured viscosity is within a few per cent of the formula's (docs/reference.md) */
    double ratio = rv.eta / sc->derived.eta_formula;
    if (!(ratio > 0.5 && ratio < 2)) {
        snprintf(why, len, "%s: [vesicle] eta_out = %s holds eta_out = %g, %.3g times the formula's "
                           "%.6g for this solvent (a measurement is within a few per cent of it); "
                           "measure it again with: mpcves reference %s -o REF.h5", path, file, rv.eta,
                 ratio, sc->derived.eta_formula, path);
        return -1;
    }
    mpc_eta_reference ref = {rv.eta, rv.err, rv.bulk_slope};
    char err[MPC_SCENE_ERRLEN];
    if (scene_parse_reference(path, text, strlen(text), noverrides, overrides, &ref, sc, err,
                              sizeof err)) {
        snprintf(why, len, "%s (with eta_out = %.6g from %s)", err, rv.eta, file);
        return -1;
    }
    return 0;
}

void reference_apply(const mpc_comm *comm, const char *path, const char *text, int noverrides,
                     char *const *overrides, mpc_scene *sc)
{
    char why[2 * MPC_SCENE_ERRLEN];
    if (reference_resolve(comm, path, text, noverrides, overrides, sc, why, sizeof why))
        comm_fail_all(comm, "%s", why);
}
