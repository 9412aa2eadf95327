/* main.c — the mpcves command line.
 *
 *   mpcves run SCENE.ini [--set section.key=value]... [-o OUT.h5]
 *   mpcves reference SCENE.ini [...]  measure the scene's eta_out (reference.c)
 *   mpcves keys        print every scene key with default, range, unit and meaning
 *   mpcves observables print every observable of the registry (name, path, shape, unit, ...)
 *   mpcves plan SCENE  predicted cost and error bars (plan.c); mpcves bench: its calibration
 *   mpcves sweep SWEEP, mpcves ensemble SWEEP|DIR   sweeps and their ensembles (sweep.c, ensemble.c)
 *
 * Rank 0 reads the scene file and broadcasts its text; every rank parses the same text, so a bad
 * scene stops every rank with the same verdict (printed once).
 */
#include <errno.h>
#include <fcntl.h>
#include <hdf5.h>
#include <mpi.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "checkpoint.h"
#include "comm.h"
#include "error.h"
#include "h5io.h"
#include "observables.h"
#include "plan.h"
#include "reference.h"
#include "scene.h"
#include "sim.h"
#include "sweep.h"

/* Each command's usage, what it does and where it is documented: `mpcves --help` prints every
 * usage, `mpcves COMMAND --help` one command's entry; a wrong argument gets one line that points
 * to them. */
typedef struct {
    const char *name, *usage, *what, *doc;
} command_help;

static const command_help HELP[] = {
    {"run",
     "mpcves run SCENE.ini [--set section.key=value]... [-o OUT.h5] [--restart CKPT.h5] [--quiet]",
     "runs a scene (any number of ranks); -o none writes no output", "docs/keys.md, docs/output.md"},
    {"plan",
     "mpcves plan SCENE.ini [--set ...]... [--ranks N] [--target observable:error]...\n"
     "                             [--calibration FILE]",
     "predicted cost and error bars of a run, without running it", "docs/plan.md"},
    {"bench", "mpcves bench [--calibration FILE]",
     "measures this machine for plan (about 30 s) and writes the calibration", "docs/plan.md"},
    {"reference",
     "mpcves reference SCENE.ini [--set section.key=value]... [-o REF.h5] [--target-error E]\n"
     "                        [--wall-velocity V] [--max-steps N] [--quiet]",
     "measures the solvent's viscosity eta_out for a scene's vesicle runs", "docs/reference.md"},
    {"sweep", "mpcves sweep SWEEP [-o DIR]",
     "writes a directory of points, references and job scripts (nothing runs)", "docs/sweeps.md"},
    {"ensemble", "mpirun -n N mpcves ensemble SWEEP|DIR --ranks-per-member K [-o DIR]",
     "runs the points of a sweep on N/K members of K ranks", "docs/sweeps.md"},
    {"keys", "mpcves keys", "lists every scene key", "docs/keys.md"},
    {"observables", "mpcves observables", "lists every observable the output can hold",
     "docs/output.md"},
};
#define NCOMMANDS (sizeof HELP / sizeof HELP[0])

/* Every usage line, as `mpcves --help` and the errors print it. */
static const char *usage_text(void)
{
    static char text[4096];
    if (text[0])
        return text;
    size_t len = 0;
    for (size_t k = 0; k < NCOMMANDS && len < sizeof text; k++)
        len += (size_t)snprintf(text + len, sizeof text - len, "%s %s\n         %s\n",
                                k ? "      " : "usage:", HELP[k].usage, HELP[k].what);
    if (len < sizeof text)
        snprintf(text + len, sizeof text - len,
                 "       mpcves --version\n       mpcves COMMAND --help   (one command's usage)\n");
    return text;
}

/* `mpcves COMMAND --help` (or -h anywhere after the command, but not as an option's value, as in
 * `-o -h`): that command's entry. */
static int wants_help(int argc, char **argv)
{
    static const char *const with_value[] = {"--set", "-s", "-o", "--restart", "--ranks", "--target",
                                             "--calibration", "--target-error", "--wall-velocity",
                                             "--max-steps", "--ranks-per-member"};
    for (int i = 2; i < argc; i++) {
        int value = 0;
        for (size_t k = 0; k < sizeof with_value / sizeof with_value[0]; k++)
            value |= !strcmp(argv[i - 1], with_value[k]);
        if (!value && (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")))
            return 1;
    }
    return 0;
}

static void print_command_help(const char *name)
{
    for (size_t k = 0; k < NCOMMANDS; k++)
        if (!strcmp(HELP[k].name, name))
            printf("usage: %s\n  %s\n  more: %s\n", HELP[k].usage, HELP[k].what, HELP[k].doc);
}

/* A scene is a page of keys (the largest shipped one is under 2 KB); anything far bigger is not
 * a scene, and refusing it here keeps a wrong path (a log, a data file) from being broadcast. */
#define MAIN_MAX_SCENE_BYTES (1L << 20)

/* Collective: rank 0 reads path, a regular file of at most MAIN_MAX_SCENE_BYTES; every rank gets the
 * text (NUL-terminated; it may hold NUL bytes, which the parser names) and its length, or every
 * rank stops. */
static char *read_scene(const mpc_comm *comm, const char *path, size_t *length)
{
    int rank = comm->rank;
    long len = -1;
    char *text = NULL;
    char why[256] = "";
    if (rank == 0) {
        /* O_NONBLOCK: opening a FIFO must not wait for a writer before fstat can refuse it */
        int fd = open(path, O_RDONLY | O_NONBLOCK);
        struct stat st;
        if (fd < 0 || fstat(fd, &st) != 0) {
            snprintf(why, sizeof why, "%s", strerror(errno));
        } else if (!S_ISREG(st.st_mode)) {
            snprintf(why, sizeof why, "not a regular file (%s)",
                     S_ISDIR(st.st_mode) ? "a directory" : "a device, pipe or socket");
        } else if (st.st_size > MAIN_MAX_SCENE_BYTES) {
            snprintf(why, sizeof why, "%lld bytes, more than a scene's limit of %ld",
                     (long long)st.st_size, MAIN_MAX_SCENE_BYTES);
        } else {
            len = (long)st.st_size;
            text = mpc_malloc((size_t)len + 1);
            long got = 0;
            for (ssize_t r = 1; got < len && r > 0; got += r > 0 ? r : 0)
                r = read(fd, text + got, (size_t)(len - got));
            if (got != len) {
                snprintf(why, sizeof why, "read error after %ld of %ld bytes: %s", got, len,
                         strerror(errno));
                len = -1;
            } else {
                text[len] = '\0';
            }
        }
        if (fd >= 0)
            close(fd);
    }
    comm_bcast(comm, &len, sizeof len, 0);
    if (len < 0)
        comm_fail_all(comm, "cannot read scene file %s: %s; give the path of an .ini scene (see input/)",
                     path, why);
    if (rank)
        text = mpc_malloc((size_t)len + 1);
    comm_bcast(comm, text, (size_t)len + 1, 0);
    *length = (size_t)len;
    return text;
}

/* The command line after the command: the scene and the flags a command allows. */
typedef struct {
    const char *path, *restart, *calibration;
    const char *calibration_named_by; /* "--calibration" or "MPCVES_CALIBRATION"; NULL: the default name */
    int verbose, nover, ranks, ntargets;
    char **over, **targets;
    char *output_override;
} options;

enum { OPT_RUN = 1, OPT_PLAN = 2, OPT_BENCH = 4 };

static void parse_options(const mpc_comm *comm, int argc, char **argv, int command, options *o)
{
    memset(o, 0, sizeof *o);
    o->verbose = 2;
    o->ranks = comm->size;
    o->calibration = "mpcves-calibration.ini";
    if (getenv("MPCVES_CALIBRATION") && *getenv("MPCVES_CALIBRATION")) { /* empty: unset */
        o->calibration = getenv("MPCVES_CALIBRATION");
        o->calibration_named_by = "MPCVES_CALIBRATION";
    }
    o->over = mpc_calloc((size_t)argc + 1, sizeof *o->over);
    o->targets = mpc_calloc((size_t)argc + 1, sizeof *o->targets);
    for (int i = 2; i < argc; i++) {
        const char *a = argv[i];
        int has_value = i + 1 < argc;
        if ((!strcmp(a, "--set") || !strcmp(a, "-s")) && command != OPT_BENCH) {
            if (!has_value)
                comm_fail_all(comm, "--set needs an argument section.key=value, e.g. --set solvent.dt=0.1");
            o->over[o->nover++] = argv[++i];
        } else if (!strcmp(a, "-o") && command == OPT_RUN) {
            if (!has_value)
                comm_fail_all(comm, "-o needs an output path, e.g. -o run.h5");
            if (o->output_override)
                comm_fail_all(comm, "-o is given twice (%s and %s); give one output", o->output_override + 11,
                              argv[i + 1]);
            size_t n = strlen(argv[i + 1]) + 16;
            o->output_override = mpc_malloc(n);
            snprintf(o->output_override, n, "run.output=%s", argv[++i]);
        } else if (!strcmp(a, "--restart") && command == OPT_RUN) {
            if (!has_value)
                comm_fail_all(comm, "--restart needs a checkpoint file, e.g. --restart run.ckpt.h5");
            o->restart = argv[++i];
        } else if (!strcmp(a, "--quiet") && command == OPT_RUN) {
            o->verbose = 1;
        } else if (!strcmp(a, "--ranks") && command == OPT_PLAN) {
            char *end;
            long n = has_value ? strtol(argv[i + 1], &end, 10) : 0;
            if (!has_value || *end || n < 1 || n > 1 << 20)
                comm_fail_all(comm, "--ranks needs a number of ranks, e.g. --ranks 8");
            o->ranks = (int)n;
            i++;
        } else if (!strcmp(a, "--target") && command == OPT_PLAN) {
            if (!has_value || !strchr(argv[i + 1], ':'))
                comm_fail_all(comm, "--target needs observable:error, e.g. --target inclination:0.01");
            o->targets[o->ntargets++] = argv[++i];
        } else if (!strcmp(a, "--calibration") && command != OPT_RUN) {
            if (!has_value)
                comm_fail_all(comm, "--calibration needs a file, e.g. --calibration calib.ini");
            o->calibration = argv[++i];
            o->calibration_named_by = "--calibration";
        } else if (a[0] == '-' || o->path || command == OPT_BENCH) {
            comm_fail_all(comm, "unexpected argument '%s'; `mpcves %s --help` shows the usage", a, argv[1]);
        } else {
            o->path = a;
        }
    }
    if (!o->path && command != OPT_BENCH)
        comm_fail_all(comm, "no scene file given: mpcves %s SCENE.ini ... (`mpcves %s --help` shows the usage)",
                      argv[1], argv[1]);
    if (o->output_override)
        o->over[o->nover++] = o->output_override;
}

static void free_options(options *o)
{
    free(o->output_override);
    free(o->over);
    free(o->targets);
}

/* Collective: reads and parses the scene of o, or stops every rank with its message. */
static char *load_scene(const mpc_comm *comm, const options *o, mpc_scene *sc)
{
    size_t len;
    char *text = read_scene(comm, o->path, &len);
    char err[MPC_SCENE_ERRLEN];
    if (scene_parse_text(o->path, text, len, o->nover, o->over, sc, err, sizeof err))
        comm_fail_all(comm, "%s", err);
    if (sc->eta_out_file[0]) /* vesicle.eta_out = REF.h5 */
        reference_apply(comm, o->path, text, o->nover, o->over, sc);
    return text;
}

static int cmd_run(const mpc_comm *comm, int argc, char **argv)
{
    /* SIGUSR1 / SIGTERM (SLURM: --signal=USR1@120, or scancel): finish the step, checkpoint, exit 0.
     * Set first: a signal while the scene and its reference are read stops the run at its first
     * check, with a checkpoint, instead of killing the ranks. */
    signal(SIGUSR1, sim_request_stop);
    signal(SIGTERM, sim_request_stop);
    options o;
    parse_options(comm, argc, argv, OPT_RUN, &o);
    mpc_scene sc;
    char *text = load_scene(comm, &o, &sc);
    mpc_sim *sim = sim_create(comm, &sc, text, o.nover, o.over, o.verbose, o.restart);
    mpc_run_record res;
    sim_run(sim, &res);
    sim_destroy(&sim);
    if (comm_any(comm, h5io_failed())) /* the output's last flush or close */
        ckpt_fault_exit(comm, NULL);
    free(text);
    free_options(&o);
    return res.particles_start == res.particles_end && res.momentum_residual < 1e-8 ? 0 : 2;
}

static int cmd_plan(const mpc_comm *comm, int argc, char **argv)
{
    options o;
    parse_options(comm, argc, argv, OPT_PLAN, &o);
    mpc_scene sc;
    char *text = load_scene(comm, &o, &sc);
    int rc = plan_print(comm, &sc, o.ranks, o.ntargets, o.targets, o.calibration,
                        o.calibration_named_by);
    comm_bcast(comm, &rc, sizeof rc, 0);
    free(text);
    free_options(&o);
    return rc;
}

static int cmd_bench(const mpc_comm *comm, int argc, char **argv)
{
    options o;
    parse_options(comm, argc, argv, OPT_BENCH, &o);
    int rc = plan_bench(comm, o.calibration);
    comm_bcast(comm, &rc, sizeof rc, 0);
    free_options(&o);
    return rc;
}

int main(int argc, char **argv)
{
    MPI_Init(&argc, &argv);
    /* HDF5's own error stack printing off: h5io and checkpoint.c word every failure in one line */
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    mpc_comm world = comm_world();
    int rank = world.rank, rc = 0;
    int known = 0;
    for (size_t k = 0; argc >= 2 && k < NCOMMANDS; k++)
        known |= !strcmp(argv[1], HELP[k].name);
    if (known && wants_help(argc, argv)) {
        if (rank == 0)
            print_command_help(argv[1]);
    } else if (argc >= 2 && !strcmp(argv[1], "run")) {
        rc = cmd_run(&world, argc, argv);
    } else if (argc >= 2 && !strcmp(argv[1], "plan")) {
        rc = cmd_plan(&world, argc, argv);
    } else if (argc >= 2 && !strcmp(argv[1], "bench")) {
        rc = cmd_bench(&world, argc, argv);
    } else if (argc >= 2 && !strcmp(argv[1], "reference")) {
        rc = reference_command(&world, argc, argv, read_scene);
    } else if (argc >= 2 && !strcmp(argv[1], "sweep")) {
        rc = sweep_command(&world, argc, argv);
    } else if (argc >= 2 && !strcmp(argv[1], "ensemble")) {
        rc = ensemble_command(&world, argc, argv);
    } else if (argc > 2 && (!strcmp(argv[1], "keys") || !strcmp(argv[1], "observables") ||
                            !strcmp(argv[1], "--version"))) {
        comm_fail_all(&world, "unexpected argument '%s': `mpcves %s` takes none", argv[2], argv[1]);
    } else if (argc >= 2 && !strcmp(argv[1], "keys")) {
        if (rank == 0)
            scene_print_keys(stdout);
    } else if (argc >= 2 && !strcmp(argv[1], "observables")) {
        if (rank == 0)
            obs_print_table(stdout);
    } else if (argc >= 2 && !strcmp(argv[1], "--version")) {
        if (rank == 0)
            printf("mpcves %s\n", MPCVES_VERSION);
    } else if (argc >= 2 && (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h"))) {
        if (rank == 0)
            fputs(usage_text(), stdout);
    } else {
        if (argc >= 2)
            comm_fail_all(&world, "unknown command '%s'; the commands are run, plan, bench, reference, "
                                  "sweep, ensemble, keys and observables (`mpcves --help`)", argv[1]);
        comm_fail_all(&world, "no command given: mpcves COMMAND ..., COMMAND one of run, plan, bench, "
                              "reference, sweep, ensemble, keys and observables (`mpcves --help`)");
    }
    MPI_Finalize();
    return rc;
}
