#include "h5md.h"

#include <stdlib.h>
#include <string.h>

#include "error.h"

#define CHECK(x)                                                                                   \
    do {                                                                                           \
        if ((x) < 0)                                                                               \
            MPC_DIE("HDF5 call failed: %s", #x);                                                   \
    } while (0)

static void attr_string(hid_t loc, const char *name, const char *value)
{
    hid_t type = H5Tcopy(H5T_C_S1);
    CHECK(H5Tset_size(type, strlen(value) + 1));
    hid_t space = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
    CHECK(a);
    CHECK(H5Awrite(a, type, value));
    H5Aclose(a);
    H5Sclose(space);
    H5Tclose(type);
}

static void attr_double(hid_t loc, const char *name, double value)
{
    hid_t space = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(loc, name, H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT);
    CHECK(a);
    CHECK(H5Awrite(a, H5T_NATIVE_DOUBLE, &value));
    H5Aclose(a);
    H5Sclose(space);
}

static void dataset_string(hid_t loc, const char *name, const char *value)
{
    hid_t type = H5Tcopy(H5T_C_S1);
    CHECK(H5Tset_size(type, strlen(value) + 1));
    hid_t space = H5Screate(H5S_SCALAR);
    hid_t d = H5Dcreate2(loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    CHECK(d);
    CHECK(H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, value));
    H5Dclose(d);
    H5Sclose(space);
    H5Tclose(type);
}

static hid_t group(hid_t loc, const char *name)
{
    hid_t g = H5Gcreate2(loc, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    CHECK(g);
    return g;
}

typedef struct {
    hid_t parameters;
} visit_ctx;

static void write_key(void *user, const char *section, const char *key, const char *value,
                      const char *unit, const char *meaning)
{
    visit_ctx *ctx = user;
    hid_t g;
    if (H5Lexists(ctx->parameters, section, H5P_DEFAULT) > 0)
        g = H5Gopen2(ctx->parameters, section, H5P_DEFAULT);
    else
        g = group(ctx->parameters, section);
    if (H5Aexists(g, key) > 0) /* a restart updates what may change between legs */
        H5Adelete(g, key);
    char *end;
    double v = strtod(value, &end);
    if (*value && !*end)
        attr_double(g, key, v);
    else
        attr_string(g, key, value);
    H5Gclose(g);
}

int h5md_create(mpc_h5md *h, const char *path, const mpc_scene *sc, const char *scene_text,
                int noverrides, char *const *overrides)
{
    memset(h, 0, sizeof *h);
    hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    H5Pset_libver_bounds(fapl, H5F_LIBVER_EARLIEST, H5F_LIBVER_LATEST);
    H5E_BEGIN_TRY { h->file = H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, fapl); }
    H5E_END_TRY;
    H5Pclose(fapl);
    if (h->file < 0)
        return -1;

    hid_t g = group(h->file, "h5md");
    hsize_t two = 2;
    int version[2] = {1, 1};
    hid_t space = H5Screate_simple(1, &two, NULL);
    hid_t a = H5Acreate2(g, "version", H5T_NATIVE_INT, space, H5P_DEFAULT, H5P_DEFAULT);
    CHECK(H5Awrite(a, H5T_NATIVE_INT, version));
    H5Aclose(a);
    H5Sclose(space);
    hid_t author = group(g, "author");
    attr_string(author, "name", "mpcves user");
    H5Gclose(author);
    hid_t creator = group(g, "creator");
    attr_string(creator, "name", "mpcves");
    attr_string(creator, "version", MPCVES_VERSION);
    H5Gclose(creator);
    H5Gclose(g);

    h->parameters = group(h->file, "parameters");
    visit_ctx ctx = {h->parameters};
    scene_visit(sc, write_key, &ctx);
    dataset_string(h->parameters, "scene", scene_text);
    size_t len = 1;
    for (int i = 0; i < noverrides; i++)
        len += strlen(overrides[i]) + 1;
    char *joined = mpc_calloc(len, 1);
    for (int i = 0; i < noverrides; i++) {
        strcat(joined, overrides[i]);
        strcat(joined, "\n");
    }
    dataset_string(h->parameters, "overrides", joined);
    free(joined);
    hid_t derived = group(h->parameters, "derived");
    H5Gclose(derived);

    h->observables = group(h->file, "observables");
    return 0;
}

int h5md_open_append(mpc_h5md *h, const char *path, long rows, const mpc_scene *sc)
{
    memset(h, 0, sizeof *h);
    H5E_BEGIN_TRY
    {
        h->file = H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT);
        if (h->file >= 0) {
            h->parameters = H5Gopen2(h->file, "parameters", H5P_DEFAULT);
            h->observables = H5Gopen2(h->file, "observables", H5P_DEFAULT);
        }
    }
    H5E_END_TRY;
    if (h->file < 0 || h->parameters < 0 || h->observables < 0)
        return -1;
    h->append = 1;
    h->append_rows = (hsize_t)rows;
    visit_ctx ctx = {h->parameters};
    scene_visit(sc, write_key, &ctx); /* run.steps and the like of this leg */
    return 0;
}

/* Opens an existing series group for appending and cuts it back to h->append_rows samples. */
static int series_reopen(mpc_h5md *h, hid_t parent, const char *name)
{
    hid_t g;
    H5E_BEGIN_TRY { g = H5Gopen2(parent, name, H5P_DEFAULT); }
    H5E_END_TRY;
    if (g < 0)
        MPC_DIE("the output file lacks the series %s: it was not written by this scene", name);
    h5md_series *s = &h->series[h->nseries];
    s->step = H5Dopen2(g, "step", H5P_DEFAULT);
    s->time = H5Dopen2(g, "time", H5P_DEFAULT);
    s->value = H5Dopen2(g, "value", H5P_DEFAULT);
    CHECK(s->value);
    hid_t fs = H5Dget_space(s->value);
    hsize_t dims[3] = {0};
    int nd = H5Sget_simple_extent_dims(fs, dims, NULL);
    H5Sclose(fs);
    s->ninner = nd - 1;
    for (int k = 0; k < s->ninner; k++)
        s->inner[k] = dims[k + 1];
    s->rows = dims[0] < h->append_rows ? dims[0] : h->append_rows;
    dims[0] = s->rows;
    hsize_t one = s->rows;
    CHECK(H5Dset_extent(s->step, &one));
    CHECK(H5Dset_extent(s->time, &one));
    CHECK(H5Dset_extent(s->value, dims));
    H5Gclose(g);
    return h->nseries++;
}

void h5md_derived(mpc_h5md *h, const char *name, double value)
{
    if (h->append)
        return;
    hid_t g = H5Gopen2(h->parameters, "derived", H5P_DEFAULT);
    attr_double(g, name, value);
    H5Gclose(g);
}

static hid_t extendible(hid_t loc, const char *name, hid_t type, int ninner, const hsize_t *inner)
{
    int rank = 1 + ninner;
    hsize_t dims[3] = {0}, maxdims[3] = {H5S_UNLIMITED}, chunk[3];
    hsize_t per_row = 1;
    for (int k = 0; k < ninner; k++) {
        dims[k + 1] = maxdims[k + 1] = chunk[k + 1] = inner[k];
        per_row *= inner[k];
    }
    chunk[0] = per_row >= 4096 ? 1 : per_row >= 256 ? 16 : 1024 / per_row + 1;
    hid_t space = H5Screate_simple(rank, dims, maxdims);
    hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    CHECK(H5Pset_chunk(dcpl, rank, chunk));
    hid_t d = H5Dcreate2(loc, name, type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    CHECK(d);
    H5Pclose(dcpl);
    H5Sclose(space);
    return d;
}

static int series_in(mpc_h5md *h, hid_t parent, const char *name, int ninner, const hsize_t *inner,
                     const char *unit)
{
    if (h->nseries == H5MD_MAX_SERIES)
        MPC_DIE("too many observables (raise H5MD_MAX_SERIES)");
    if (h->append)
        return series_reopen(h, parent, name);
    hid_t g = group(parent, name);
    h5md_series *s = &h->series[h->nseries];
    s->ninner = ninner;
    for (int k = 0; k < ninner; k++)
        s->inner[k] = inner[k];
    s->rows = 0;
    s->step = extendible(g, "step", H5T_NATIVE_LLONG, 0, NULL);
    s->time = extendible(g, "time", H5T_NATIVE_DOUBLE, 0, NULL);
    s->value = extendible(g, "value", H5T_NATIVE_DOUBLE, ninner, inner);
    if (unit)
        attr_string(s->value, "unit", unit);
    H5Gclose(g);
    return h->nseries++;
}

int h5md_series_create(mpc_h5md *h, const char *name, int width, const char *unit)
{
    hsize_t inner[1] = {(hsize_t)width};
    return series_in(h, h->observables, name, width ? 1 : 0, inner, unit);
}

int h5md_ring_create(mpc_h5md *h, const char *name, int n, double lx, double ly)
{
    if (h->append) {
        char path[128];
        snprintf(path, sizeof path, "particles/%s", name);
        hid_t g = H5Gopen2(h->file, path, H5P_DEFAULT);
        CHECK(g);
        int id = series_reopen(h, g, "position");
        H5Gclose(g);
        return id;
    }
    hid_t particles = H5Lexists(h->file, "particles", H5P_DEFAULT) > 0
                          ? H5Gopen2(h->file, "particles", H5P_DEFAULT)
                          : group(h->file, "particles");
    hid_t g = group(particles, name);
    hid_t box = group(g, "box");
    hid_t space = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(box, "dimension", H5T_NATIVE_INT, space, H5P_DEFAULT, H5P_DEFAULT);
    int dim = 2;
    CHECK(H5Awrite(a, H5T_NATIVE_INT, &dim));
    H5Aclose(a);
    H5Sclose(space);
    hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, 9);
    hsize_t two = 2;
    space = H5Screate_simple(1, &two, NULL);
    a = H5Acreate2(box, "boundary", type, space, H5P_DEFAULT, H5P_DEFAULT);
    char boundary[2][9] = {"periodic", "none"};
    CHECK(H5Awrite(a, type, boundary));
    H5Aclose(a);
    H5Tclose(type);
    hid_t d = H5Dcreate2(box, "edges", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    double edges[2] = {lx, ly};
    CHECK(H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, edges));
    H5Dclose(d);
    H5Sclose(space);
    H5Gclose(box);
    hsize_t inner[2] = {(hsize_t)n, 2};
    int id = series_in(h, g, "position", 2, inner, "a (x unwrapped)");
    H5Gclose(g);
    H5Gclose(particles);

    hid_t conn = H5Lexists(h->file, "connectivity", H5P_DEFAULT) > 0
                     ? H5Gopen2(h->file, "connectivity", H5P_DEFAULT)
                     : group(h->file, "connectivity");
    hsize_t dims[2] = {(hsize_t)n, 2};
    int *bonds = mpc_malloc(2 * (size_t)n * sizeof *bonds);
    for (int i = 0; i < n; i++) {
        bonds[2 * i] = i ? i - 1 : n - 1;
        bonds[2 * i + 1] = i;
    }
    space = H5Screate_simple(2, dims, NULL);
    d = H5Dcreate2(conn, name, H5T_NATIVE_INT, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    CHECK(H5Dwrite(d, H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, bonds));
    attr_string(d, "particles_group", "/particles/membrane");
    H5Dclose(d);
    H5Sclose(space);
    H5Gclose(conn);
    free(bonds);
    return id;
}

static void append_row(hid_t d, hid_t type, hsize_t row, int ninner, const hsize_t *inner,
                       const void *data)
{
    int rank = 1 + ninner;
    hsize_t dims[3] = {row + 1}, start[3] = {row}, count[3] = {1};
    for (int k = 0; k < ninner; k++) {
        dims[k + 1] = count[k + 1] = inner[k];
        start[k + 1] = 0;
    }
    CHECK(H5Dset_extent(d, dims));
    hid_t fs = H5Dget_space(d);
    CHECK(H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, count, NULL));
    hid_t ms = H5Screate_simple(rank, count, NULL);
    CHECK(H5Dwrite(d, type, ms, fs, H5P_DEFAULT, data));
    H5Sclose(ms);
    H5Sclose(fs);
}

void h5md_series_append(mpc_h5md *h, int id, long step, double time, const double *value)
{
    h5md_series *s = &h->series[id];
    long long st = step;
    append_row(s->step, H5T_NATIVE_LLONG, s->rows, 0, NULL, &st);
    append_row(s->time, H5T_NATIVE_DOUBLE, s->rows, 0, NULL, &time);
    append_row(s->value, H5T_NATIVE_DOUBLE, s->rows, s->ninner, s->inner, value);
    s->rows++;
}

void h5md_flush(mpc_h5md *h)
{
    if (h->file > 0)
        H5Fflush(h->file, H5F_SCOPE_GLOBAL);
}

void h5md_close(mpc_h5md *h)
{
    if (h->file <= 0)
        return;
    for (int i = 0; i < h->nseries; i++) {
        H5Dclose(h->series[i].step);
        H5Dclose(h->series[i].time);
        H5Dclose(h->series[i].value);
    }
    H5Gclose(h->observables);
    H5Gclose(h->parameters);
    H5Fclose(h->file);
    memset(h, 0, sizeof *h);
}
