/* checkpoint.c — checkpoint files and sections (see checkpoint.h), on the MPI-IO driver. */
#include "checkpoint.h"

#include <hdf5.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "error.h"
#include "h5io.h"

/* 2: the state in sections (run, solvent, rng, membrane, window, series, fields) and the random
 * generator named; 3: the run id. */
#define FORMAT "mpcves-checkpoint-3"

struct mpc_ckpt {
    const mpc_comm *comm;
    char path[600], tmp[620];
    hid_t file, group;
    long step;
    int ranks;
    char run_id[17];
};

static hid_t h5type(mpc_ckpt_type t)
{
    return t == CKPT_DOUBLE ? H5T_NATIVE_DOUBLE : t == CKPT_LLONG ? H5T_NATIVE_LLONG : H5T_NATIVE_UCHAR;
}

static hid_t mpio_access(const mpc_comm *c)
{
    hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    H5Pset_fapl_mpio(fapl, c->comm, MPI_INFO_NULL);
    return fapl;
}

mpc_ckpt *ckpt_create(const mpc_comm *c, const char *path, const mpc_scene *sc, long step,
                      const char *generator, const char *run_id)
{
    mpc_ckpt *ck = mpc_calloc(1, sizeof *ck);
    ck->comm = c;
    ck->step = step;
    ck->ranks = c->size;
    ck->group = -1;
    snprintf(ck->path, sizeof ck->path, "%s", path);
    snprintf(ck->tmp, sizeof ck->tmp, "%s.tmp", path);
    hid_t fapl = mpio_access(c);
    H5E_BEGIN_TRY { ck->file = H5Fcreate(ck->tmp, H5F_ACC_TRUNC, H5P_DEFAULT, fapl); }
    H5E_END_TRY;
    H5Pclose(fapl);
    if (comm_any(c, ck->file < 0))
        comm_fail_all(c, "cannot create the checkpoint %s; check the directory of run.checkpoint",
                      ck->tmp);
    char *fp = mpc_malloc(65536);
    if (scene_fingerprint(sc, fp, 65536))
        MPC_DIE("scene fingerprint too long");
    h5io_attr_string(ck->file, "format", FORMAT);
    h5io_attr_string(ck->file, "fingerprint", fp);
    h5io_attr_string(ck->file, "generator", generator);
    h5io_attr_string(ck->file, "run_id", run_id);
    h5io_attr_llong(ck->file, "step", step);
    h5io_attr_llong(ck->file, "ranks", c->size);
    h5io_attr_llong(ck->file, "seed", sc->seed);
    free(fp);
    return ck;
}

static void close_group(mpc_ckpt *ck)
{
    if (ck->group >= 0)
        H5Gclose(ck->group);
    ck->group = -1;
}

void ckpt_commit(mpc_ckpt **ckp)
{
    mpc_ckpt *ck = *ckp;
    const mpc_comm *c = ck->comm;
    close_group(ck);
    H5IO_CHECK(ck->file, H5Fclose(ck->file));
    comm_barrier(c);
    /* The test suite sets this to show that a write cut short leaves the previous checkpoint. */
    if (getenv("MPCVES_TEST_DIE_BEFORE_RENAME")) {
        if (c->rank == 0)
            fprintf(stderr, "mpcves: test: stopping between the checkpoint write and the rename\n");
        MPI_Abort(c->comm, 9);
    }
    int failed = c->rank == 0 && rename(ck->tmp, ck->path) != 0;
    if (comm_any(c, failed))
        comm_fail_all(c, "cannot rename %s to %s", ck->tmp, ck->path);
    free(ck);
    *ckp = NULL;
}

void ckpt_refuse(const mpc_ckpt *ck, const char *what)
{
    comm_fail_all(ck->comm,
                  "%s: %s; give a checkpoint written by mpcves for this scene (--restart FILE.ckpt.h5)",
                  ck->path, what);
}

/* The first line in which two fingerprints differ, for the message. */
static void first_difference(const char *a, const char *b, char *out, size_t len)
{
    while (*a && *b) {
        size_t la = strcspn(a, "\n"), lb = strcspn(b, "\n");
        if (la != lb || strncmp(a, b, la)) {
            snprintf(out, len, "the checkpoint has %.*s, this scene %.*s", (int)la, a, (int)lb, b);
            return;
        }
        a += la + (a[la] == '\n');
        b += lb + (b[lb] == '\n');
    }
    snprintf(out, len, "the key lists differ");
}

mpc_ckpt *ckpt_open(const mpc_comm *c, const char *path, const mpc_scene *sc, const char *generator)
{
    mpc_ckpt *ck = mpc_calloc(1, sizeof *ck);
    ck->comm = c;
    ck->group = -1;
    snprintf(ck->path, sizeof ck->path, "%s", path);
    /* a directory or device would give pages of MPI-IO errors from H5Fopen */
    struct stat st;
    if (comm_any(c, stat(path, &st) == 0 && !S_ISREG(st.st_mode)))
        ckpt_refuse(ck, S_ISDIR(st.st_mode) ? "is a directory, not a checkpoint file"
                                             : "is not a regular file");
    hid_t fapl = mpio_access(c);
    H5E_BEGIN_TRY { ck->file = H5Fopen(path, H5F_ACC_RDONLY, fapl); }
    H5E_END_TRY;
    H5Pclose(fapl);
    if (comm_any(c, ck->file < 0))
        ckpt_refuse(ck, "cannot be opened as HDF5 (missing, truncated or another kind of file)");
    char *format = NULL, *theirs = NULL, *gen = NULL;
    if (h5io_read_attr_string(ck->file, "format", &format) || strcmp(format, FORMAT))
        ckpt_refuse(ck, "is not an mpcves checkpoint (no format attribute '" FORMAT "')");
    free(format);
    char *ours = mpc_malloc(65536);
    scene_fingerprint(sc, ours, 65536);
    if (h5io_read_attr_string(ck->file, "fingerprint", &theirs) || strcmp(theirs, ours)) {
        char diff[1200], msg[1400];
        first_difference(theirs ? theirs : "", ours, diff, sizeof diff);
        snprintf(msg, sizeof msg, "comes from another scene (%s)", diff);
        ckpt_refuse(ck, msg);
    }
    free(theirs);
    free(ours);
    if (h5io_read_attr_string(ck->file, "generator", &gen) || strcmp(gen, generator)) {
        char msg[300];
        snprintf(msg, sizeof msg, "holds the state of the random generator '%s', this build uses '%s'",
                 gen ? gen : "?", generator);
        ckpt_refuse(ck, msg);
    }
    free(gen);
    char *id = NULL;
    if (h5io_read_attr_string(ck->file, "run_id", &id) || strlen(id) != 16 ||
        strspn(id, "0123456789abcdef") != 16)
        ckpt_refuse(ck, "has no valid run_id attribute");
    memcpy(ck->run_id, id, 17);
    free(id);
    long long step = 0, ranks = 0;
    if (h5io_read_attr_llong(ck->file, "step", &step) ||
        h5io_read_attr_llong(ck->file, "ranks", &ranks) || ranks < 1 || ranks > 1 << 24 || step < 0)
        ckpt_refuse(ck, "has no valid step or ranks attribute");
    if (step > sc->steps) {
        char msg[200];
        snprintf(msg, sizeof msg, "is at step %lld, beyond run.steps = %ld; raise run.steps", step,
                 sc->steps);
        ckpt_refuse(ck, msg);
    }
    ck->step = (long)step;
    ck->ranks = (int)ranks;
    return ck;
}

void ckpt_close(mpc_ckpt **ckp)
{
    mpc_ckpt *ck = *ckp;
    close_group(ck);
    H5Fclose(ck->file);
    free(ck);
    *ckp = NULL;
}

long ckpt_step(const mpc_ckpt *ck) { return ck->step; }
int ckpt_ranks(const mpc_ckpt *ck) { return ck->ranks; }
int ckpt_same_ranks(const mpc_ckpt *ck) { return ck->ranks == ck->comm->size; }
const char *ckpt_path(const mpc_ckpt *ck) { return ck->path; }
const char *ckpt_run_id(const mpc_ckpt *ck) { return ck->run_id; }

void ckpt_section(mpc_ckpt *ck, const char *name)
{
    close_group(ck);
    hid_t g;
    H5E_BEGIN_TRY { g = H5Gopen2(ck->file, name, H5P_DEFAULT); }
    H5E_END_TRY;
    if (g < 0 && ck->tmp[0]) /* writing */
        g = h5io_group(ck->file, name);
    if (g < 0) {
        char msg[300];
        snprintf(msg, sizeof msg, "has no section %s (truncated, or not a checkpoint)", name);
        ckpt_refuse(ck, msg);
    }
    ck->group = g;
}

/* ---- writing ---- */

void ckpt_put_concat(mpc_ckpt *ck, const char *name, mpc_ckpt_type t, size_t n, const void *data)
{
    const mpc_comm *c = ck->comm;
    long long *counts = mpc_malloc((size_t)c->size * sizeof *counts), offset = 0, total = 0;
    comm_allgather_ll(c, (long long)n, counts);
    for (int k = 0; k < c->size; k++) {
        if (k < c->rank)
            offset += counts[k];
        total += counts[k];
    }
    hsize_t dims = (hsize_t)total, start = (hsize_t)offset, cnt = (hsize_t)n;
    h5io_write_block(ck->group, name, h5type(t), 1, &dims, &start, &cnt, data);
    char counts_name[128];
    snprintf(counts_name, sizeof counts_name, "%s_counts", name);
    hsize_t dr = (hsize_t)c->size, zero = 0;
    h5io_write_block(ck->group, counts_name, H5T_NATIVE_LLONG, 1, &dr, &zero,
                     c->rank == 0 ? &dr : NULL, counts);
    free(counts);
}

void ckpt_put_rows(mpc_ckpt *ck, const char *name, mpc_ckpt_type t, size_t n, const void *data)
{
    const mpc_comm *c = ck->comm;
    hsize_t dims[2] = {(hsize_t)c->size, (hsize_t)n}, start[2] = {(hsize_t)c->rank, 0},
            count[2] = {1, (hsize_t)n};
    h5io_write_block(ck->group, name, h5type(t), 2, dims, start, count, data);
}

void ckpt_put_root(mpc_ckpt *ck, const char *name, mpc_ckpt_type t, size_t n, const void *data)
{
    const mpc_comm *c = ck->comm;
    long long len = (long long)n; /* every rank creates the same dataset */
    comm_bcast(c, &len, sizeof len, 0);
    hsize_t dims = (hsize_t)len, zero = 0;
    h5io_write_block(ck->group, name, h5type(t), 1, &dims, &zero, c->rank == 0 ? &dims : NULL, data);
}

/* ---- reading ---- */

/* Refuses on every rank when any rank failed; the worst code decides the message. */
static void check_read(mpc_ckpt *ck, const char *name, int rc)
{
    int worst = -rc;
    comm_max_int(ck->comm, &worst, 1);
    if (!worst)
        return;
    char msg[300];
    if (worst == -H5IO_MISSING)
        snprintf(msg, sizeof msg, "no dataset %s (truncated, or not a checkpoint)", name);
    else if (worst == -H5IO_SHAPE)
        snprintf(msg, sizeof msg, "dataset %s has the wrong shape for this scene", name);
    else
        snprintf(msg, sizeof msg, "cannot read %s (truncated file?)", name);
    ckpt_refuse(ck, msg);
}

static hsize_t length(mpc_ckpt *ck, const char *name)
{
    hsize_t n = 0;
    check_read(ck, name, h5io_dataset_length(ck->group, name, &n));
    return n;
}

void ckpt_concat_counts(mpc_ckpt *ck, const char *name, long long *counts)
{
    char counts_name[128];
    snprintf(counts_name, sizeof counts_name, "%s_counts", name);
    hsize_t dr = (hsize_t)ck->ranks, zero = 0;
    check_read(ck, counts_name,
               h5io_read_block(ck->group, counts_name, H5T_NATIVE_LLONG, 1, &dr, &zero, &dr, counts));
    long long total = 0;
    int bad = 0;
    for (int k = 0; k < ck->ranks; k++) {
        bad |= counts[k] < 0;
        total += counts[k];
    }
    if (bad || (hsize_t)total != length(ck, name)) {
        char msg[300];
        snprintf(msg, sizeof msg, "the counts of %s do not add up to its length", name);
        ckpt_refuse(ck, msg);
    }
}

void ckpt_get_range(mpc_ckpt *ck, const char *name, mpc_ckpt_type t, size_t start, size_t n,
                    void *data)
{
    hsize_t dims = length(ck, name), st = (hsize_t)start, cnt = (hsize_t)n;
    if (st + cnt > dims) {
        char msg[300];
        snprintf(msg, sizeof msg, "dataset %s is shorter than this scene needs", name);
        ckpt_refuse(ck, msg);
    }
    check_read(ck, name, h5io_read_block(ck->group, name, h5type(t), 1, &dims, &st, &cnt, data));
}

void ckpt_get_row(mpc_ckpt *ck, const char *name, mpc_ckpt_type t, int row, size_t n, void *data)
{
    hsize_t dims[2] = {(hsize_t)ck->ranks, (hsize_t)n}, start[2] = {(hsize_t)row, 0},
            count[2] = {1, (hsize_t)n};
    check_read(ck, name, h5io_read_block(ck->group, name, h5type(t), 2, dims, start,
                                         data ? count : NULL, data));
}

size_t ckpt_root_length(mpc_ckpt *ck, const char *name) { return (size_t)length(ck, name); }

void ckpt_get_root(mpc_ckpt *ck, const char *name, mpc_ckpt_type t, size_t n, void *data)
{
    hsize_t dims = (hsize_t)n, zero = 0;
    check_read(ck, name, h5io_read_block(ck->group, name, h5type(t), 1, &dims, &zero, &dims, data));
}
