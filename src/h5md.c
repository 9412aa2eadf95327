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

void h5md_derived(mpc_h5md *h, const char *name, double value)
{
    hid_t g = H5Gopen2(h->parameters, "derived", H5P_DEFAULT);
    attr_double(g, name, value);
    H5Gclose(g);
}

static hid_t extendible(hid_t loc, const char *name, hid_t type, int width)
{
    int rank = width ? 2 : 1;
    hsize_t dims[2] = {0, (hsize_t)width}, maxdims[2] = {H5S_UNLIMITED, (hsize_t)width};
    hsize_t chunk[2] = {width ? (width > 256 ? 16 : 128) : 1024, (hsize_t)width};
    hid_t space = H5Screate_simple(rank, dims, maxdims);
    hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    CHECK(H5Pset_chunk(dcpl, rank, chunk));
    hid_t d = H5Dcreate2(loc, name, type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    CHECK(d);
    H5Pclose(dcpl);
    H5Sclose(space);
    return d;
}

int h5md_series_create(mpc_h5md *h, const char *name, int width, const char *unit)
{
    if (h->nseries == H5MD_MAX_SERIES)
        MPC_DIE("too many observables (raise H5MD_MAX_SERIES)");
    hid_t g = group(h->observables, name);
    h5md_series *s = &h->series[h->nseries];
    s->width = width;
    s->rows = 0;
    s->step = extendible(g, "step", H5T_NATIVE_LLONG, 0);
    s->time = extendible(g, "time", H5T_NATIVE_DOUBLE, 0);
    s->value = extendible(g, "value", H5T_NATIVE_DOUBLE, width);
    if (unit)
        attr_string(s->value, "unit", unit);
    H5Gclose(g);
    return h->nseries++;
}

static void append_row(hid_t d, hid_t type, hsize_t row, int width, const void *data)
{
    int rank = width ? 2 : 1;
    hsize_t dims[2] = {row + 1, (hsize_t)width}, start[2] = {row, 0}, count[2] = {1, (hsize_t)width};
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
    append_row(s->step, H5T_NATIVE_LLONG, s->rows, 0, &st);
    append_row(s->time, H5T_NATIVE_DOUBLE, s->rows, 0, &time);
    append_row(s->value, H5T_NATIVE_DOUBLE, s->rows, s->width, value);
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
