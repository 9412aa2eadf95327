/* checkpoint.c — checkpoint files and sections (see checkpoint.h), on the MPI-IO driver.
 *
 * Why it is over 400 lines: the three dataset layouts each need a writer and a checked reader, and
 * every block carries its CRC-32.
 */
#include "checkpoint.h"

#include <hdf5.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "error.h"
#include "h5io.h"

/* 2: the state in sections (run, solvent, rng, membrane, window, series, fields) and the random
 * generator named; 3: the run id, and a CRC-32 of every block of every dataset. */
#define FORMAT "mpcves-checkpoint-3"

/* Checksums. Every dataset NAME has a companion NAME_crc32 (int64): the CRC-32 (zlib's, so that
 * Python's zlib.crc32 of the block's bytes reproduces it) of each writer rank's block (CONCAT,
 * ROWS) or of the whole (ROOT, one entry). A reader checks every block it reads whole; CONCAT blocks
 * may also be read in consecutive pieces (another number of ranks reads in chunks), which a
 * verifier per dataset follows. */
typedef struct {
    char name[128];
    int nblocks, block; /* block: the one being read, nblocks when none */
    long long *bounds;  /* nblocks + 1 item offsets */
    long long *crc;     /* nblocks stored checksums */
    long long next;     /* item offset the running checksum has reached */
    unsigned run;       /* running CRC of block `block` (pre-inverted, see crc32_update) */
} ckpt_verifier;

struct mpc_ckpt {
    const mpc_comm *comm;
    char path[600], tmp[620];
    char section[64];
    hid_t file, group;
    long step;
    int ranks;
    char run_id[17];
    ckpt_verifier *verify; /* one per dataset read in this section */
    int nverify, verify_capacity;
};

/* The last complete checkpoint of this process (written, or the one a restart read), and the
 * .tmp being written, for the message of a failed write (ckpt_fault_exit). */
static char ckpt_last_path[600] = "";
static long ckpt_last_step = -1;
static char ckpt_writing[620] = "";

static unsigned crc_table[256];

static unsigned crc32_update(unsigned crc, const void *data, size_t n)
{
    if (!crc_table[1])
        for (unsigned k = 0; k < 256; k++) {
            unsigned c = k;
            for (int b = 0; b < 8; b++)
                c = c & 1 ? 0xedb88320u ^ (c >> 1) : c >> 1;
            crc_table[k] = c;
        }
    const unsigned char *p = data;
    for (size_t i = 0; i < n; i++)
        crc = crc_table[(crc ^ p[i]) & 0xff] ^ (crc >> 8);
    return crc;
}

/* zlib's crc32(0, data, n) */
static unsigned crc32_of(const void *data, size_t n) { return ~crc32_update(~0u, data, n); }

static size_t type_size(mpc_ckpt_type t) { return t == CKPT_UCHAR ? 1 : 8; }

static hid_t h5type(mpc_ckpt_type t)
{
    return t == CKPT_DOUBLE ? H5T_NATIVE_DOUBLE : t == CKPT_LLONG ? H5T_NATIVE_LLONG : H5T_NATIVE_UCHAR;
}

static hid_t mpio_access(const mpc_comm *c)
{
    hid_t fapl = H5IO_CHECK(-1, H5Pcreate(H5P_FILE_ACCESS));
    H5IO_CHECK(fapl, H5Pset_fapl_mpio(fapl, c->comm, MPI_INFO_NULL));
    return fapl;
}

/* The checksum of the attributes a restart continues from (the datasets have their own). */
static long long header_crc(const char *run_id, long long step, long long ranks)
{
    char h[128];
    int n = snprintf(h, sizeof h, "run_id=%s step=%lld ranks=%lld", run_id, step, ranks);
    return (long long)crc32_of(h, (size_t)n);
}

mpc_ckpt *ckpt_create(const mpc_comm *c, const char *path, const mpc_scene *sc, long step, long goal,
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
    snprintf(ckpt_writing, sizeof ckpt_writing, "%s", ck->tmp);
    char *fp = mpc_malloc(65536);
    if (scene_fingerprint(sc, fp, 65536))
        MPC_DIE("scene fingerprint too long");
    h5io_attr_string(ck->file, "format", FORMAT);
    h5io_attr_string(ck->file, "fingerprint", fp);
    h5io_attr_string(ck->file, "generator", generator);
    h5io_attr_string(ck->file, "run_id", run_id);
    h5io_attr_llong(ck->file, "step", step);
    h5io_attr_llong(ck->file, "steps", goal);
    h5io_attr_llong(ck->file, "ranks", c->size);
    h5io_attr_llong(ck->file, "seed", sc->seed);
    h5io_attr_llong(ck->file, "header_crc32", header_crc(run_id, step, c->size));
    free(fp);
    return ck;
}

static void close_group(mpc_ckpt *ck)
{
    if (ck->group >= 0)
        H5Gclose(ck->group);
    ck->group = -1;
    for (int k = 0; k < ck->nverify; k++) {
        free(ck->verify[k].bounds);
        free(ck->verify[k].crc);
    }
    ck->nverify = 0;
}

void ckpt_fault_exit(const mpc_comm *c, void (*cleanup)(void))
{
    char file[600] = "", what[1000] = "", line[2400];
    int kind = h5io_fault(file, sizeof file, what, sizeof what);
    /* the lowest rank that failed speaks for all */
    int speaker = kind ? c->size - c->rank : 0;
    comm_max_int(c, &speaker, 1);
    speaker = c->size - speaker;
    if (c->rank == 0 && ckpt_writing[0])
        remove(ckpt_writing);
    char last[800];
    if (ckpt_last_step >= 0)
        snprintf(last, sizeof last, "the last complete checkpoint is %s at step %ld", ckpt_last_path,
                 ckpt_last_step);
    else
        snprintf(last, sizeof last, "no checkpoint was completed");
    if (c->rank == speaker) {
        if (kind == 2) {
            char dir[600];
            h5io_directory(file, dir, sizeof dir);
            snprintf(line, sizeof line, "no space left on %s writing %s; %s", dir, file, last);
        } else {
            snprintf(line, sizeof line, "cannot write %s (%s); %s", file, what, last);
        }
        fprintf(stderr, "mpcves: error: %s\n", line);
        fflush(stderr);
    }
    /* A file still open here is one whose close failed (its flush found the disk full): HDF5
     * 1.10 crashes closing it again, also inside MPI_Finalize, so the ranks leave without it
     * (every rank has reported and stopped writing). */
    int stuck = H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_FILE) > 0;
    if (cleanup)
        cleanup();
    comm_max_int(c, &stuck, 1);
    if (stuck)
        comm_exit_now(c, c->rank == speaker ? line : NULL);
    comm_exit_failure(c, c->rank == speaker ? line : NULL);
}

int ckpt_commit(mpc_ckpt **ckp)
{
    mpc_ckpt *ck = *ckp;
    const mpc_comm *c = ck->comm;
    close_group(ck);
    if (comm_any(c, h5io_failed())) {
        /* emptied first, so that the close's flush finds room and the library stays whole */
        if (c->rank == 0 && truncate(ck->tmp, 0) != 0)
            (void)0; /* then the close fails too, and ckpt_fault_exit leaves without it */
        comm_barrier(c);
        H5Fclose(ck->file);
    } else {
        H5IO_CHECK(ck->file, H5Fclose(ck->file));
    }
    if (comm_any(c, h5io_failed())) { /* the .tmp is removed by ckpt_fault_exit */
        free(ck);
        *ckp = NULL;
        return -1;
    }
    /* The test suite sets this to show that a write cut short leaves the previous checkpoint. */
    if (getenv("MPCVES_TEST_DIE_BEFORE_RENAME")) {
        if (c->rank == 0)
            fprintf(stderr, "mpcves: test: stopping between the checkpoint write and the rename\n");
        MPI_Abort(c->comm, 9);
    }
    int failed = c->rank == 0 && h5io_replace(ck->tmp, ck->path) != 0;
    if (comm_any(c, failed)) {
        if (c->rank == 0)
            remove(ck->tmp);
        comm_fail_all(c, "cannot rename %s to %s", ck->tmp, ck->path);
    }
    snprintf(ckpt_last_path, sizeof ckpt_last_path, "%s", ck->path);
    ckpt_last_step = ck->step;
    ckpt_writing[0] = '\0';
    free(ck);
    *ckp = NULL;
    return 0;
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
        char diff[1200], msg[2200];
        first_difference(theirs ? theirs : "", ours, diff, sizeof diff);
        /* vesicle.eta_out = REF.h5 sets the wall's speed from that file's eta_out */
        int from_reference = sc->eta_out_file[0] && strstr(diff, "walls.velocity=");
        snprintf(msg, sizeof msg, "comes from another scene (%s)%s%s%s", diff,
                 from_reference ? "; the wall velocity follows from vesicle.eta_out = " : "",
                 from_reference ? sc->eta_out_file : "",
                 from_reference ? ", which now holds another eta_out: restart with the reference "
                                  "file the run started with" : "");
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
    long long step = 0, ranks = 0;
    if (h5io_read_attr_llong(ck->file, "step", &step) ||
        h5io_read_attr_llong(ck->file, "ranks", &ranks) || ranks < 1 || ranks > 1 << 24 || step < 0)
        ckpt_refuse(ck, "has no valid step or ranks attribute");
    long long crc = -1;
    if (h5io_read_attr_llong(ck->file, "header_crc32", &crc) || crc != header_crc(id, step, ranks))
        ckpt_refuse(ck, "fails the checksum of its run_id, step and ranks attributes (damaged, or "
                        "written by an mpcves before the checksum); restart from a sound checkpoint "
                        "or run from the start");
    if (step > sc->steps) {
        char msg[200];
        snprintf(msg, sizeof msg, "is at step %lld, beyond run.steps = %ld; raise run.steps", step,
                 sc->steps);
        ckpt_refuse(ck, msg);
    }
    free(id);
    ck->step = (long)step;
    ck->ranks = (int)ranks;
    snprintf(ckpt_last_path, sizeof ckpt_last_path, "%s", path);
    ckpt_last_step = ck->step;
    return ck;
}

void ckpt_close(mpc_ckpt **ckp)
{
    mpc_ckpt *ck = *ckp;
    close_group(ck);
    free(ck->verify);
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
    snprintf(ck->section, sizeof ck->section, "%s", name);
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

/* NAME_crc32: the checksums of the nblocks blocks, the same array on every rank. */
static void put_crc(mpc_ckpt *ck, const char *name, int nblocks, const long long *crc)
{
    char crc_name[160];
    snprintf(crc_name, sizeof crc_name, "%s_crc32", name);
    hsize_t dr = (hsize_t)nblocks, zero = 0;
    h5io_write_block(ck->group, crc_name, H5T_NATIVE_LLONG, 1, &dr, &zero,
                     ck->comm->rank == 0 ? &dr : NULL, crc);
}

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
    comm_allgather_ll(c, (long long)crc32_of(data, n * type_size(t)), counts);
    put_crc(ck, name, c->size, counts);
    free(counts);
}

void ckpt_put_rows(mpc_ckpt *ck, const char *name, mpc_ckpt_type t, size_t n, const void *data)
{
    const mpc_comm *c = ck->comm;
    hsize_t dims[2] = {(hsize_t)c->size, (hsize_t)n}, start[2] = {(hsize_t)c->rank, 0},
            count[2] = {1, (hsize_t)n};
    h5io_write_block(ck->group, name, h5type(t), 2, dims, start, count, data);
    long long *crc = mpc_malloc((size_t)c->size * sizeof *crc);
    comm_allgather_ll(c, (long long)crc32_of(data, n * type_size(t)), crc);
    put_crc(ck, name, c->size, crc);
    free(crc);
}

void ckpt_put_root(mpc_ckpt *ck, const char *name, mpc_ckpt_type t, size_t n, const void *data)
{
    const mpc_comm *c = ck->comm;
    long long len = (long long)n; /* every rank creates the same dataset */
    comm_bcast(c, &len, sizeof len, 0);
    hsize_t dims = (hsize_t)len, zero = 0;
    h5io_write_block(ck->group, name, h5type(t), 1, &dims, &zero, c->rank == 0 ? &dims : NULL, data);
    long long crc = c->rank == 0 ? (long long)crc32_of(data, n * type_size(t)) : 0;
    put_crc(ck, name, 1, &crc);
}

/* ---- reading ---- */

/* A reader result beside h5io's: a block whose CRC-32 differs from the stored one. */
#define CKPT_BAD_CRC (-4)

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
    else if (worst == -CKPT_BAD_CRC)
        snprintf(msg, sizeof msg,
                 "dataset %s/%s fails its checksum (changed or damaged after it was written)",
                 ck->section, name);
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
        bad |= counts[k] < 0 || counts[k] > (1LL << 40); /* and the sum cannot overflow */
        total += bad ? 0 : counts[k];
    }
    if (bad || (hsize_t)total != length(ck, name)) {
        char msg[300];
        snprintf(msg, sizeof msg, "the counts of %s do not add up to its length", name);
        ckpt_refuse(ck, msg);
    }
}

/* NAME_crc32 of nblocks entries into crc, on every rank (refused if missing or misshapen). */
static void read_crc(mpc_ckpt *ck, const char *name, int nblocks, long long *crc)
{
    char crc_name[160];
    snprintf(crc_name, sizeof crc_name, "%s_crc32", name);
    hsize_t dr = (hsize_t)nblocks, zero = 0;
    check_read(ck, crc_name,
               h5io_read_block(ck->group, crc_name, H5T_NATIVE_LLONG, 1, &dr, &zero, &dr, crc));
}

/* The verifier of dataset name in this section, set up on first use (collective: every rank
 * reads a dataset with the same calls): a CONCAT dataset's blocks from its counts, else one. */
static ckpt_verifier *verifier(mpc_ckpt *ck, const char *name)
{
    for (int k = 0; k < ck->nverify; k++)
        if (!strcmp(ck->verify[k].name, name))
            return &ck->verify[k];
    if (ck->nverify == ck->verify_capacity) {
        ck->verify_capacity = 2 * ck->verify_capacity + 8;
        ck->verify = mpc_realloc(ck->verify, (size_t)ck->verify_capacity * sizeof *ck->verify);
    }
    ckpt_verifier *v = &ck->verify[ck->nverify++];
    memset(v, 0, sizeof *v);
    snprintf(v->name, sizeof v->name, "%s", name);
    char counts_name[160];
    snprintf(counts_name, sizeof counts_name, "%s_counts", name);
    hsize_t nc;
    const int concat = h5io_dataset_length(ck->group, counts_name, &nc) == 0;
    v->nblocks = concat ? ck->ranks : 1;
    v->bounds = mpc_calloc((size_t)v->nblocks + 1, sizeof *v->bounds);
    v->crc = mpc_malloc((size_t)v->nblocks * sizeof *v->crc);
    if (concat) {
        ckpt_concat_counts(ck, name, v->bounds + 1);
        for (int k = 0; k < v->nblocks; k++)
            v->bounds[k + 1] += v->bounds[k];
    } else {
        v->bounds[1] = (long long)length(ck, name);
    }
    read_crc(ck, name, v->nblocks, v->crc);
    v->block = v->nblocks;
    return v;
}

/* Feeds items [start, start + n) (of esz bytes) to the verifier: 0, or CKPT_BAD_CRC when a block
 * it completes differs. A read that starts inside a block it has not followed is not checked (no
 * caller makes one). */
static int verify(ckpt_verifier *v, long long start, size_t n, const void *data, size_t esz)
{
    if (v->block == v->nblocks || v->next != start) {
        int b = 0;
        while (b < v->nblocks && v->bounds[b] < start)
            b++;
        if (b == v->nblocks || v->bounds[b] != start)
            return 0;
        v->block = b;
        v->run = ~0u;
        v->next = start;
    }
    const unsigned char *p = data;
    long long left = (long long)n;
    int bad = 0;
    for (;;) {
        while (v->block < v->nblocks && v->next == v->bounds[v->block + 1]) {
            bad |= (long long)(~v->run & 0xffffffffu) != v->crc[v->block];
            v->block++;
            v->run = ~0u;
        }
        if (!left || v->block == v->nblocks)
            break;
        long long take = v->bounds[v->block + 1] - v->next;
        take = take < left ? take : left;
        v->run = crc32_update(v->run, p, (size_t)take * esz);
        p += (size_t)take * esz;
        left -= take;
        v->next += take;
    }
    return bad ? CKPT_BAD_CRC : 0;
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
    ckpt_verifier *v = verifier(ck, name);
    int rc = h5io_read_block(ck->group, name, h5type(t), 1, &dims, &st, &cnt, data);
    if (rc == 0 && n)
        rc = verify(v, (long long)start, n, data, type_size(t));
    check_read(ck, name, rc);
}

void ckpt_get_row(mpc_ckpt *ck, const char *name, mpc_ckpt_type t, int row, size_t n, void *data)
{
    hsize_t dims[2] = {(hsize_t)ck->ranks, (hsize_t)n}, start[2] = {(hsize_t)row, 0},
            count[2] = {1, (hsize_t)n};
    long long *crc = mpc_malloc((size_t)ck->ranks * sizeof *crc);
    read_crc(ck, name, ck->ranks, crc);
    int rc = h5io_read_block(ck->group, name, h5type(t), 2, dims, start, data ? count : NULL, data);
    if (rc == 0 && data && (long long)crc32_of(data, n * type_size(t)) != crc[row])
        rc = CKPT_BAD_CRC;
    free(crc);
    check_read(ck, name, rc);
}

size_t ckpt_root_length(mpc_ckpt *ck, const char *name) { return (size_t)length(ck, name); }

int ckpt_has(mpc_ckpt *ck, const char *name)
{
    hsize_t n;
    int missing = h5io_dataset_length(ck->group, name, &n) == H5IO_MISSING;
    comm_max_int(ck->comm, &missing, 1);
    return !missing;
}

void ckpt_get_root(mpc_ckpt *ck, const char *name, mpc_ckpt_type t, size_t n, void *data)
{
    hsize_t dims = (hsize_t)n, zero = 0;
    long long crc;
    read_crc(ck, name, 1, &crc);
    int rc = h5io_read_block(ck->group, name, h5type(t), 1, &dims, &zero, &dims, data);
    if (rc == 0 && (long long)crc32_of(data, n * type_size(t)) != crc)
        rc = CKPT_BAD_CRC;
    check_read(ck, name, rc);
}
