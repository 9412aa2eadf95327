/* h5io.c — the HDF5 helpers of h5io.h.
 *
 * Why it is over 400 lines: one place for every HDF5 call pattern the three HDF5 modules share
 * (attributes, series, collective blocks, write-fault recording), as issue 7 asked.
 */
#include "h5io.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include "error.h"

/* As H5IO_CHECK, with the name of the object that loc is the parent of. */
#define CHECK(loc, name, call) h5io_check_at((call), (loc), (name), #call, __FILE__, __LINE__)

/* The first HDF5 failure of this process: writers record it and go on (see h5io.h). */
static struct {
    int failed, no_space, err;
    char file[512], what[800];
} h5io_first;

static herr_t h5io_stack_no_space(unsigned n, const H5E_error2_t *e, void *found)
{
    if (e->desc && (strstr(e->desc, "No space left") || strstr(e->desc, "errno = 28")))
        *(int *)found = 1;
    return 0;
}

/* Whether the directory of path has (almost) no room left: some drivers (MPI-IO) do not pass
 * ENOSPC on. */
static int h5io_directory_full(const char *path)
{
    char dir[512];
    h5io_directory(path, dir, sizeof dir);
    struct statvfs st;
    return statvfs(dir, &st) == 0 && (double)st.f_bavail * (double)st.f_frsize < 262144.0;
}

hid_t h5io_check_at(hid_t rc, hid_t loc, const char *object, const char *call, const char *file,
                    int line)
{
    if (rc >= 0)
        return rc;
    int err = errno, stack_says = 0;
    if (h5io_first.failed)
        return rc;
    /* the stack first: the calls below clear it */
    H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, h5io_stack_no_space, &stack_says);
    char path[512] = "", where[512] = "";
    ssize_t np, nw;
    H5E_BEGIN_TRY
    {
        np = H5Fget_name(loc, path, sizeof path);
        nw = H5Iget_name(loc, where, sizeof where);
    }
    H5E_END_TRY;
    if (np < 0) /* loc is no file object (a property list, say) */
        path[0] = '\0';
    if (nw <= 0)
        where[0] = '\0';
    size_t n = strlen(where);
    h5io_first.failed = 1;
    h5io_first.err = err;
    h5io_first.no_space = err == ENOSPC || stack_says || (np > 0 && h5io_directory_full(path));
    snprintf(h5io_first.file, sizeof h5io_first.file, "%s", np > 0 ? path : "an HDF5 file");
    snprintf(h5io_first.what, sizeof h5io_first.what, "%s%s%s: %s at %s:%d", where,
             object && n && where[n - 1] != '/' ? "/" : "", object ? object : "", call, file, line);
    return rc;
}

int h5io_failed(void) { return h5io_first.failed; }

int h5io_fault(char *file, size_t flen, char *what, size_t wlen)
{
    if (!h5io_first.failed)
        return 0;
    snprintf(file, flen, "%s", h5io_first.file);
    snprintf(what, wlen, "%s%s%s", h5io_first.what, h5io_first.err ? ": " : "",
             h5io_first.err ? strerror(h5io_first.err) : "");
    return h5io_first.no_space ? 2 : 1;
}

/* ---- attributes ---- */

static void attr(hid_t loc, const char *name, hid_t type, hid_t space, const void *buf)
{
    hid_t a = CHECK(loc, name, H5Acreate2(loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT));
    CHECK(loc, name, H5Awrite(a, type, buf));
    H5Aclose(a);
    H5Sclose(space);
}

static hid_t scalar(hid_t loc, const char *name) { return CHECK(loc, name, H5Screate(H5S_SCALAR)); }

static hid_t vector(hid_t loc, const char *name, int n)
{
    hsize_t len = (hsize_t)n;
    return CHECK(loc, name, H5Screate_simple(1, &len, NULL));
}

static hid_t string_type(hid_t loc, const char *name, size_t size)
{
    hid_t t = CHECK(loc, name, H5Tcopy(H5T_C_S1));
    CHECK(loc, name, H5Tset_size(t, size));
    return t;
}

void h5io_attr_int(hid_t loc, const char *name, int value)
{
    attr(loc, name, H5T_NATIVE_INT, scalar(loc, name), &value);
}

void h5io_attr_llong(hid_t loc, const char *name, long long value)
{
    attr(loc, name, H5T_NATIVE_LLONG, scalar(loc, name), &value);
}

void h5io_attr_double(hid_t loc, const char *name, double value)
{
    attr(loc, name, H5T_NATIVE_DOUBLE, scalar(loc, name), &value);
}

void h5io_attr_string(hid_t loc, const char *name, const char *value)
{
    hid_t t = string_type(loc, name, strlen(value) + 1);
    attr(loc, name, t, scalar(loc, name), value);
    H5Tclose(t);
}

void h5io_attr_bool(hid_t loc, const char *name, int value)
{
    hid_t t = CHECK(loc, name, H5Tenum_create(H5T_NATIVE_SCHAR));
    const signed char no = 0, yes = 1, v = value ? 1 : 0;
    CHECK(loc, name, H5Tenum_insert(t, "FALSE", &no));
    CHECK(loc, name, H5Tenum_insert(t, "TRUE", &yes));
    attr(loc, name, t, scalar(loc, name), &v);
    H5Tclose(t);
}

void h5io_attr_reference(hid_t loc, const char *name, const char *target)
{
    hobj_ref_t ref;
    CHECK(loc, target, H5Rcreate(&ref, loc, target, H5R_OBJECT, -1));
    attr(loc, name, H5T_STD_REF_OBJ, scalar(loc, name), &ref);
}

void h5io_attr_vlstring(hid_t loc, const char *name, const char *value)
{
    hid_t t = CHECK(loc, name, H5Tcopy(H5T_C_S1));
    CHECK(loc, name, H5Tset_size(t, H5T_VARIABLE));
    attr(loc, name, t, scalar(loc, name), &value);
    H5Tclose(t);
}

void h5io_attr_int_array(hid_t loc, const char *name, int n, const int *values)
{
    attr(loc, name, H5T_NATIVE_INT, vector(loc, name, n), values);
}

void h5io_attr_string_array(hid_t loc, const char *name, int n, const char *const *values)
{
    size_t width = 1;
    for (int i = 0; i < n; i++)
        if (strlen(values[i]) + 1 > width)
            width = strlen(values[i]) + 1;
    char *buf = mpc_calloc((size_t)n * width, 1); /* NUL-padded to the common width */
    for (int i = 0; i < n; i++)
        memcpy(buf + (size_t)i * width, values[i], strlen(values[i]));
    hid_t t = string_type(loc, name, width);
    attr(loc, name, t, vector(loc, name, n), buf);
    H5Tclose(t);
    free(buf);
}

/* A scalar attribute read as the native type. */
static int read_attr_scalar(hid_t loc, const char *name, hid_t type, void *value)
{
    int rc = H5IO_MISSING;
    H5E_BEGIN_TRY
    {
        if (H5Aexists(loc, name) > 0) {
            hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
            rc = a >= 0 && H5Aread(a, type, value) >= 0 ? 0 : H5IO_READ;
            H5Aclose(a);
        }
    }
    H5E_END_TRY;
    return rc;
}

int h5io_read_attr_llong(hid_t loc, const char *name, long long *value)
{
    return read_attr_scalar(loc, name, H5T_NATIVE_LLONG, value);
}

int h5io_read_attr_double(hid_t loc, const char *name, double *value)
{
    return read_attr_scalar(loc, name, H5T_NATIVE_DOUBLE, value);
}

int h5io_read_attr_string(hid_t loc, const char *name, char **value)
{
    int rc = H5IO_MISSING;
    *value = NULL;
    H5E_BEGIN_TRY
    {
        if (H5Aexists(loc, name) > 0) {
            rc = H5IO_READ;
            hid_t a = H5Aopen(loc, name, H5P_DEFAULT), t = H5Aget_type(a), mt = H5Tcopy(H5T_C_S1);
            size_t n = H5Tget_size(t); /* 0 if t is invalid */
            if (n && H5Tset_size(mt, n) >= 0) {
                char *v = mpc_calloc(n + 1, 1);
                if (H5Aread(a, mt, v) >= 0) {
                    *value = v;
                    rc = 0;
                } else {
                    free(v);
                }
            }
            H5Tclose(mt);
            H5Tclose(t);
            H5Aclose(a);
        }
    }
    H5E_END_TRY;
    return rc;
}

/* ---- groups and whole datasets ---- */

hid_t h5io_group(hid_t loc, const char *name)
{
    htri_t exists;
    H5E_BEGIN_TRY { exists = H5Lexists(loc, name, H5P_DEFAULT); }
    H5E_END_TRY;
    if (exists > 0)
        return CHECK(loc, name, H5Gopen2(loc, name, H5P_DEFAULT));
    return CHECK(loc, name, H5Gcreate2(loc, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
}

void h5io_dataset_string(hid_t loc, const char *name, const char *value)
{
    hid_t t = string_type(loc, name, strlen(value) + 1), space = scalar(loc, name);
    hid_t d = CHECK(loc, name, H5Dcreate2(loc, name, t, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    CHECK(loc, name, H5Dwrite(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, value));
    H5Dclose(d);
    H5Sclose(space);
    H5Tclose(t);
}

hid_t h5io_dataset(hid_t loc, const char *name, hid_t type, int nd, const hsize_t *dims,
                   const void *buf)
{
    hid_t space = CHECK(loc, name, H5Screate_simple(nd, dims, NULL));
    hid_t d = CHECK(loc, name, H5Dcreate2(loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    CHECK(loc, name, H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf));
    H5Sclose(space);
    return d;
}

void h5io_virtual_row(hid_t loc, const char *name, const char *source, hsize_t d1, hsize_t d2,
                      hsize_t row)
{
    const hsize_t vdims[2] = {d1, d2}, sdims[3] = {row + 1, d1, d2}, start[3] = {row, 0, 0},
                  count[3] = {1, d1, d2};
    hid_t vs = CHECK(loc, name, H5Screate_simple(2, vdims, NULL));
    hid_t ss = CHECK(loc, name, H5Screate_simple(3, sdims, NULL));
    CHECK(loc, name, H5Sselect_hyperslab(ss, H5S_SELECT_SET, start, NULL, count, NULL));
    hid_t dcpl = CHECK(loc, name, H5Pcreate(H5P_DATASET_CREATE));
    CHECK(loc, name, H5Pset_virtual(dcpl, vs, ".", source, ss)); /* ".": this file */
    hid_t d = CHECK(loc, name, H5Dcreate2(loc, name, H5T_NATIVE_FLOAT, vs, H5P_DEFAULT, dcpl, H5P_DEFAULT));
    H5Dclose(d);
    H5Pclose(dcpl);
    H5Sclose(ss);
    H5Sclose(vs);
}

void h5io_unlink(hid_t loc, const char *name)
{
    htri_t exists;
    H5E_BEGIN_TRY { exists = H5Lexists(loc, name, H5P_DEFAULT); }
    H5E_END_TRY;
    if (exists > 0)
        CHECK(loc, name, H5Ldelete(loc, name, H5P_DEFAULT));
}

/* ---- selections shared by the series and the blocks ---- */

static hsize_t elements(int nd, const hsize_t *dims)
{
    hsize_t n = 1;
    for (int k = 0; k < nd; k++)
        n *= dims[k];
    return n;
}

/* Selects the block start/count of the file space fs, or nothing when count is NULL or has a zero
 * (*empty says which), and returns the matching memory space; negative if HDF5 fails. */
static hid_t select_block(hid_t fs, int nd, const hsize_t *start, const hsize_t *count, int *empty)
{
    *empty = !count || !elements(nd, count);
    if (!*empty) {
        if (H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, count, NULL) < 0)
            return -1;
        return H5Screate_simple(nd, count, NULL);
    }
    const hsize_t zero = 0;
    hid_t ms = H5Screate_simple(1, &zero, NULL);
    if (ms >= 0 && (H5Sselect_none(fs) < 0 || H5Sselect_none(ms) < 0)) {
        H5Sclose(ms);
        return -1;
    }
    return ms;
}

static void write_part(hid_t d, hid_t type, hid_t fs, int nd, const hsize_t *start,
                       const hsize_t *count, hid_t xfer, const void *buf)
{
    int empty;
    hid_t ms = CHECK(d, NULL, select_block(fs, nd, start, count, &empty));
    CHECK(d, NULL, H5Dwrite(d, type, ms, fs, xfer, empty ? NULL : buf));
    H5Sclose(ms);
}

static hid_t collective(hid_t loc)
{
    hid_t x = CHECK(loc, NULL, H5Pcreate(H5P_DATASET_XFER));
    CHECK(loc, NULL, H5Pset_dxpl_mpio(x, H5FD_MPIO_COLLECTIVE));
    return x;
}

/* ---- series ---- */

hid_t h5io_series_create(hid_t loc, const char *name, hid_t type, int ninner, const hsize_t *inner,
                         hsize_t chunk_rows)
{
    const int rank = 1 + ninner;
    hsize_t dims[H5IO_MAX_RANK] = {0}, maxdims[H5IO_MAX_RANK] = {H5S_UNLIMITED}, chunk[H5IO_MAX_RANK];
    if (rank > H5IO_MAX_RANK)
        MPC_DIE("series %s: %d inner dimensions, at most %d", name, ninner, H5IO_MAX_RANK - 1);
    for (int k = 0; k < ninner; k++)
        dims[k + 1] = maxdims[k + 1] = chunk[k + 1] = inner[k];
    hsize_t per_row = elements(ninner, inner);
    if (!per_row)
        MPC_DIE("series %s: rows of no element", name);
    chunk[0] = chunk_rows ? chunk_rows : per_row >= 4096 ? 1 : per_row >= 256 ? 16 : 1024 / per_row + 1;
    hid_t space = CHECK(loc, name, H5Screate_simple(rank, dims, maxdims));
    hid_t dcpl = CHECK(loc, name, H5Pcreate(H5P_DATASET_CREATE));
    CHECK(loc, name, H5Pset_chunk(dcpl, rank, chunk));
    hid_t d = CHECK(loc, name, H5Dcreate2(loc, name, type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT));
    H5Pclose(dcpl);
    H5Sclose(space);
    return d;
}

/* The extent of series d into dims; returns its rank. */
static int extent(hid_t d, hsize_t *dims)
{
    hid_t fs = CHECK(d, NULL, H5Dget_space(d));
    int nd = (int)CHECK(d, NULL, H5Sget_simple_extent_ndims(fs));
    if (nd < 1 && h5io_first.failed) { /* d was never created: the calls on it fail, recorded */
        H5Sclose(fs);
        dims[0] = 0;
        return 1;
    }
    if (nd < 1 || nd > H5IO_MAX_RANK)
        MPC_DIE("an HDF5 dataset of rank %d where a series of rank 1 to %d was expected", nd,
                H5IO_MAX_RANK);
    CHECK(d, NULL, H5Sget_simple_extent_dims(fs, dims, NULL));
    H5Sclose(fs);
    return nd;
}

hid_t h5io_series_reopen(hid_t loc, const char *name, hsize_t keep, hsize_t *rows)
{
    hid_t d = CHECK(loc, name, H5Dopen2(loc, name, H5P_DEFAULT));
    hsize_t dims[H5IO_MAX_RANK];
    extent(d, dims);
    int cut = dims[0] > keep;
    if (cut)
        dims[0] = keep;
    CHECK(d, NULL, H5Dset_extent(d, dims));
    /* Parallel HDF5 1.10 keeps a chunk it trims cached and writes it back at a later flush, over
     * the rows appended meanwhile (fields/step lost a row on a restart that cut back): flush now. */
    if (cut)
        CHECK(d, NULL, H5Fflush(d, H5F_SCOPE_GLOBAL));
    if (rows)
        *rows = dims[0];
    return d;
}

static void append(hid_t d, hid_t type, hsize_t row, hid_t xfer, int mine, const hsize_t *start,
                   const hsize_t *count, const void *buf)
{
    hsize_t dims[H5IO_MAX_RANK], fstart[H5IO_MAX_RANK] = {row}, fcount[H5IO_MAX_RANK] = {1};
    int nd = extent(d, dims);
    dims[0] = row + 1;
    for (int k = 1; k < nd; k++) {
        fstart[k] = start ? start[k - 1] : 0;
        fcount[k] = count ? count[k - 1] : dims[k];
    }
    CHECK(d, NULL, H5Dset_extent(d, dims));
    hid_t fs = CHECK(d, NULL, H5Dget_space(d));
    write_part(d, type, fs, nd, fstart, mine ? fcount : NULL, xfer, buf);
    H5Sclose(fs);
}

void h5io_series_append(hid_t d, hid_t type, hsize_t row, const void *buf)
{
    if (h5io_first.failed) /* serial: nothing more to a file that failed (collective calls go on) */
        return;
    append(d, type, row, H5P_DEFAULT, 1, NULL, NULL, buf);
}

void h5io_series_append_all(hid_t d, hid_t type, hsize_t row, int mine, const hsize_t *start,
                            const hsize_t *count, const void *buf)
{
    hid_t x = collective(d);
    append(d, type, row, x, mine, start, count, buf);
    H5Pclose(x);
}

/* ---- fixed-shape blocks ---- */

void h5io_write_block(hid_t loc, const char *name, hid_t type, int nd, const hsize_t *dims,
                      const hsize_t *start, const hsize_t *count, const void *buf)
{
    hid_t fs = CHECK(loc, name, H5Screate_simple(nd, dims, NULL));
    hid_t d = CHECK(loc, name, H5Dcreate2(loc, name, type, fs, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    if (elements(nd, dims)) { /* HDF5 1.10's collective I/O trips on a dataset of no elements */
        hid_t x = collective(loc);
        write_part(d, type, fs, nd, start, count, x, buf);
        H5Pclose(x);
    }
    H5Dclose(d);
    H5Sclose(fs);
}

static hid_t open_quiet(hid_t loc, const char *name)
{
    hid_t d;
    H5E_BEGIN_TRY { d = H5Dopen2(loc, name, H5P_DEFAULT); }
    H5E_END_TRY;
    return d;
}

static int shape_is(hid_t fs, int nd, const hsize_t *dims)
{
    hsize_t have[H5IO_MAX_RANK];
    /* the rank first: have[] holds no more than H5IO_MAX_RANK extents */
    if (H5Sget_simple_extent_ndims(fs) != nd || H5Sget_simple_extent_dims(fs, have, NULL) < 0)
        return 0;
    for (int k = 0; k < nd; k++)
        if (have[k] != dims[k])
            return 0;
    return 1;
}

int h5io_read_block(hid_t loc, const char *name, hid_t type, int nd, const hsize_t *dims,
                    const hsize_t *start, const hsize_t *count, void *buf)
{
    if (nd > H5IO_MAX_RANK)
        MPC_DIE("h5io_read_block: %s of rank %d, at most %d", name, nd, H5IO_MAX_RANK);
    hid_t d = open_quiet(loc, name);
    if (d < 0)
        return H5IO_MISSING;
    int rc = 0;
    H5E_BEGIN_TRY
    {
        hid_t fs = H5Dget_space(d);
        if (fs < 0) {
            rc = H5IO_READ;
        } else if (!shape_is(fs, nd, dims)) {
            rc = H5IO_SHAPE;
        } else if (elements(nd, dims)) {
            int empty;
            hid_t ms = select_block(fs, nd, start, count, &empty);
            if (ms < 0 || H5Dread(d, type, ms, fs, H5P_DEFAULT, empty ? NULL : buf) < 0)
                rc = H5IO_READ;
            H5Sclose(ms);
        }
        H5Sclose(fs);
        H5Dclose(d);
    }
    H5E_END_TRY;
    return rc;
}

int h5io_dataset_length(hid_t loc, const char *name, hsize_t *n)
{
    hid_t d = open_quiet(loc, name);
    if (d < 0)
        return H5IO_MISSING;
    int rc = H5IO_SHAPE;
    H5E_BEGIN_TRY
    {
        hid_t fs = H5Dget_space(d);
        if (H5Sget_simple_extent_ndims(fs) == 1 && H5Sget_simple_extent_dims(fs, n, NULL) >= 0)
            rc = 0;
        H5Sclose(fs);
        H5Dclose(d);
    }
    H5E_END_TRY;
    return rc;
}

/* ---- names ---- */

void h5io_sibling(const char *output, const char *suffix, char *buf, size_t len)
{
    size_t n = strlen(output);
    if (n > 3 && !strcmp(output + n - 3, ".h5"))
        n -= 3;
    snprintf(buf, len, "%.*s%s", (int)n, output, suffix);
}

const char *h5io_base_name(const char *path)
{
    const char *s = strrchr(path, '/');
    return s ? s + 1 : path;
}

/* fsync, best effort: a failure leaves the write as safe as the file system makes it anyway */
static void sync_path(const char *path)
{
    int fd = open(path, O_RDONLY);
    if (fd >= 0) {
        (void)fsync(fd);
        close(fd);
    }
}

int h5io_replace(const char *tmp, const char *path)
{
    sync_path(tmp);
    if (rename(tmp, path))
        return -1;
    char dir[4096];
    h5io_directory(path, dir, sizeof dir);
    sync_path(dir);
    return 0;
}

void h5io_directory(const char *path, char *buf, size_t len)
{
    snprintf(buf, len, "%s", path);
    char *slash = strrchr(buf, '/');
    if (slash)
        *(slash == buf ? slash + 1 : slash) = '\0';
    else
        snprintf(buf, len, ".");
}

hid_t h5io_open_read(const char *path)
{
    struct stat st;
    if (stat(path, &st))
        return -1;
    if (!S_ISREG(st.st_mode)) {
        errno = S_ISDIR(st.st_mode) ? EISDIR : EINVAL;
        return -1;
    }
    hid_t f;
    H5E_BEGIN_TRY { f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT); }
    H5E_END_TRY;
    if (f < 0)
        errno = EIO;
    return f;
}
