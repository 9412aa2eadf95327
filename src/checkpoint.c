#include "checkpoint.h"

#include <hdf5.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"

#define FORMAT "mpcves-checkpoint-1"
#define CHECK(x)                                                                                   \
    do {                                                                                           \
        if ((x) < 0)                                                                               \
            MPC_DIE("HDF5 call failed in a checkpoint: %s", #x);                                   \
    } while (0)

/* Per-rank accumulators, packed: dp_window (4), dp_total (4), tsum (2), events (1), profiles. */
static int acc_len(const mpc_sim *s) { return 11 + 2 * s->sc.cells_y; }

static void pack_acc(const mpc_sim *s, double *a)
{
    const double v[11] = {s->dp_window.bottom[0], s->dp_window.bottom[1], s->dp_window.top[0],
                          s->dp_window.top[1],    s->dp_total.bottom[0],  s->dp_total.bottom[1],
                          s->dp_total.top[0],     s->dp_total.top[1],     s->tsum.thermal_energy,
                          s->tsum.dof,            s->sc.has_vesicle ? (double)s->ves.events : 0};
    memcpy(a, v, sizeof v);
    memcpy(a + 11, s->prof_mass, (size_t)s->sc.cells_y * sizeof(double));
    memcpy(a + 11 + s->sc.cells_y, s->prof_mom, (size_t)s->sc.cells_y * sizeof(double));
}

static void add_acc(mpc_sim *s, const double *a)
{
    s->dp_window.bottom[0] += a[0];
    s->dp_window.bottom[1] += a[1];
    s->dp_window.top[0] += a[2];
    s->dp_window.top[1] += a[3];
    s->dp_total.bottom[0] += a[4];
    s->dp_total.bottom[1] += a[5];
    s->dp_total.top[0] += a[6];
    s->dp_total.top[1] += a[7];
    s->tsum.thermal_energy += a[8];
    s->tsum.dof += a[9];
    if (s->sc.has_vesicle)
        s->ves.events += (long long)a[10];
    for (int j = 0; j < s->sc.cells_y; j++) {
        s->prof_mass[j] += a[11 + j];
        s->prof_mom[j] += a[11 + s->sc.cells_y + j];
    }
}

/* How many series root_series lists (the capacity its arrays need). */
static int root_series_count(const mpc_sim *s)
{
    return 7 + (s->sc.has_vesicle ? 9 + s->nmodes + 1 : 0);
}

/* The series rank 0 keeps, by name, in a fixed order. */
static int root_series(mpc_sim *s, mpc_series **list, char names[][32])
{
    int n = 0;
#define ADD(ptr, nm)                                                                               \
    do {                                                                                           \
        list[n] = (ptr);                                                                           \
        snprintf(names[n], 32, "%s", nm);                                                          \
        n++;                                                                                       \
    } while (0)
    ADD(&s->eta, "eta");
    ADD(&s->stress[0], "stress_bottom");
    ADD(&s->stress[1], "stress_top");
    ADD(&s->temperature, "temperature");
    ADD(&s->curvature, "curvature");
    ADD(&s->slope, "slope");
    ADD(&s->profiles, "profiles");
    if (s->sc.has_vesicle) {
        ADD(&s->eta_i, "eta_intrinsic");
        ADD(&s->theta, "inclination");
        ADD(&s->asph, "asphericity");
        ADD(&s->ycm, "ycm");
        ADD(&s->mem_t, "membrane_temperature");
        ADD(&s->bond_var, "bond_variance");
        ADD(&s->area, "area");
        ADD(&s->length, "length");
        ADD(&s->radius, "radius");
        for (int q = 0; q <= s->nmodes; q++) {
            char nm[32];
            snprintf(nm, sizeof nm, "mode_%d", q);
            ADD(&s->mode_series[q], nm);
        }
    }
#undef ADD
    if (n != root_series_count(s))
        MPC_DIE("checkpoint series count %d != %d (root_series_count out of date)", n,
                root_series_count(s));
    return n;
}

#define NSCALARS 8
static void pack_scalars(const mpc_sim *s, double *v)
{
    double a[NSCALARS] = {(double)s->n_start,    s->p_start[0],       s->p_start[1],
                          s->total_mass,         (double)s->leaks_max, s->radius_window,
                          (double)s->mode_window_count, (double)s->step};
    memcpy(v, a, sizeof a);
}

/* ---- collective dataset helpers: every rank creates, selected ranks write their part ---- */

static hid_t xfer(void)
{
    hid_t p = H5Pcreate(H5P_DATASET_XFER);
    H5Pset_dxpl_mpio(p, H5FD_MPIO_COLLECTIVE);
    return p;
}

/* Writes a dataset of shape dims (rank nd); this rank contributes the block at start/count, or
 * nothing if count is NULL. */
static void put(hid_t loc, const char *name, hid_t type, int nd, const hsize_t *dims,
                const hsize_t *start, const hsize_t *count, const void *buf)
{
    hid_t fs = H5Screate_simple(nd, dims, NULL);
    hid_t d = H5Dcreate2(loc, name, type, fs, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    CHECK(d);
    hsize_t elements = 1;
    for (int k = 0; k < nd; k++)
        elements *= dims[k];
    if (elements == 0) { /* nothing to write (and HDF5 1.10's collective I/O trips on it) */
        H5Sclose(fs);
        H5Dclose(d);
        return;
    }
    hid_t ms, x = xfer();
    hsize_t zero = 0;
    int empty = !count;
    for (int k = 0; count && k < nd; k++)
        empty |= count[k] == 0;
    if (empty) {
        H5Sselect_none(fs);
        ms = H5Screate_simple(1, &zero, NULL);
        H5Sselect_none(ms);
    } else {
        CHECK(H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, count, NULL));
        ms = H5Screate_simple(nd, count, NULL);
    }
    CHECK(H5Dwrite(d, type, ms, fs, x, empty ? NULL : buf));
    H5Pclose(x);
    H5Sclose(ms);
    H5Sclose(fs);
    H5Dclose(d);
}

static void put_root(hid_t loc, const char *name, hid_t type, int rank, hsize_t n, const void *buf)
{
    hsize_t start = 0;
    put(loc, name, type, 1, &n, &start, rank == 0 ? &n : NULL, buf);
}

static void attr_ll(hid_t loc, const char *name, long long v)
{
    hid_t sp = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(loc, name, H5T_NATIVE_LLONG, sp, H5P_DEFAULT, H5P_DEFAULT);
    CHECK(H5Awrite(a, H5T_NATIVE_LLONG, &v));
    H5Aclose(a);
    H5Sclose(sp);
}

static void attr_str(hid_t loc, const char *name, const char *v)
{
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, strlen(v) + 1);
    hid_t sp = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(loc, name, t, sp, H5P_DEFAULT, H5P_DEFAULT);
    CHECK(H5Awrite(a, t, v));
    H5Aclose(a);
    H5Sclose(sp);
    H5Tclose(t);
}

void checkpoint_write(mpc_sim *s, const char *path)
{
    const int P = s->size, r = s->rank;
    char tmp[600];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    H5Pset_fapl_mpio(fapl, s->comm, MPI_INFO_NULL);
    hid_t f;
    H5E_BEGIN_TRY { f = H5Fcreate(tmp, H5F_ACC_TRUNC, H5P_DEFAULT, fapl); }
    H5E_END_TRY;
    H5Pclose(fapl);
    int bad = f < 0, anybad;
    MPI_Allreduce(&bad, &anybad, 1, MPI_INT, MPI_LOR, s->comm);
    if (anybad)
        mpc_fail_all(s->comm, "cannot create the checkpoint %s; check the directory of run.checkpoint",
                     tmp);

    char *fp = mpc_malloc(65536);
    if (scene_fingerprint(&s->sc, fp, 65536))
        MPC_DIE("scene fingerprint too long");
    attr_str(f, "format", FORMAT);
    attr_str(f, "fingerprint", fp);
    free(fp);
    attr_ll(f, "step", s->step);
    attr_ll(f, "ranks", P);
    attr_ll(f, "seed", s->sc.seed);

    /* Solvent, in rank order. */
    long long n = (long long)s->sol.n, offset = 0, total = 0;
    long long *counts = mpc_malloc((size_t)P * sizeof *counts);
    MPI_Allgather(&n, 1, MPI_LONG_LONG, counts, 1, MPI_LONG_LONG, s->comm);
    for (int k = 0; k < P; k++) {
        if (k < r)
            offset += counts[k];
        total += counts[k];
    }
    hid_t g = H5Gcreate2(f, "solvent", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    put_root(g, "counts", H5T_NATIVE_LLONG, r, (hsize_t)P, counts);
    hsize_t dims = (hsize_t)total, start = (hsize_t)offset, cnt = (hsize_t)n;
    put(g, "x", H5T_NATIVE_DOUBLE, 1, &dims, &start, &cnt, s->sol.x);
    put(g, "y", H5T_NATIVE_DOUBLE, 1, &dims, &start, &cnt, s->sol.y);
    put(g, "vx", H5T_NATIVE_DOUBLE, 1, &dims, &start, &cnt, s->sol.vx);
    put(g, "vy", H5T_NATIVE_DOUBLE, 1, &dims, &start, &cnt, s->sol.vy);
    put(g, "species", H5T_NATIVE_UCHAR, 1, &dims, &start, &cnt, s->sol.species);
    H5Gclose(g);
    free(counts);

    /* Random streams. */
    g = H5Gcreate2(f, "rng", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    hsize_t bytes = gsl_rng_size(s->rng.local);
    hsize_t d2[2] = {(hsize_t)P, bytes}, s2[2] = {(hsize_t)r, 0}, c2[2] = {1, bytes};
    put(g, "local", H5T_NATIVE_UCHAR, 2, d2, s2, c2, gsl_rng_state(s->rng.local));
    put_root(g, "shared", H5T_NATIVE_UCHAR, r, bytes, gsl_rng_state(s->rng.shared));
    H5Gclose(g);

    /* Per-rank accumulators. */
    int K = acc_len(s);
    double *acc = mpc_malloc((size_t)K * sizeof *acc);
    pack_acc(s, acc);
    g = H5Gcreate2(f, "local", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    hsize_t da[2] = {(hsize_t)P, (hsize_t)K}, sa[2] = {(hsize_t)r, 0}, ca[2] = {1, (hsize_t)K};
    put(g, "acc", H5T_NATIVE_DOUBLE, 2, da, sa, ca, acc);
    if (s->have_fields) {
        /* per-rank field window, padded to the widest slab */
        int mine = fields_acc_len(&s->fields), widest;
        MPI_Allreduce(&mine, &widest, 1, MPI_INT, MPI_MAX, s->comm);
        double *fa = mpc_calloc((size_t)widest + 1, sizeof *fa);
        memcpy(fa, s->fields.acc, (size_t)mine * sizeof *fa);
        fa[widest] = (double)s->fields.windows;
        hsize_t df[2] = {(hsize_t)P, (hsize_t)widest + 1}, sf[2] = {(hsize_t)r, 0},
                cf[2] = {1, (hsize_t)widest + 1};
        put(g, "fields", H5T_NATIVE_DOUBLE, 2, df, sf, cf, fa);
        free(fa);
    }
    H5Gclose(g);
    free(acc);

    /* Rank 0's summary state. Lengths are broadcast so that every rank creates the same datasets. */
    g = H5Gcreate2(f, "root", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    double sc[NSCALARS];
    pack_scalars(s, sc);
    put_root(g, "scalars", H5T_NATIVE_DOUBLE, r, NSCALARS, sc);
    int cap = root_series_count(s);
    mpc_series **list = mpc_malloc((size_t)cap * sizeof *list);
    char (*names)[32] = mpc_malloc((size_t)cap * sizeof *names);
    int ns = root_series(s, list, names);
    hid_t gs = H5Gcreate2(g, "series", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    for (int k = 0; k < ns; k++) {
        long long len = (long long)list[k]->n;
        MPI_Bcast(&len, 1, MPI_LONG_LONG, 0, s->comm);
        put_root(gs, names[k], H5T_NATIVE_DOUBLE, r, (hsize_t)len, list[k]->v);
    }
    H5Gclose(gs);
    free(list);
    free(names);
    if (s->sc.has_vesicle)
        put_root(g, "mode_window", H5T_NATIVE_DOUBLE, r, 2 * (hsize_t)(s->nmodes + 1), s->mode_window);
    H5Gclose(g);

    if (s->sc.has_vesicle) {
        const mpc_membrane *m = &s->ves.mem;
        g = H5Gcreate2(f, "membrane", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        const double *arr[6] = {m->x, m->y, m->vx, m->vy, m->fx, m->fy};
        const char *nm[6] = {"x", "y", "vx", "vy", "fx", "fy"};
        for (int k = 0; k < 6; k++)
            put_root(g, nm[k], H5T_NATIVE_DOUBLE, r, (hsize_t)m->n, arr[k]);
        H5Gclose(g);
    }
    CHECK(H5Fclose(f));
    MPI_Barrier(s->comm);
    /* The test suite sets this to show that a write cut short leaves the previous checkpoint. */
    if (getenv("MPCVES_TEST_DIE_BEFORE_RENAME")) {
        if (r == 0)
            fprintf(stderr, "mpcves: test: stopping between the checkpoint write and the rename\n");
        MPI_Abort(s->comm, 9);
    }
    int failed = 0;
    if (r == 0 && rename(tmp, path) != 0)
        failed = 1;
    MPI_Bcast(&failed, 1, MPI_INT, 0, s->comm);
    if (failed)
        mpc_fail_all(s->comm, "cannot rename %s to %s", tmp, path);
}

/* ---- reading ---- */

typedef struct {
    MPI_Comm comm;
    const char *path;
    hid_t f;
} reader;

static void refuse(const reader *rd, const char *what)
{
    mpc_fail_all(rd->comm,
                 "%s: %s; give a checkpoint written by mpcves for this scene (--restart FILE.ckpt.h5)",
                 rd->path, what);
}

/* Collective: every rank sees the same metadata, so every rank refuses together. */
static hid_t open_or_refuse(const reader *rd, const char *name)
{
    hid_t d;
    H5E_BEGIN_TRY { d = H5Dopen2(rd->f, name, H5P_DEFAULT); }
    H5E_END_TRY;
    if (d < 0) {
        char msg[300];
        snprintf(msg, sizeof msg, "no dataset %s (truncated, or not a checkpoint)", name);
        refuse(rd, msg);
    }
    return d;
}

/* Reads count elements at start of dataset name (whole 1D dataset if start/count NULL); checks its
 * size. Every rank must call it (metadata reads are collective-safe; data read independently). */
static void get(const reader *rd, const char *name, hid_t type, int nd, const hsize_t *dims,
                const hsize_t *start, const hsize_t *count, void *buf)
{
    hid_t d = open_or_refuse(rd, name);
    hid_t fs = H5Dget_space(d);
    hsize_t have[3] = {0}, elements = 1;
    int ok = H5Sget_simple_extent_ndims(fs) == nd; /* before reading the extents into have[] */
    if (ok)
        H5Sget_simple_extent_dims(fs, have, NULL);
    for (int k = 0; ok && k < nd; k++) {
        ok = have[k] == dims[k];
        elements *= dims[k];
    }
    if (!ok) {
        char msg[300];
        snprintf(msg, sizeof msg, "dataset %s has the wrong shape for this scene", name);
        refuse(rd, msg);
    }
    if (elements == 0) {
        H5Sclose(fs);
        H5Dclose(d);
        return;
    }
    hsize_t zero = 0;
    int empty = !count;
    for (int k = 0; count && k < nd; k++)
        empty |= count[k] == 0;
    hid_t ms;
    if (empty) {
        H5Sselect_none(fs);
        ms = H5Screate_simple(1, &zero, NULL);
        H5Sselect_none(ms);
    } else {
        H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, count, NULL);
        ms = H5Screate_simple(nd, count, NULL);
    }
    herr_t rc;
    H5E_BEGIN_TRY { rc = H5Dread(d, type, ms, fs, H5P_DEFAULT, empty ? NULL : buf); }
    H5E_END_TRY;
    H5Sclose(ms);
    H5Sclose(fs);
    H5Dclose(d);
    int bad = rc < 0, any;
    MPI_Allreduce(&bad, &any, 1, MPI_INT, MPI_LOR, rd->comm);
    if (any) {
        char msg[300];
        snprintf(msg, sizeof msg, "cannot read %s (truncated file?)", name);
        refuse(rd, msg);
    }
}

static long long dataset_length(const reader *rd, const char *name)
{
    hid_t d = open_or_refuse(rd, name);
    hid_t fs = H5Dget_space(d);
    hsize_t n = 0;
    if (H5Sget_simple_extent_ndims(fs) != 1) {
        char msg[300];
        snprintf(msg, sizeof msg, "dataset %s has the wrong shape", name);
        refuse(rd, msg);
    }
    H5Sget_simple_extent_dims(fs, &n, NULL);
    H5Sclose(fs);
    H5Dclose(d);
    return (long long)n;
}

static int read_attr_ll(hid_t f, const char *name, long long *v)
{
    if (H5Aexists(f, name) <= 0)
        return -1;
    hid_t a = H5Aopen(f, name, H5P_DEFAULT);
    herr_t rc = H5Aread(a, H5T_NATIVE_LLONG, v);
    H5Aclose(a);
    return rc < 0 ? -1 : 0;
}

static char *read_attr_str(hid_t f, const char *name)
{
    if (H5Aexists(f, name) <= 0)
        return NULL;
    hid_t a = H5Aopen(f, name, H5P_DEFAULT), t = H5Aget_type(a);
    size_t n = H5Tget_size(t);
    char *v = mpc_calloc(n + 1, 1);
    hid_t mt = H5Tcopy(H5T_C_S1);
    H5Tset_size(mt, n);
    H5Aread(a, mt, v);
    H5Tclose(mt);
    H5Tclose(t);
    H5Aclose(a);
    return v;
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

void checkpoint_read(mpc_sim *s, const char *path)
{
    reader rd = {.comm = s->comm, .path = path};
    const int P = s->size, r = s->rank;
    hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    H5Pset_fapl_mpio(fapl, s->comm, MPI_INFO_NULL);
    H5E_BEGIN_TRY { rd.f = H5Fopen(path, H5F_ACC_RDONLY, fapl); }
    H5E_END_TRY;
    H5Pclose(fapl);
    int bad = rd.f < 0, any;
    MPI_Allreduce(&bad, &any, 1, MPI_INT, MPI_LOR, s->comm);
    if (any)
        refuse(&rd, "cannot be opened as HDF5 (missing, truncated or another kind of file)");
    char *format = read_attr_str(rd.f, "format");
    if (!format || strcmp(format, FORMAT))
        refuse(&rd, "is not an mpcves checkpoint (no format attribute '" FORMAT "')");
    free(format);
    char *theirs = read_attr_str(rd.f, "fingerprint"), *ours = mpc_malloc(65536);
    scene_fingerprint(&s->sc, ours, 65536);
    if (!theirs || strcmp(theirs, ours)) {
        char diff[1200], msg[1400];
        first_difference(theirs ? theirs : "", ours, diff, sizeof diff);
        snprintf(msg, sizeof msg, "comes from another scene (%s)", diff);
        refuse(&rd, msg);
    }
    free(theirs);
    free(ours);
    long long step = 0, ranks = 0;
    if (read_attr_ll(rd.f, "step", &step) || read_attr_ll(rd.f, "ranks", &ranks) || ranks < 1 ||
        step < 0)
        refuse(&rd, "has no valid step or ranks attribute");
    if (step > s->sc.steps) {
        char msg[200];
        snprintf(msg, sizeof msg, "is at step %lld, beyond run.steps = %ld; raise run.steps", step,
                 s->sc.steps);
        refuse(&rd, msg);
    }
    const int same = ranks == P;

    /* Solvent. */
    long long *counts = mpc_malloc((size_t)ranks * sizeof *counts), total = 0, offset = 0;
    hsize_t dr = (hsize_t)ranks, z = 0;
    get(&rd, "solvent/counts", H5T_NATIVE_LLONG, 1, &dr, &z, &dr, counts);
    for (long long k = 0; k < ranks; k++) {
        if (k < r)
            offset += counts[k];
        total += counts[k];
    }
    hsize_t dims = (hsize_t)total;
    s->sol.n = 0;
    if (same) {
        hsize_t start = (hsize_t)offset, cnt = (hsize_t)counts[r];
        solvent_reserve(&s->sol, cnt);
        get(&rd, "solvent/x", H5T_NATIVE_DOUBLE, 1, &dims, &start, &cnt, s->sol.x);
        get(&rd, "solvent/y", H5T_NATIVE_DOUBLE, 1, &dims, &start, &cnt, s->sol.y);
        get(&rd, "solvent/vx", H5T_NATIVE_DOUBLE, 1, &dims, &start, &cnt, s->sol.vx);
        get(&rd, "solvent/vy", H5T_NATIVE_DOUBLE, 1, &dims, &start, &cnt, s->sol.vy);
        get(&rd, "solvent/species", H5T_NATIVE_UCHAR, 1, &dims, &start, &cnt, s->sol.species);
        s->sol.n = cnt;
    } else {
        /* Another number of ranks: every rank reads the particles in chunks and keeps those in its
         * columns (unshifted); the first step's migration settles the shift. */
        const hsize_t chunk = 1 << 20;
        double *buf = mpc_malloc(4 * chunk * sizeof(double));
        unsigned char *sp = mpc_malloc(chunk);
        for (hsize_t at = 0; at < dims; at += chunk) {
            hsize_t cnt = dims - at < chunk ? dims - at : chunk;
            get(&rd, "solvent/x", H5T_NATIVE_DOUBLE, 1, &dims, &at, &cnt, buf);
            get(&rd, "solvent/y", H5T_NATIVE_DOUBLE, 1, &dims, &at, &cnt, buf + chunk);
            get(&rd, "solvent/vx", H5T_NATIVE_DOUBLE, 1, &dims, &at, &cnt, buf + 2 * chunk);
            get(&rd, "solvent/vy", H5T_NATIVE_DOUBLE, 1, &dims, &at, &cnt, buf + 3 * chunk);
            get(&rd, "solvent/species", H5T_NATIVE_UCHAR, 1, &dims, &at, &cnt, sp);
            for (hsize_t i = 0; i < cnt; i++) {
                int col = (int)buf[i];
                if (col >= s->dom.col0 && col < s->dom.col0 + s->dom.ncols)
                    solvent_append(&s->sol, buf[i], buf[chunk + i], buf[2 * chunk + i],
                                   buf[3 * chunk + i], sp[i]);
            }
        }
        free(buf);
        free(sp);
    }
    free(counts);

    /* Random streams: restored on the same ranks, reseeded (from seed and step) otherwise. */
    hsize_t bytes = gsl_rng_size(s->rng.local);
    if (same) {
        hsize_t d2[2] = {(hsize_t)P, bytes}, s2[2] = {(hsize_t)r, 0}, c2[2] = {1, bytes};
        get(&rd, "rng/local", H5T_NATIVE_UCHAR, 2, d2, s2, c2, gsl_rng_state(s->rng.local));
        get(&rd, "rng/shared", H5T_NATIVE_UCHAR, 1, &bytes, &z, &bytes, gsl_rng_state(s->rng.shared));
    } else {
        rng_destroy(&s->rng);
        rng_init(&s->rng, (unsigned long)s->sc.seed ^ (unsigned long)(step * 2654435761ULL), r);
    }

    /* Accumulators: each rank its own; on other ranks all go to rank 0 (they are sums). */
    int K = acc_len(s);
    double *acc = mpc_malloc((size_t)K * sizeof *acc);
    memset(&s->dp_window, 0, sizeof s->dp_window);
    memset(&s->dp_total, 0, sizeof s->dp_total);
    memset(&s->tsum, 0, sizeof s->tsum);
    memset(s->prof_mass, 0, (size_t)s->sc.cells_y * sizeof(double));
    memset(s->prof_mom, 0, (size_t)s->sc.cells_y * sizeof(double));
    if (s->sc.has_vesicle)
        s->ves.events = 0;
    hsize_t da[2] = {(hsize_t)ranks, (hsize_t)K}, ca[2] = {1, (hsize_t)K};
    for (long long k = 0; k < ranks; k++) {
        int mine = same ? k == r : r == 0;
        hsize_t sa[2] = {(hsize_t)k, 0};
        get(&rd, "local/acc", H5T_NATIVE_DOUBLE, 2, da, sa, mine ? ca : NULL, acc);
        if (mine)
            add_acc(s, acc);
    }
    free(acc);

    if (s->have_fields) {
        /* the fields file continues at the checkpoint's slice; its window is restored on the same
         * ranks and restarted otherwise */
        fields_close(&s->fields);
        fields_open(&s->fields, &s->sc, &s->dom, s->fields_file, (long)(step / s->sc.fields_every));
        int mine = fields_acc_len(&s->fields), widest;
        MPI_Allreduce(&mine, &widest, 1, MPI_INT, MPI_MAX, s->comm);
        if (same) {
            double *fa = mpc_malloc(((size_t)widest + 1) * sizeof *fa);
            hsize_t df[2] = {(hsize_t)P, (hsize_t)widest + 1}, sf[2] = {(hsize_t)r, 0},
                    cf[2] = {1, (hsize_t)widest + 1};
            get(&rd, "local/fields", H5T_NATIVE_DOUBLE, 2, df, sf, cf, fa);
            memcpy(s->fields.acc, fa, (size_t)mine * sizeof *fa);
            s->fields.windows = (long)fa[widest];
            free(fa);
        }
    }

    /* Rank 0's summary state (every rank reads the scalars). */
    double sc[NSCALARS];
    hsize_t nsc = NSCALARS;
    get(&rd, "root/scalars", H5T_NATIVE_DOUBLE, 1, &nsc, &z, &nsc, sc);
    s->n_start = (long long)sc[0];
    s->p_start[0] = sc[1];
    s->p_start[1] = sc[2];
    s->total_mass = sc[3];
    s->leaks_max = (long long)sc[4];
    s->radius_window = sc[5];
    s->mode_window_count = (long)sc[6];
    s->step = (long)sc[7];
    int cap = root_series_count(s);
    mpc_series **list = mpc_malloc((size_t)cap * sizeof *list);
    char (*names)[32] = mpc_malloc((size_t)cap * sizeof *names);
    int ns = root_series(s, list, names);
    for (int k = 0; k < ns; k++) {
        char full[64];
        snprintf(full, sizeof full, "root/series/%.31s", names[k]);
        hsize_t len = (hsize_t)dataset_length(&rd, full);
        double *v = mpc_malloc((len ? len : 1) * sizeof *v);
        get(&rd, full, H5T_NATIVE_DOUBLE, 1, &len, &z, r == 0 ? &len : NULL, v);
        list[k]->n = 0;
        for (hsize_t i = 0; r == 0 && i < len; i++)
            series_push(list[k], v[i]);
        free(v);
    }
    free(list);
    free(names);
    if (s->sc.has_vesicle) {
        hsize_t nm = 2 * (hsize_t)(s->nmodes + 1), nb = (hsize_t)s->sc.beads;
        get(&rd, "root/mode_window", H5T_NATIVE_DOUBLE, 1, &nm, &z, &nm, s->mode_window);
        mpc_membrane *m = &s->ves.mem;
        double *arr[6] = {m->x, m->y, m->vx, m->vy, m->fx, m->fy};
        const char *nmv[6] = {"membrane/x", "membrane/y", "membrane/vx", "membrane/vy", "membrane/fx",
                              "membrane/fy"};
        for (int k = 0; k < 6; k++)
            get(&rd, nmv[k], H5T_NATIVE_DOUBLE, 1, &nb, &z, &nb, arr[k]);
        vesicle_share(&s->ves);
    }
    H5Fclose(rd.f);
    if (r == 0 && s->verbose)
        printf("restarted from %s at step %lld%s\n", path, step,
               same ? " (same ranks: the run continues bitwise)"
                    : "; written on another number of ranks: particles redistributed and random "
                      "streams reseeded, so the continuation is statistically, not bitwise, the same");
}
