/* control.c — run control: signals, the wall-clock limit, and when checkpoints are written and
 * read. SIGUSR1 / SIGTERM (SLURM: --signal=USR1@120, or scancel) finish the step, write a
 * checkpoint and exit 0; run.max_hours does the same before the job's time is up.
 *
 * Why it is over 400 lines: it holds everything that decides whether a run may start and when it
 * stops (the files' pre-flight checks and locks, signals, limits, targets, faults, checkpoint
 * cadence); the pre-flight checks could move to a file of their own.
 */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "error.h"
#include "h5io.h"
#include "rng.h"
#include "sim_internal.h"

static volatile sig_atomic_t stop_signal = 0;

void sim_request_stop(int signal_number) { stop_signal = signal_number; }

static void control_free_reserve(void);

/* After an HDF5 write failed on some rank: every rank stops with one line (ckpt_fault_exit). */
static void control_fault_stop(mpc_sim *s) __attribute__((noreturn));
static void control_fault_stop(mpc_sim *s)
{
    /* the reserve freed, then the output and the fields file closed: what they hold up to the
     * failure stays readable */
    if (s->rank == 0)
        control_free_reserve();
    comm_barrier(&s->comm);
    if (s->rank == 0 && s->have_output)
        h5md_close(&s->out);
    if (s->have_fields)
        fields_close(&s->fields);
    ckpt_fault_exit(&s->comm, s->rank == 0 ? control_release_locks : NULL);
}

/* why: the signal, CONTROL_TIME_LIMIT or CONTROL_TARGETS_MET. The limit keeps a margin of 5 % (at
 * most a minute) for the checkpoint. */
int control_must_stop(mpc_sim *s, int *why)
{
    int flags[4] = {stop_signal, 0, 0, h5io_failed()};
    double limit = s->sc.max_hours * 3600.0;
    if (limit > 0 && s->rank == 0) {
        double margin = fmin(60.0, 0.05 * limit);
        flags[1] = comm_time() - s->wall_start > limit - margin;
    }
    /* the targets' errors change only with a new sample: checked once per sample */
    long sampled = s->step - s->step % s->sc.sample_every;
    int targets = s->rank == 0 && s->obs.ntargets && s->step >= s->sc.min_steps;
    if (targets && sampled != s->targets_checked_at) {
        s->targets_met = obs_targets_met(&s->obs, s->target_line, sizeof s->target_line);
        s->targets_checked_at = sampled;
    }
    flags[2] = targets && s->targets_met;
    comm_max_int(&s->comm, flags, 4);
    if (flags[3])
        control_fault_stop(s);
    *why = flags[0] ? flags[0] : flags[1] ? CONTROL_TIME_LIMIT : CONTROL_TARGETS_MET;
    return flags[0] || flags[1] || flags[2];
}

/* w as one shell word: as it is when it is plain, else in single quotes (a ' as '\''). */
static void print_word(const char *w)
{
    static const char plain[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_./=:,+-";
    if (*w && strspn(w, plain) == strlen(w)) {
        fputs(w, stdout);
        return;
    }
    putchar('\'');
    for (; *w; w++) {
        if (*w == '\'')
            fputs("'\\''", stdout);
        else
            putchar(*w);
    }
    putchar('\'');
}

void control_report_stop(const mpc_sim *s, int why)
{
    const mpc_scene *sc = &s->sc;
    const char *cause =
        why == SIGTERM ? "SIGTERM" : why == SIGUSR1 ? "SIGUSR1" : why > 0 ? "signal" : "run.max_hours";
    int saved = strcmp(sc->checkpoint, "none") != 0;
    if (why == CONTROL_TARGETS_MET) {
        printf("target errors reached at step %ld of %ld (%s); %s%s\n", s->step, sc->steps,
               s->target_line, saved ? "checkpoint " : "no checkpoint (run.checkpoint = none)",
               saved ? sc->checkpoint : "");
        return;
    }
    if (!saved) {
        printf("stopped at step %ld of %ld (%s); nothing saved (run.checkpoint = none): it cannot be "
               "continued\n", s->step, sc->steps, cause);
        return;
    }
    printf("stopped at step %ld of %ld (%s); checkpoint %s; continue with: mpcves run ", s->step,
           sc->steps, cause, sc->checkpoint);
    print_word(sc->path);
    for (int k = 0; k < s->noverrides; k++) { /* the same overrides (-o is run.output=...) */
        printf(" --set ");
        print_word(s->overrides[k]);
    }
    printf(" --restart ");
    print_word(sc->checkpoint);
    printf("\n");
}

/* The flow-field window: each rank its own, padded to the widest slab (with the window count). */
static void fields_save(mpc_sim *s, mpc_ckpt *ck)
{
    int mine = fields_acc_len(&s->fields), widest = mine;
    comm_max_int(&s->comm, &widest, 1);
    double *fa = mpc_calloc((size_t)widest + 1, sizeof *fa);
    memcpy(fa, s->fields.acc, (size_t)mine * sizeof *fa);
    fa[widest] = (double)s->fields.windows;
    ckpt_section(ck, "fields");
    ckpt_put_rows(ck, "window", CKPT_DOUBLE, (size_t)widest + 1, fa);
    free(fa);
}

/* The fields file continues at the checkpoint's slice; its window is restored on the same ranks
 * and restarted otherwise. */
static void fields_load(mpc_sim *s, mpc_ckpt *ck)
{
    fields_open(&s->fields, &s->comm, &s->sc, &s->dom, s->fields_file,
                ckpt_step(ck) / s->sc.fields_every);
    if (!ckpt_same_ranks(ck))
        return;
    int mine = fields_acc_len(&s->fields), widest = mine;
    comm_max_int(&s->comm, &widest, 1);
    double *fa = mpc_malloc(((size_t)widest + 1) * sizeof *fa);
    ckpt_section(ck, "fields");
    ckpt_get_row(ck, "window", CKPT_DOUBLE, s->rank, (size_t)widest + 1, fa);
    memcpy(s->fields.acc, fa, (size_t)mine * sizeof *fa);
    s->fields.windows = (long)fa[widest];
    free(fa);
}

void control_checkpoint(mpc_sim *s, long goal)
{
    if (!strcmp(s->sc.checkpoint, "none"))
        return;
    timer_start(&s->timers, TIMER_CHECKPOINT);
    if (s->rank == 0 && s->have_output)
        h5md_flush(&s->out);
    mpc_ckpt *ck = ckpt_create(&s->comm, s->sc.checkpoint, &s->sc, s->step, goal, rng_generator_name(),
                               s->run_id);
    state_save(s, ck);
    sample_save(s, ck);
    if (s->have_fields)
        fields_save(s, ck);
    if (ckpt_commit(&ck))
        control_fault_stop(s);
    timer_stop(&s->timers, TIMER_CHECKPOINT);
}

/* A restart appends to the output of the run that wrote the checkpoint, never to another's: the
 * output must be there, open, and carry the checkpoint's run id. */
static void control_check_output_run(mpc_sim *s, const char *ckpt)
{
    const mpc_scene *sc = &s->sc;
    char msg[1600] = "";
    if (s->rank == 0 && strcmp(sc->output, "none")) {
        hid_t f = h5io_open_read(sc->output);
        if (f < 0)
            snprintf(msg, sizeof msg, "%s: [run] output = %s cannot be reopened to continue: %s; a "
                                      "restart appends to the output of the run that wrote the "
                                      "checkpoint (-o PATH)", sc->path, sc->output,
                     errno == ENOENT ? "it is missing"
                     : errno == EIO  ? "HDF5 cannot open it (damaged or truncated)"
                                     : "it is not a regular file");
        if (f >= 0) {
            char *theirs = NULL;
            hid_t g;
            H5E_BEGIN_TRY { g = H5Gopen2(f, "parameters", H5P_DEFAULT); }
            H5E_END_TRY;
            if (g < 0 || h5io_read_attr_string(g, "run_id", &theirs) || strcmp(theirs, s->run_id))
                snprintf(msg, sizeof msg,
                         "%s: -o points at another run's output: %s carries run id %s, the "
                         "checkpoint %s run id %s; restart with the output of the run that wrote "
                         "the checkpoint (-o PATH)",
                         sc->path, sc->output, theirs ? theirs : "(none)", ckpt, s->run_id);
            free(theirs);
            if (g >= 0)
                H5Gclose(g);
            H5Fclose(f);
        }
    }
    int bad = msg[0] != '\0';
    comm_bcast(&s->comm, &bad, sizeof bad, 0);
    if (bad)
        comm_fail_all(&s->comm, "%s", msg);
}

void control_restart(mpc_sim *s, const char *path)
{
    mpc_ckpt *ck = ckpt_open(&s->comm, path, &s->sc, rng_generator_name());
    snprintf(s->run_id, sizeof s->run_id, "%s", ckpt_run_id(ck));
    control_check_output_run(s, path);
    state_load(s, ck);
    sample_load(s, ck);
    if (s->have_fields)
        fields_load(s, ck);
    if (s->rank == 0 && s->verbose)
        printf("restarted from %s at step %ld%s\n", path, ckpt_step(ck),
               ckpt_same_ranks(ck)
                   ? " (same ranks: the run continues bitwise)"
                   : "; written on another number of ranks: particles redistributed and random "
                     "streams reseeded, so the continuation is statistically, not bitwise, the same");
    ckpt_close(&ck);
}

/* ---- before step 1: the files of a run ---- */

/* A path with what identifies its file: dev and inode when it exists, and its canonical name (the
 * real path of its directory and its own name) either way, so that "out.h5", "./out.h5" and a
 * hard or symbolic link to it are all the same file. */
typedef struct {
    const char *key;
    char path[1024];
    char canon[PATH_MAX + 1100];
    int exists, dir_ok;
    dev_t dev;
    ino_t ino;
} control_file;

static void control_identify(control_file *f, const char *key, const char *path)
{
    f->key = key;
    snprintf(f->path, sizeof f->path, "%s", path);
    struct stat st;
    f->exists = stat(path, &st) == 0;
    if (f->exists) {
        f->dev = st.st_dev;
        f->ino = st.st_ino;
    }
    char dir[1024], real[PATH_MAX];
    h5io_directory(path, dir, sizeof dir);
    const char *base = h5io_base_name(path);
    f->dir_ok = realpath(dir, real) != NULL;
    if (f->exists && realpath(path, f->canon))
        return;
    if (f->dir_ok)
        snprintf(f->canon, sizeof f->canon, "%s/%s", strcmp(real, "/") ? real : "", base);
    else
        snprintf(f->canon, sizeof f->canon, "%s", path);
}

static int control_same_file(const control_file *a, const control_file *b)
{
    if (a->exists && b->exists && a->dev == b->dev && a->ino == b->ino)
        return 1;
    return strcmp(a->canon, b->canon) == 0;
}

/* Creates and removes a file next to path: its directory exists and takes new files. */
static int control_probe_directory(const char *path, char *why, size_t len)
{
    char probe[1100];
    snprintf(probe, sizeof probe, "%s.probe-%ld", path, (long)getpid());
    int fd = open(probe, O_WRONLY | O_CREAT | O_EXCL, 0600);
    if (fd < 0) {
        snprintf(why, len, "%s", strerror(errno));
        return -1;
    }
    close(fd);
    unlink(probe);
    return 0;
}

/* Locks held by this process for its run (rank 0): PATH.lock of the output and of the checkpoint,
 * flock'ed for the whole run and removed at its end (also at an exit through comm_fail_all). */
#define CONTROL_MAX_LOCKS 2
static struct {
    char path[1100];
    int fd;
} control_locks[CONTROL_MAX_LOCKS];
static int control_nlocks = 0;

/* A reserve of disk space next to the output (rank 0): OUTPUT.reserve, removed when a write fails
 * so that the output's and the fields file's last flush and close find room (HDF5 rewrites its
 * metadata in place; a flush cut short by a full disk leaves a file no reader opens). */
#define CONTROL_RESERVE_BYTES (1L << 20)
static char control_reserve[1100] = "";

static void control_make_reserve(const char *output)
{
    snprintf(control_reserve, sizeof control_reserve, "%s.reserve", output);
    int fd = open(control_reserve, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0 || posix_fallocate(fd, 0, CONTROL_RESERVE_BYTES) != 0) {
        /* no room even for the reserve: the run would fail at its first samples */
        if (fd >= 0)
            close(fd);
        unlink(control_reserve);
        control_reserve[0] = '\0';
        return;
    }
    close(fd);
}

static void control_free_reserve(void)
{
    if (control_reserve[0])
        unlink(control_reserve);
    control_reserve[0] = '\0';
}

void control_release_locks(void)
{
    control_free_reserve();
    /* unlink while holding the lock: a run waiting on this inode sees it gone and retries */
    for (int k = 0; k < control_nlocks; k++) {
        unlink(control_locks[k].path);
        close(control_locks[k].fd);
    }
    control_nlocks = 0;
}

/* Takes PATH.lock, or returns -1 with the holder (as it wrote itself into the file) in why. */
static int control_lock(const char *path, char *why, size_t len)
{
    static int registered = 0;
    if (!registered) {
        atexit(control_release_locks);
        registered = 1;
    }
    char lock[1100];
    snprintf(lock, sizeof lock, "%s.lock", path);
    for (int attempt = 0; attempt < 100; attempt++) {
        int fd = open(lock, O_RDWR | O_CREAT | O_CLOEXEC, 0644);
        if (fd < 0) {
            snprintf(why, len, "cannot create %s: %s", lock, strerror(errno));
            return -1;
        }
        if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
            char holder[200] = "";
            ssize_t n = read(fd, holder, sizeof holder - 1);
            holder[n > 0 ? n : 0] = '\0';
            holder[strcspn(holder, "\n")] = '\0';
            snprintf(why, len, "%s is locked%s%s", lock, *holder ? " by " : "", holder);
            close(fd);
            return -1;
        }
        /* the holder before us may have removed the file between our open and our flock */
        struct stat mine, now;
        if (fstat(fd, &mine) == 0 && stat(lock, &now) == 0 && mine.st_dev == now.st_dev &&
            mine.st_ino == now.st_ino) {
            char host[128] = "?", me[300];
            gethostname(host, sizeof host);
            host[sizeof host - 1] = '\0';
            int n = snprintf(me, sizeof me, "pid %ld on %s\n", (long)getpid(), host);
            if (ftruncate(fd, 0) != 0 || write(fd, me, (size_t)n) != n)
                (void)0; /* the holder's name is for messages only */
            snprintf(control_locks[control_nlocks].path, sizeof control_locks[0].path, "%s", lock);
            control_locks[control_nlocks++].fd = fd;
            return 0;
        }
        close(fd);
    }
    snprintf(why, len, "%s keeps being replaced", lock);
    return -1;
}

static int control_has_hdf5_signature(const char *path)
{
    static const unsigned char signature[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
    unsigned char head[8];
    FILE *f = fopen(path, "rb");
    int yes = f && fread(head, 1, sizeof head, f) == sizeof head && !memcmp(head, signature, sizeof head);
    if (f)
        fclose(f);
    return yes;
}

/* Rank 0, a run from the start: whether it would overwrite what it must not, with the one line in
 * msg. An existing output must be an mpcves output (a finished run's is replaced, as a rerun
 * expects), and a checkpoint of a run that stopped before its run.steps is kept for --restart. */
static int control_would_lose(const mpc_scene *sc, char *msg, size_t len)
{
    struct stat st;
    if (strcmp(sc->output, "none") && !stat(sc->output, &st)) {
        hid_t f = h5io_open_read(sc->output);
        char *creator = NULL;
        /* an empty file, or one HDF5 cannot open but that starts with its signature, is taken for
         * the output of a run killed before its first flush (HDF5 writes the signature first) */
        int ours = f < 0 && S_ISREG(st.st_mode) &&
                   (st.st_size == 0 || control_has_hdf5_signature(sc->output));
        if (f >= 0) {
            hid_t g = -1;
            H5E_BEGIN_TRY { g = H5Gopen(f, "h5md/creator", H5P_DEFAULT); }
            H5E_END_TRY;
            ours = g >= 0 && !h5io_read_attr_string(g, "name", &creator) && !strcmp(creator, "mpcves");
            if (g >= 0)
                H5Gclose(g);
            H5Fclose(f);
        }
        free(creator);
        if (!ours) {
            snprintf(msg, len, "%s: [run] output = %s exists and is not %s; it is left as it is: pass "
                               "another -o PATH or remove it",
                     sc->path, sc->output, S_ISREG(st.st_mode) ? "an mpcves output" : "a file");
            return -1;
        }
    }
    if (!strcmp(sc->checkpoint, "none") || stat(sc->checkpoint, &st) || !S_ISREG(st.st_mode))
        return 0;
    hid_t f = h5io_open_read(sc->checkpoint);
    if (f < 0)
        return 0; /* not a checkpoint: it holds no run to lose */
    long long step = -1, steps = -1;
    int found = !h5io_read_attr_llong(f, "step", &step);
    if (found && h5io_read_attr_llong(f, "steps", &steps))
        steps = sc->steps; /* written before the run's goal was kept */
    H5Fclose(f);
    if (!found || step >= steps)
        return 0;
    snprintf(msg, len, "%s: [run] checkpoint = %s holds a run stopped at step %lld of %lld; continue it "
                       "with --restart %s, or remove it to start again",
             sc->path, sc->checkpoint, step, steps, sc->checkpoint);
    return -1;
}

/* Rank 0: the checks of control_preflight (no two paths the same file, each creatable, with lock
 * set not in use by another run and then locked, nothing lost); writes the one line into msg and
 * returns -1 on a refusal. */
static int control_check_files(const mpc_scene *sc, const char *restart, int lock, char *msg, size_t len)
{
    const int output = strcmp(sc->output, "none") != 0;
    const int ckpt = strcmp(sc->checkpoint, "none") != 0;
    const int fields = output && sc->fields_every > 0;
    char name[1100];
    control_file f[12];
    int n = 0;
    control_identify(&f[n++], "the scene file", sc->path);
    if (output) {
        control_identify(&f[n++], "run.output", sc->output);
        snprintf(name, sizeof name, "%s.lock", sc->output);
        control_identify(&f[n++], "run.output's lock", name);
        snprintf(name, sizeof name, "%s.reserve", sc->output);
        control_identify(&f[n++], "run.output's disk reserve", name);
    }
    if (fields) {
        h5io_sibling(sc->output, ".fields.h5", name, sizeof name);
        control_identify(&f[n++], "the fields file", name);
        h5io_sibling(sc->output, ".xdmf", name, sizeof name);
        control_identify(&f[n++], "the XDMF file", name);
    }
    if (ckpt) {
        control_identify(&f[n++], "run.checkpoint", sc->checkpoint);
        snprintf(name, sizeof name, "%s.tmp", sc->checkpoint);
        control_identify(&f[n++], "run.checkpoint's .tmp", name);
        snprintf(name, sizeof name, "%s.lock", sc->checkpoint);
        control_identify(&f[n++], "run.checkpoint's lock", name);
    }
    if (restart)
        control_identify(&f[n++], "--restart", restart);
    if (sc->eta_out_file[0])
        control_identify(&f[n++], "vesicle.eta_out", sc->eta_out_file);
    for (int i = 0; i < n; i++)
        for (int j = i + 1; j < n; j++) {
            /* restarting from the checkpoint this run goes on writing is the usual case */
            int usual = !strcmp(f[i].key, "run.checkpoint") && !strcmp(f[j].key, "--restart");
            if (!usual && control_same_file(&f[i], &f[j])) {
                snprintf(msg, len,
                         "%s: %s (%s) and %s (%s) are the same file; give each its own path "
                         "(-o, --set run.checkpoint=PATH)",
                         sc->path, f[j].key, f[j].path, f[i].key, f[i].path);
                return -1;
            }
        }
    /* The two files a run writes: each must be creatable (then, in control_check_files, not in use
     * by another run). */
    const struct {
        int used;
        const char *key, *path, *fix_dir, *fix_busy;
    } made[2] = {
        {output, "output", sc->output, "check that its directory exists and is writable, or pass -o PATH",
         "wait for it to end or pass another -o PATH"},
        {ckpt, "checkpoint", sc->checkpoint,
         "create its directory or set run.checkpoint to a writable path",
         "wait for it to end or set another run.checkpoint"},
    };
    char why[1400];
    for (int pass = 0; pass < 2; pass++)
        for (int k = 0; k < 2; k++) {
            if (!made[k].used)
                continue;
            int bad = pass == 0 ? control_probe_directory(made[k].path, why, sizeof why)
                                : lock && control_lock(made[k].path, why, sizeof why);
            if (bad) {
                snprintf(msg, len, "%s: [run] %s = %s %s (%s); %s", sc->path, made[k].key,
                         made[k].path, pass == 0 ? "cannot be created" : "is in use by another run",
                         why, pass == 0 ? made[k].fix_dir : made[k].fix_busy);
                return -1;
            }
        }
    /* with the locks held: another run's files are refused above as in use, not misread here */
    return !restart && control_would_lose(sc, msg, len) ? -1 : 0;
}

int control_check_point_files(const mpc_scene *sc, const char *restart, char *why, size_t len)
{
    return control_check_files(sc, restart, 0, why, len);
}

/* 64 random bits from the seed, the time and the process (splitmix64's finaliser). */
static unsigned long long control_new_run_id(long seed)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    unsigned long long z = (unsigned long long)seed ^ ((unsigned long long)ts.tv_sec << 30) ^
                           (unsigned long long)ts.tv_nsec ^ ((unsigned long long)getpid() << 48);
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

void control_preflight(mpc_sim *s, const char *restart)
{
    char msg[4096] = "";
    int failed = s->rank == 0 && control_check_files(&s->sc, restart, 1, msg, sizeof msg);
    if (s->rank == 0 && !failed && strcmp(s->sc.output, "none"))
        control_make_reserve(s->sc.output);
    comm_bcast(&s->comm, &failed, sizeof failed, 0);
    if (failed)
        comm_fail_all(&s->comm, "%s", msg);
    unsigned long long id = s->rank == 0 ? control_new_run_id(s->sc.seed) : 0;
    comm_bcast(&s->comm, &id, sizeof id, 0);
    snprintf(s->run_id, sizeof s->run_id, "%016llx", id);
}
