/* ensemble.c — `mpirun -n N mpcves ensemble SWEEP|DIR --ranks-per-member K` (see sweep.h).
 *
 * The world communicator is split into N/K members of K consecutive ranks. Each member's rank 0
 * claims the next point of DIR that is neither finished nor claimed, by creating the point's
 * "claim" file with O_CREAT|O_EXCL, and the member runs it with sim_create/sim_run on its own
 * communicator, its output in the point's directory and its log appended to the point's run.log.
 * The claim is an atomic file-system operation: it needs no messages between members while they
 * run (a counter on world rank 0 would need that rank to answer requests in the middle of its own
 * run, which the blocking comm.h calls cannot do), and it works across jobs: two ensembles, or an
 * ensemble and a SLURM array, on the same directory never run one point twice. The claims are
 * removed when the ensemble ends, so that a later one retries the points that failed or stopped.
 *
 * A point the scene refuses (a bad override), or that cannot run on K ranks, is reported as failed
 * (its "failed" file says why) without stopping anything: those checks are made before the run
 * by every rank of the member on the same text, so they need no communication. A failure inside a
 * run (an unreadable checkpoint, a particle fault) ends the whole job at once: comm.c's hook
 * (member_failed) marks the point failed, releases its claim and names it in one line, then
 * MPI_Abort stops every member, which would otherwise wait for this one forever. A claim whose
 * process is gone from this host (or that an earlier run of this SLURM job left) is stale and
 * taken over. SIGUSR1 or SIGTERM stops every member's run with a
 * checkpoint and no new point is claimed. At the end, world rank 0 prints one table of every
 * point: what this ensemble did, or the state the directory says it is in (with the holder of a
 * claim, or a directory that is gone).
 *
 * Why it is over 400 lines: the member split, the claim files, the per-point run with its log and
 * the summary table are one job's control flow.
 */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "error.h"
#include "scene.h"
#include "reference.h"
#include "sim.h"
#include "sweep.h"

#define ENSEMBLE_PATH 4096

enum { ST_NOT_RUN = 0, ST_DONE, ST_STOPPED, ST_FAILED };
/* One row of results per point (filled by the member that ran it, summed over the world). */
enum { R_STATUS, R_MEMBER, R_STEPS, R_SECONDS, R_MEANS };
#define NMEANS 5 /* eta_I (strip), eta_I (wall stress), Theta, A, eta: mean and error each */
#define NROW (R_MEANS + 2 * NMEANS)

static volatile sig_atomic_t ensemble_signal = 0;

/* A path inside the sweep directory; the directory's length is checked at the start, so a path
 * that does not fit is a bug. */
static void pathf(char *out, size_t len, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void pathf(char *out, size_t len, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(out, len, fmt, ap);
    va_end(ap);
    if (n < 0 || (size_t)n >= len)
        MPC_DIE("path too long (a bug: the sweep directory's length is checked)");
}

static void ensemble_stop(int sig)
{
    ensemble_signal = sig;
    sim_request_stop(sig);
}

/* Collective over c: rank 0 reads path; every rank gets its text (and length), or NULL. */
static char *share_file(const mpc_comm *c, const char *path, long *len)
{
    char *text = NULL;
    long n = -1;
    if (c->rank == 0) {
        FILE *f = fopen(path, "rb");
        if (f && !fseek(f, 0, SEEK_END) && (n = ftell(f)) >= 0 && !fseek(f, 0, SEEK_SET)) {
            text = mpc_malloc((size_t)n + 1);
            if (fread(text, 1, (size_t)n, f) != (size_t)n)
                n = -1;
        }
        if (f)
            fclose(f);
    }
    comm_bcast(c, &n, sizeof n, 0);
    if (n < 0) {
        free(text);
        return NULL;
    }
    if (c->rank)
        text = mpc_malloc((size_t)n + 1);
    comm_bcast(c, text, (size_t)n, 0);
    text[n] = '\0';
    *len = n;
    return text;
}

/* Splits text into its non-empty lines (in place); returns their number. */
static int split_lines(char *text, char ***lines)
{
    int n = 0, cap = 16;
    *lines = mpc_malloc((size_t)cap * sizeof **lines);
    for (char *s = text; *s;) {
        char *e = s + strcspn(s, "\n");
        int last = !*e;
        *e = '\0';
        if (*s) {
            if (n == cap)
                *lines = mpc_realloc(*lines, (size_t)(cap *= 2) * sizeof **lines);
            (*lines)[n++] = s;
        }
        if (last)
            break;
        s = e + 1;
    }
    return n;
}

static int file_exists(const char *dir, const char *pdir, const char *name)
{
    char path[ENSEMBLE_PATH];
    pathf(path, sizeof path, "%s/%s/%s", dir, pdir, name);
    return access(path, F_OK) == 0;
}

static void write_marker(const char *dir, const char *pdir, const char *name, const char *text)
{
    char path[ENSEMBLE_PATH];
    pathf(path, sizeof path, "%s/%s/%s", dir, pdir, name);
    FILE *f = fopen(path, "w");
    if (f) {
        fprintf(f, "%s\n", text);
        fclose(f);
    }
}

/* The point a member runs, for its rank that reports a failure inside the run (member_failed). */
static struct {
    const char *dir, *pdir;
    int point, member;
} running;

/* comm.h's hook while a point runs: a failure inside the run ends the whole job (the members
 * cannot part without it), so its point is marked failed and released first, and named. */
static void member_failed(const char *msg)
{
    char path[ENSEMBLE_PATH];
    write_marker(running.dir, running.pdir, SWEEP_FAILED, msg);
    pathf(path, sizeof path, "%s/%s/%s", running.dir, running.pdir, SWEEP_CLAIM);
    unlink(path);
    fprintf(stderr, "mpcves: error: ensemble member %d, point %d (%s): %s; the whole job stops here "
                    "(points finished so far stay finished; run the ensemble again for the rest)\n",
            running.member, running.point, running.pdir, msg);
    fflush(stderr);
}

/* Whether process pid runs on this host: a zombie (a rank that MPI_Abort killed, not reaped yet
 * just after mpirun returned) does not. */
static int process_alive(long pid)
{
    if (kill((pid_t)pid, 0) != 0 && errno == ESRCH)
        return 0;
    char path[64], stat[512] = "";
    snprintf(path, sizeof path, "/proc/%ld/stat", pid);
    FILE *f = fopen(path, "r");
    if (!f)
        return 1; /* no /proc: kill's word */
    size_t n = fread(stat, 1, sizeof stat - 1, f);
    fclose(f);
    stat[n] = '\0';
    const char *paren = strrchr(stat, ')'); /* "PID (NAME) STATE ..." */
    return !(paren && paren[1] == ' ' && paren[2] == 'Z');
}

/* Whether a claim's text (sweep_scripts.h: "... on HOST, pid PID[, slurm job J restart R]") is stale: its
 * process was on this host and is gone, or it was an earlier run of this SLURM job (requeued). */
static int claim_is_stale(const char *claim)
{
    char host[256] = "", me[256] = "", job[64] = "";
    long pid = 0, restart = -1;
    const char *on = strstr(claim, " on "), *sj = strstr(claim, ", slurm job ");
    const char *my_job = getenv("SLURM_JOB_ID"), *my_restart = getenv("SLURM_RESTART_COUNT");
    if (sj && my_job && sscanf(sj, ", slurm job %63s restart %ld", job, &restart) == 2 &&
        !strcmp(job, my_job) && restart != (my_restart ? atol(my_restart) : 0))
        return 1;
    if (!on || sscanf(on, " on %255[^,], pid %ld", host, &pid) != 2 || pid <= 0)
        return 0;
    gethostname(me, sizeof me - 1);
    return !strcmp(host, me) && !process_alive(pid);
}

/* The first line of a point's file, "" if none. */
static void first_line(const char *dir, const char *pdir, const char *name, char *line, size_t len)
{
    char path[ENSEMBLE_PATH];
    pathf(path, sizeof path, "%s/%s/%s", dir, pdir, name);
    FILE *f = fopen(path, "r");
    line[0] = '\0';
    if (f) {
        if (!fgets(line, (int)len, f))
            line[0] = '\0';
        fclose(f);
    }
    line[strcspn(line, "\n")] = '\0';
}

/* Member rank 0: takes over the stale claim at path (text old), unless another process did first.
 * One takeover at a time, under a lock (mkdir is atomic, on network file systems too): the claim
 * must still be the one that was read. The lock is held for a read and two calls; one that a
 * killed process left is cleared after a minute. The scripts' take_stale does the same (sweep_scripts.c). */
static int take_stale(const char *path, const char *old, const char *session, int member,
                      int point, const char *pdir)
{
    char lock[ENSEMBLE_PATH + 16], now[1024] = "";
    pathf(lock, sizeof lock, "%s.takeover", path);
    if (mkdir(lock, 0755)) {
        struct stat st;
        if (errno != EEXIST || stat(lock, &st) || time(NULL) - st.st_mtime <= 60 || rmdir(lock) ||
            mkdir(lock, 0755))
            return -1;
    }
    FILE *f = fopen(path, "r");
    if (f) {
        if (!fgets(now, sizeof now, f))
            now[0] = '\0';
        fclose(f);
    }
    now[strcspn(now, "\n")] = '\0';
    int taken = -1;
    if (!strcmp(now, old)) {
        unlink(path);
        int fd = open(path, O_WRONLY | O_CREAT | O_EXCL, 0644);
        if (fd >= 0) {
            if (write(fd, session, strlen(session)) < 0)
                perror(path);
            close(fd);
            taken = 0;
        }
    }
    rmdir(lock);
    if (!taken)
        printf("member %d: point %d (%s): took over the stale claim '%s' (its process is gone)\n",
               member, point, pdir, old);
    return taken;
}

/* When this ensemble job started (world rank 0's clock, the same on every member). */
static struct timespec job_start;

/* Whether the point failed in this job: a member that fails releases its claim just before the job
 * is aborted, and another member must not take the point in that moment. Points that failed in an
 * earlier job are run again. */
static int failed_in_this_job(const char *dir, const char *pdir)
{
    char path[ENSEMBLE_PATH];
    struct stat st;
    pathf(path, sizeof path, "%s/%s/%s", dir, pdir, SWEEP_FAILED);
    if (stat(path, &st))
        return 0;
    return st.st_mtim.tv_sec > job_start.tv_sec ||
           (st.st_mtim.tv_sec == job_start.tv_sec && st.st_mtim.tv_nsec >= job_start.tv_nsec);
}

/* Member rank 0: the next point from *next on that is not finished, not failed in this job, and
 * that this member could claim, or -1. */
/* A finished point's claim whose process is gone (its job died after the point finished, before it
 * released its claims) is removed. */
static void release_stale_claim(const char *dir, const char *pdir)
{
    char old[1024];
    if (!file_exists(dir, pdir, SWEEP_CLAIM))
        return;
    first_line(dir, pdir, SWEEP_CLAIM, old, sizeof old);
    if (claim_is_stale(old)) {
        char path[ENSEMBLE_PATH];
        pathf(path, sizeof path, "%s/%s/%s", dir, pdir, SWEEP_CLAIM);
        unlink(path);
    }
}

static int claim_next(const char *dir, char **pdirs, int npoints, int *next, const char *session,
                      int member)
{
    for (; *next < npoints; (*next)++) {
        if (file_exists(dir, pdirs[*next], SWEEP_DONE)) {
            release_stale_claim(dir, pdirs[*next]);
            continue;
        }
        if (failed_in_this_job(dir, pdirs[*next]))
            continue;
        char path[ENSEMBLE_PATH], old[1024];
        pathf(path, sizeof path, "%s/%s/%s", dir, pdirs[*next], SWEEP_CLAIM);
        int fd = open(path, O_WRONLY | O_CREAT | O_EXCL, 0644);
        if (fd < 0 && errno == EEXIST) {
            first_line(dir, pdirs[*next], SWEEP_CLAIM, old, sizeof old);
            if (!claim_is_stale(old) ||
                take_stale(path, old, session, member, *next, pdirs[*next]))
                continue; /* claimed by another member or job */
        } else if (fd < 0) {
            continue; /* no directory to claim in: the summary reports it */
        } else {
            if (write(fd, session, strlen(session)) < 0)
                perror(path);
            close(fd);
        }
        return (*next)++;
    }
    return -1;
}

/* Whether the log, from byte offset on, has the line of a run stopped with a checkpoint. */
static int log_says_stopped(const char *path, long offset)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return 0;
    fseek(f, offset, SEEK_SET);
    char line[1024];
    int stopped = 0;
    while (fgets(line, sizeof line, f))
        stopped |= !strncmp(line, SWEEP_STOPPED_LINE, strlen(SWEEP_STOPPED_LINE));
    fclose(f);
    return stopped;
}

/* Collective over the member m: runs point index (directory dir/pdir) for one leg; row gets its
 * results on the member's rank 0. Returns the status; why gets the reason of a failure. */
static int run_point(const mpc_comm *m, const char *dir, const char *pdir, int member, double *row,
                     char *why, size_t whylen)
{
    char scene_path[ENSEMBLE_PATH], args_path[ENSEMBLE_PATH], pd[ENSEMBLE_PATH];
    pathf(pd, sizeof pd, "%s/%s", dir, pdir);
    pathf(scene_path, sizeof scene_path, "%s/scene.ini", pd);
    pathf(args_path, sizeof args_path, "%s/point.args", pd);
    long tlen = 0, alen = 0;
    char *text = share_file(m, scene_path, &tlen), *args = share_file(m, args_path, &alen);
    char **over = NULL;
    int status = ST_FAILED, nover = 0;
    mpc_scene sc;
    why[0] = '\0';
    if (!text || !args) {
        if (access(pd, F_OK))
            snprintf(why, whylen, "its directory %.1000s is missing; write the sweep directory again "
                                  "with mpcves sweep SWEEP -o DIR", pd);
        else
            snprintf(why, whylen, "cannot read %.1000s; write the sweep directory again with mpcves "
                                  "sweep SWEEP -o DIR", text ? args_path : scene_path);
        goto out;
    }
    nover = split_lines(args, &over);
    int restart = m->rank == 0 && file_exists(dir, pdir, "out.ckpt.h5");
    comm_bcast(m, &restart, sizeof restart, 0);
    /* the point runs in its directory, and its relative paths (vesicle.eta_out = ../refs/rNN.h5,
     * run.output) are read there, as run_point.sh reads them */
    char cwd[ENSEMBLE_PATH];
    int moved = getcwd(cwd, sizeof cwd) && !chdir(pd);
    if (comm_any(m, !moved)) {
        snprintf(why, whylen, "cannot enter %.1000s: %s", pd, strerror(errno));
        goto back;
    }
    if (scene_parse_text(scene_path, text, (size_t)tlen, nover, over, &sc, why, whylen) ||
        (sc.eta_out_file[0] &&
         reference_resolve(m, scene_path, text, nover, over, &sc, why, whylen)))
        goto back;
    /* the memory check reads each node's own memory: the member's ranks must agree */
    int refused = sweep_check_point(&sc, m->size, why, whylen) != 0;
    if (comm_any(m, refused)) {
        if (!refused)
            snprintf(why, whylen, "refused on another rank of its member: the memory check reads each "
                                  "node's own memory, and one of its nodes has too little for the point");
        goto back;
    }
    /* the output's and checkpoint's paths, checked here: sim_create would stop every member */
    refused = m->rank == 0 && control_check_point_files(&sc, restart ? "out.ckpt.h5" : NULL, why, whylen);
    if (comm_any(m, refused)) {
        if (m->rank)
            snprintf(why, whylen, "its output or checkpoint is refused (member rank 0 names it)");
        goto back;
    }
    if (sc.max_hours > 0) { /* the sweep's run.max_hours is the job's: less what it has used */
        double used = 0;
        if (m->rank == 0) {
            struct timespec now;
            clock_gettime(CLOCK_REALTIME, &now);
            used = ((double)(now.tv_sec - job_start.tv_sec) + 1e-9 * (double)(now.tv_nsec - job_start.tv_nsec)) / 3600;
        }
        comm_bcast(m, &used, sizeof used, 0);
        sc.max_hours = fmax(sc.max_hours - used, 1e-9);
    }

    int saved = -1;
    long offset = 0;
    if (m->rank == 0) { /* the run's own lines go to its log */
        fflush(stdout);
        saved = dup(STDOUT_FILENO);
        int fd = open("run.log", O_WRONLY | O_CREAT | O_APPEND, 0644);
        if (saved < 0 || fd < 0)
            MPC_DIE("cannot open %s/run.log: %s", pd, strerror(errno));
        offset = (long)lseek(fd, 0, SEEK_END);
        dup2(fd, STDOUT_FILENO);
        close(fd);
    }
    mpc_sim *sim = sim_create(m, &sc, text, nover, over, 2, restart ? "out.ckpt.h5" : NULL);
    mpc_run_record res;
    sim_run(sim, &res);
    const mpc_obs_id means[NMEANS] = {OBS_ETA_INTRINSIC_STRIP, OBS_ETA_INTRINSIC, OBS_INCLINATION,
                                      OBS_ASPHERICITY, OBS_VISCOSITY};
    for (int k = 0; k < NMEANS; k++) {
        mpc_obs_stat st = sim_stat(sim, means[k], 0);
        row[R_MEANS + 2 * k] = st.mean;
        row[R_MEANS + 2 * k + 1] = obs_whole_error(st);
    }
    sim_destroy(&sim);
    int stopped = 0;
    if (m->rank == 0) {
        fflush(stdout);
        dup2(saved, STDOUT_FILENO);
        close(saved);
        stopped = log_says_stopped("run.log", offset);
    }
    int selfcheck = res.particles_start == res.particles_end && res.momentum_residual < 1e-8;
    status = !selfcheck ? ST_FAILED : stopped ? ST_STOPPED : ST_DONE;
    if (!selfcheck)
        snprintf(why, whylen, "the self-check failed (particles %lld -> %lld, momentum residual %.3g); "
                              "see %.1000s/run.log", res.particles_start, res.particles_end,
                 res.momentum_residual, pd);
    row[R_STEPS] = (double)res.step;
    row[R_SECONDS] = res.seconds;
back:
    if (moved && chdir(cwd))
        MPC_DIE("cannot return to %s", cwd);
out:
    row[R_STATUS] = status;
    row[R_MEMBER] = member;
    if (m->rank == 0) {
        if (status == ST_DONE)
            write_marker(dir, pdir, SWEEP_DONE, "finished by mpcves ensemble");
        if (status == ST_FAILED)
            write_marker(dir, pdir, SWEEP_FAILED, why);
    }
    free(over);
    free(text);
    free(args);
    return status;
}

static const char *cell(double mean, double err, char *buf, size_t len)
{
    if (!isfinite(mean))
        return "-";
    if (isfinite(err))
        snprintf(buf, len, "%.4g +- %.2g", mean, err);
    else /* as the run's summary says: too short a run for an error bar */
        snprintf(buf, len, "%.4g (short)", mean);
    return buf;
}

/* Whether point i's directory is gone (then nobody could claim it). */
static int point_missing(const char *dir, const char *pdir)
{
    char pd[ENSEMBLE_PATH];
    pathf(pd, sizeof pd, "%s/%s", dir, pdir);
    return access(pd, F_OK) != 0;
}

/* World rank 0: the table of every point. Returns the number of points whose directory is
 * missing (failed: the sweep must be written again). */
static int print_summary(const char *dir, char **pdirs, int npoints, double *rows, int members,
                         int k)
{
    int counts[4] = {0}, missing = 0;
    for (int i = 0; i < npoints; i++) {
        if ((int)rows[i * NROW + R_STATUS] == ST_NOT_RUN && point_missing(dir, pdirs[i])) {
            rows[i * NROW + R_STATUS] = ST_FAILED;
            missing++;
        }
        counts[(int)rows[i * NROW + R_STATUS]]++;
    }
    printf("\nensemble summary: %s, %d member%s of %d rank%s: %d point%s, %d finished, %d stopped "
           "(run again to continue), %d failed, %d not run by this ensemble\n",
           dir, members, members == 1 ? "" : "s", k, k == 1 ? "" : "s", npoints,
           npoints == 1 ? "" : "s", counts[ST_DONE], counts[ST_STOPPED], counts[ST_FAILED],
           counts[ST_NOT_RUN]);
    printf("%-5s %-9s %-15s %6s %9s %8s %20s %20s %20s %20s %20s\n", "point", "directory", "status",
           "member", "steps", "wall [s]", "eta_I (strip)", "eta_I (wall)", "<Theta> [rad]",
           "<A>", "eta (wall)");
    for (int i = 0; i < npoints; i++) {
        const double *r = rows + (size_t)i * NROW;
        int st = (int)r[R_STATUS];
        const char *status = st == ST_DONE      ? "finished"
                             : st == ST_STOPPED ? "stopped"
                             : st == ST_FAILED  ? "failed"
                             : file_exists(dir, pdirs[i], SWEEP_DONE)  ? "finished before"
                             : file_exists(dir, pdirs[i], SWEEP_CLAIM) ? "claimed"
                                                                        : "pending";
        if (st == ST_NOT_RUN) {
            printf("%-5d %-9s %-15s %6s %9s %8s\n", i, pdirs[i], status, "-", "-", "-");
            continue;
        }
        if (point_missing(dir, pdirs[i])) { /* nobody could claim it */
            printf("%-5d %-9s %-15s %6s %9s %8s\n", i, pdirs[i], "missing", "-", "-", "-");
            continue;
        }
        if (!isfinite(r[R_STEPS])) { /* failed before its run started */
            printf("%-5d %-9s %-15s %6d %9s %8s\n", i, pdirs[i], status, (int)r[R_MEMBER], "-", "-");
            continue;
        }
        char b[NMEANS][64];
        printf("%-5d %-9s %-15s %6d %9.0f %8.1f", i, pdirs[i], status, (int)r[R_MEMBER], r[R_STEPS],
               r[R_SECONDS]);
        for (int m = 0; m < NMEANS; m++)
            printf(" %20s", cell(r[R_MEANS + 2 * m], r[R_MEANS + 2 * m + 1], b[m], sizeof b[m]));
        printf("\n");
    }
    for (int i = 0; i < npoints; i++) {
        int st = (int)rows[i * NROW + R_STATUS];
        char line[2048];
        if (st == ST_FAILED) {
            first_line(dir, pdirs[i], SWEEP_FAILED, line, sizeof line);
            if (!line[0] && point_missing(dir, pdirs[i]))
                snprintf(line, sizeof line, "its directory %.1000s/%s is missing; write the sweep "
                                            "directory again with mpcves sweep SWEEP -o DIR", dir,
                         pdirs[i]);
            printf("point %d (%s) failed: %s\n", i, pdirs[i], line[0] ? line : "(no reason recorded)");
        } else if (st == ST_NOT_RUN && !file_exists(dir, pdirs[i], SWEEP_DONE)) {
            first_line(dir, pdirs[i], SWEEP_CLAIM, line, sizeof line);
            if (line[0])
                printf("point %d (%s) not run: claimed by %s; it runs there (if that job is gone, "
                       "remove %s/%s/%s and run again)\n", i, pdirs[i], line, dir, pdirs[i],
                       SWEEP_CLAIM);
            else
                printf("point %d (%s) not run: the ensemble stopped before it (a signal, or the job's "
                       "run.max_hours), or another runner had it; run the ensemble again to continue\n", i, pdirs[i]);
        }
    }
    fflush(stdout);
    return missing;
}

/* The command line: the sweep file or directory, -o and the ranks per member (*k). */
static void ensemble_args(const mpc_comm *world, int argc, char **argv, const char **path,
                          const char **out, long *k)
{
    *path = *out = NULL;
    *k = 0;
    for (int i = 2; i < argc; i++) {
        int has = i + 1 < argc;
        if (!strcmp(argv[i], "--ranks-per-member")) {
            char *end;
            *k = has ? strtol(argv[i + 1], &end, 10) : 0;
            if (!has || *end || *k < 1 || *k > world->size)
                comm_fail_all(world, "--ranks-per-member needs a number of ranks in [1, %d] (this job's "
                                     "ranks), e.g. --ranks-per-member 2", world->size);
            i++;
        } else if (!strcmp(argv[i], "-o")) {
            if (!has)
                comm_fail_all(world, "-o needs a directory, e.g. -o runs/grid");
            *out = argv[++i];
        } else if (argv[i][0] == '-' || *path) {
            comm_fail_all(world, "unexpected argument '%s'; usage: mpcves ensemble SWEEP|DIR "
                                 "--ranks-per-member K [-o DIR]", argv[i]);
        } else {
            *path = argv[i];
        }
    }
    if (!*path)
        comm_fail_all(world, "no sweep file or directory given; usage: mpcves ensemble SWEEP|DIR "
                             "--ranks-per-member K [-o DIR]");
    if (!*k)
        comm_fail_all(world, "--ranks-per-member K is missing: the ranks of each member (the job's %d "
                             "ranks must be a multiple of it)", world->size);
    if (world->size % *k)
        comm_fail_all(world, "--ranks-per-member %ld does not divide the job's %d ranks; launch a "
                             "multiple of %ld ranks", *k, world->size, *k);
}

/* The sweep directory into dir (ENSEMBLE_PATH), its absolute path: world rank 0 writes the
 * directory of a sweep file, or takes DIR as it is. Collective. */
static void ensemble_dir(const mpc_comm *world, const char *path, const char *out, const char *argv0,
                         char *dir)
{
    char err[2 * MPC_SCENE_ERRLEN] = "";
    int rc = 0;
    dir[0] = '\0';
    if (world->rank == 0) {
        struct stat st;
        if (!stat(path, &st) && S_ISDIR(st.st_mode)) {
            char tsv[PATH_MAX + 16];
            pathf(tsv, sizeof tsv, "%.*s/points.tsv", PATH_MAX - 1, path);
            if (out)
                rc = snprintf(err, sizeof err, "-o is for a sweep file; %.1000s is already a directory",
                              path) > 0;
            else if (access(tsv, R_OK))
                rc = snprintf(err, sizeof err, "%.1000s is not a sweep directory (no points.tsv); write "
                              "one with mpcves sweep SWEEP -o %.1000s", path, path) > 0;
            snprintf(dir, ENSEMBLE_PATH, "%.*s", ENSEMBLE_PATH - 1, path);
        } else {
            char prog[ENSEMBLE_PATH];
            snprintf(dir, ENSEMBLE_PATH, "%.*s", ENSEMBLE_PATH - 1, out ? out : "");
            if (!out)
                sweep_default_dir(path, dir, ENSEMBLE_PATH);
            sweep_program_path(argv0, prog, sizeof prog);
            rc = sweep_write(path, dir, prog, err, sizeof err) != 0;
        }
        char real[PATH_MAX];
        if (!rc && !realpath(dir, real))
            rc = snprintf(err, sizeof err, "%.1000s: %s", dir, strerror(errno)) > 0;
        else if (!rc && strlen(real) > ENSEMBLE_PATH - 256) /* room for the names inside */
            rc = snprintf(err, sizeof err, "the path of %.1000s is too long; use a shorter one", dir) > 0;
        else if (!rc) /* the members work inside the point directories */
            snprintf(dir, ENSEMBLE_PATH, "%.*s", ENSEMBLE_PATH - 1, real);
    }
    comm_bcast(world, &rc, sizeof rc, 0);
    if (rc)
        comm_fail_all(world, "%s", err);
    comm_bcast(world, dir, ENSEMBLE_PATH, 0);
}

/* The point directories of dir's points.tsv (pdirs[i] points into *table); returns their number.
 * Collective. */
static int ensemble_points(const mpc_comm *world, const char *dir, char **table, char ***lines,
                           char ***pdirs_out)
{
    char tsv[ENSEMBLE_PATH + 16];
    pathf(tsv, sizeof tsv, "%s/points.tsv", dir);
    long len;
    *table = share_file(world, tsv, &len);
    *lines = NULL;
    if (!*table)
        comm_fail_all(world, "cannot read %s; write the directory with mpcves sweep", tsv);
    int nlines = split_lines(*table, lines), npoints = nlines - 1;
    if (npoints < 1 || strcmp((*lines)[0], SWEEP_POINTS_HEADER))
        comm_fail_all(world, "%s is not the points table of mpcves sweep (%s); write the directory "
                             "again with mpcves sweep SWEEP -o DIR", tsv,
                      nlines == 0 ? "it is empty" : npoints < 1 ? "it has no points" : "no header line");
    char **pdirs = mpc_calloc((size_t)npoints, sizeof *pdirs);
    for (int i = 0; i < npoints; i++) {
        char *id = (*lines)[i + 1], *tab = strchr(id, '\t'), *tab2 = tab ? strchr(tab + 1, '\t') : NULL;
        if (!tab || !tab2 || atoi(id) != i)
            comm_fail_all(world, "%s:%d: not a line of mpcves sweep (id, directory, overrides); write "
                                 "the directory again", tsv, i + 2);
        *tab2 = '\0';
        pdirs[i] = tab + 1;
        /* a point's directory is pNNNN inside the sweep, never a path that leads out of it */
        if (pdirs[i][0] != 'p' || !pdirs[i][1] || strspn(pdirs[i] + 1, "0123456789") != strlen(pdirs[i] + 1))
            comm_fail_all(world, "%s:%d: directory '%.100s' is not a point directory pNNNN of the sweep; "
                                 "write the directory again", tsv, i + 2, pdirs[i]);
    }
    *pdirs_out = pdirs;
    return npoints;
}

/* The references the points name must exist (run_ref.sh, or refs.slurm, measures them).
 * Collective. */
static void ensemble_check_references(const mpc_comm *world, const char *dir, char **pdirs,
                                      int npoints)
{
    char missing[ENSEMBLE_PATH] = "";
    if (world->rank == 0)
        for (int i = 0; i < npoints && !missing[0]; i++) {
            char ap[ENSEMBLE_PATH], line[ENSEMBLE_PATH];
            pathf(ap, sizeof ap, "%s/%s/point.args", dir, pdirs[i]);
            FILE *f = fopen(ap, "r");
            while (f && fgets(line, sizeof line, f)) {
                line[strcspn(line, "\n")] = '\0';
                char ref[2 * ENSEMBLE_PATH + 32];
                if (strncmp(line, "vesicle.eta_out=", 16))
                    continue;
                snprintf(ref, sizeof ref, "%s/%s/%.1000s", dir, pdirs[i], line + 16);
                if (access(ref, R_OK))
                    snprintf(missing, sizeof missing, "%.3000s", ref);
            }
            if (f)
                fclose(f);
        }
    comm_bcast(world, missing, sizeof missing, 0);
    if (missing[0])
        comm_fail_all(world, "the reference %s is not measured yet; run %s/run_ref.sh for each line of "
                             "%s/refs.tsv first (or set [sweep] reference = false)", missing, dir, dir);
}

/* Member `member` (of mc) claims and runs points until none is left, a signal came or a run
 * stopped at the job's time; each row it ran goes into rows (on mc's rank 0) and mine[i] is set.
 * Returns whether one of them failed. */
static int ensemble_work(const mpc_comm *mc, int member, const char *dir, char **pdirs, int npoints,
                         const char *session, double *rows, int *mine)
{
    int next = 0, failed = 0, out_of_time = 0;
    for (;;) {
        int i = -1;
        if (mc->rank == 0 && !ensemble_signal && !out_of_time)
            i = claim_next(dir, pdirs, npoints, &next, session, member);
        comm_bcast(mc, &i, sizeof i, 0);
        if (i < 0)
            break;
        mine[i] = 1;
        double row[NROW];
        for (int c = 0; c < NROW; c++)
            row[c] = NAN;
        char why[2 * MPC_SCENE_ERRLEN];
        if (mc->rank == 0) {
            printf("member %d: point %d (%s) started\n", member, i, pdirs[i]);
            fflush(stdout);
        }
        running.dir = dir;
        running.pdir = pdirs[i];
        running.point = i;
        running.member = member;
        comm_on_fail(member_failed);
        int st = run_point(mc, dir, pdirs[i], member, row, why, sizeof why);
        comm_on_fail(NULL);
        failed |= st == ST_FAILED;
        out_of_time |= st == ST_STOPPED; /* a signal, or the job's time (run.max_hours) */
        if (mc->rank == 0) {
            memcpy(rows + (size_t)i * NROW, row, sizeof row);
            if (st == ST_FAILED)
                printf("member %d: point %d (%s) failed: %s\n", member, i, pdirs[i], why);
            else
                printf("member %d: point %d (%s) %s at step %.0f (%.1f s)\n", member, i, pdirs[i],
                       st == ST_DONE ? "finished" : "stopped with a checkpoint", row[R_STEPS],
                       row[R_SECONDS]);
            fflush(stdout);
        }
    }
    return failed;
}

/* Every point's row on every rank: rows of points run elsewhere, and on the members' other ranks,
 * are zero (ST_NOT_RUN); NaN (a value the point lacks) would spoil the sum, so it travels as a
 * flag of its own. Collective. */
static void ensemble_gather(const mpc_comm *world, double *rows, int npoints)
{
    double *nan = mpc_calloc((size_t)npoints * NROW, sizeof *nan);
    for (size_t c = 0; c < (size_t)npoints * NROW; c++)
        if (isnan(rows[c])) {
            nan[c] = 1;
            rows[c] = 0;
        }
    comm_sum_double(world, rows, npoints * NROW);
    comm_sum_double(world, nan, npoints * NROW);
    for (size_t c = 0; c < (size_t)npoints * NROW; c++)
        if (nan[c])
            rows[c] = NAN;
    free(nan);
}

int ensemble_command(const mpc_comm *world, int argc, char **argv)
{
    const char *path, *out;
    long k;
    ensemble_args(world, argc, argv, &path, &out, &k);
    char dir[ENSEMBLE_PATH];
    ensemble_dir(world, path, out, argv[0], dir);
    char *table, **lines, **pdirs;
    int npoints = ensemble_points(world, dir, &table, &lines, &pdirs);
    ensemble_check_references(world, dir, pdirs, npoints);

    int members = world->size / (int)k, member = world->rank / (int)k;
    mpc_comm mc;
    comm_split(world, member, &mc);
    char session[512], job[128] = "";
    char host[256] = "?";
    gethostname(host, sizeof host - 1);
    if (getenv("SLURM_JOB_ID"))
        snprintf(job, sizeof job, ", slurm job %.40s restart %.20s", getenv("SLURM_JOB_ID"),
                 getenv("SLURM_RESTART_COUNT") ? getenv("SLURM_RESTART_COUNT") : "0");
    snprintf(session, sizeof session, "mpcves ensemble on %s, pid %ld, member %d%s\n", host,
             (long)getpid(), member, job);
    signal(SIGUSR1, ensemble_stop);
    signal(SIGTERM, ensemble_stop);
    if (world->rank == 0)
        printf("ensemble: %s, %d point%s, %d member%s of %ld rank%s\n", dir, npoints,
               npoints == 1 ? "" : "s", members, members == 1 ? "" : "s", k, k == 1 ? "" : "s");
    fflush(stdout);

    if (world->rank == 0)
        clock_gettime(CLOCK_REALTIME, &job_start);
    comm_bcast(world, &job_start, sizeof job_start, 0);
    double *rows = mpc_calloc((size_t)npoints * NROW, sizeof *rows);
    int *mine = mpc_calloc((size_t)npoints, sizeof *mine);
    int failed = ensemble_work(&mc, member, dir, pdirs, npoints, session, rows, mine);
    ensemble_gather(world, rows, npoints);
    int any_failed = comm_any(world, failed);
    if (world->rank == 0)
        any_failed |= print_summary(dir, pdirs, npoints, rows, members, (int)k) > 0;
    comm_barrier(world);
    if (mc.rank == 0) /* a later ensemble retries what failed or stopped here */
        for (int i = 0; i < npoints; i++)
            if (mine[i]) {
                char claim[ENSEMBLE_PATH];
                pathf(claim, sizeof claim, "%s/%s/%s", dir, pdirs[i], SWEEP_CLAIM);
                unlink(claim);
            }
    free(rows);
    free(mine);
    free(pdirs);
    free(lines);
    free(table);
    return any_failed ? 1 : 0;
}
