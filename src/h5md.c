#include "h5md.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"
#include "h5io.h"

typedef struct {
    hid_t parameters;
} visit_ctx;

/* One HDF5 type per key, whatever the run: integers as int64, reals as doubles, booleans as the
 * FALSE/TRUE enum, and a key that may be "auto" as the text it was given (its effective value is
 * under parameters/derived). */
static void write_key(void *user, const char *section, const char *key, scene_kind kind,
                      const char *value, const char *unit, const char *meaning)
{
    (void)unit;
    (void)meaning;
    visit_ctx *ctx = user;
    hid_t g = h5io_group(ctx->parameters, section);
    if (H5Aexists(g, key) > 0) /* a restart updates what may change between legs */
        H5IO_CHECK(g, H5Adelete(g, key));
    switch (kind) {
    case SCENE_INT:
    case SCENE_LONG: h5io_attr_llong(g, key, strtoll(value, NULL, 10)); break;
    case SCENE_REAL: h5io_attr_double(g, key, strtod(value, NULL)); break;
    case SCENE_BOOL: h5io_attr_bool(g, key, !strcmp(value, "true")); break;
    case SCENE_REAL_AUTO:
    case SCENE_REAL_FILE:
    case SCENE_STRING:
    case SCENE_ENUM: h5io_attr_string(g, key, value); break;
    }
    H5Gclose(g);
}

void h5md_header(hid_t file)
{
    hid_t g = h5io_group(file, "h5md");
    const int version[2] = {1, 1};
    h5io_attr_int_array(g, "version", 2, version);
    hid_t author = h5io_group(g, "author");
    h5io_attr_string(author, "name", "mpcves user");
    H5Gclose(author);
    hid_t creator = h5io_group(g, "creator");
    h5io_attr_string(creator, "name", "mpcves");
    h5io_attr_string(creator, "version", MPCVES_VERSION);
    H5Gclose(creator);
    hid_t modules = h5io_group(g, "modules"), units = h5io_group(modules, "units");
    const int uversion[2] = {1, 0};
    h5io_attr_int_array(units, "version", 2, uversion);
    h5io_attr_vlstring(units, "system", H5MD_UNIT_SYSTEM);
    H5Gclose(units);
    H5Gclose(modules);
    H5Gclose(g);
}

int h5md_create(mpc_h5md *h, const char *path, const mpc_scene *sc, const char *scene_text,
                int noverrides, char *const *overrides)
{
    memset(h, 0, sizeof *h);
    hid_t fapl = H5IO_CHECK(-1, H5Pcreate(H5P_FILE_ACCESS));
    H5IO_CHECK(fapl, H5Pset_libver_bounds(fapl, H5F_LIBVER_EARLIEST, H5F_LIBVER_LATEST));
    H5E_BEGIN_TRY { h->file = H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, fapl); }
    H5E_END_TRY;
    H5Pclose(fapl);
    if (h->file < 0)
        return -1;

    h5md_header(h->file);

    h->parameters = h5io_group(h->file, "parameters");
    visit_ctx ctx = {h->parameters};
    scene_visit(sc, write_key, &ctx);
    h5io_dataset_string(h->parameters, "scene", scene_text);
    size_t len = 1;
    for (int i = 0; i < noverrides; i++)
        len += strlen(overrides[i]) + 1;
    char *joined = mpc_calloc(len, 1);
    for (int i = 0; i < noverrides; i++) {
        strcat(joined, overrides[i]);
        strcat(joined, "\n");
    }
    h5io_dataset_string(h->parameters, "overrides", joined);
    free(joined);
    H5Gclose(h5io_group(h->parameters, "derived"));

    h->observables = h5io_group(h->file, "observables");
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
static int series_reopen(mpc_h5md *h, hid_t g)
{
    h5md_series *s = &h->series[h->nseries];
    /* value is appended last, so it has the fewest rows if a run died between the three */
    s->value = h5io_series_reopen(g, "value", h->append_rows, &s->rows);
    s->step = h5io_series_reopen(g, "step", s->rows, NULL);
    s->time = h5io_series_reopen(g, "time", s->rows, NULL);
    H5Gclose(g);
    return h->nseries++;
}

/* The group of series name when appending, or -1 where the file lacks it: an observable newer
 * than the file then starts its series at the restart (each series has its own steps). */
static hid_t series_group(hid_t parent, const char *name)
{
    hid_t g;
    H5E_BEGIN_TRY { g = H5Gopen2(parent, name, H5P_DEFAULT); }
    H5E_END_TRY;
    return g;
}

void h5md_derived(mpc_h5md *h, const char *name, double value)
{
    if (h->append)
        return;
    hid_t g = h5io_group(h->parameters, "derived");
    h5io_attr_double(g, name, value);
    H5Gclose(g);
}

void h5md_derived_int(mpc_h5md *h, const char *name, long long value, int boolean)
{
    if (h->append)
        return;
    hid_t g = h5io_group(h->parameters, "derived");
    if (boolean)
        h5io_attr_bool(g, name, value != 0);
    else
        h5io_attr_llong(g, name, value);
    H5Gclose(g);
}

static int series_in(mpc_h5md *h, hid_t parent, const char *name, int ninner, const hsize_t *inner,
                     const char *unit, const char *description, int integer)
{
    if (h->nseries == H5MD_MAX_SERIES)
        MPC_DIE("too many observables (raise H5MD_MAX_SERIES)");
    hid_t g = h->append ? series_group(parent, name) : -1;
    if (g >= 0)
        return series_reopen(h, g);
    g = h5io_group(parent, name);
    h5md_series *s = &h->series[h->nseries];
    s->rows = 0;
    s->step = h5io_series_create(g, "step", H5T_NATIVE_LLONG, 0, NULL, 0);
    s->time = h5io_series_create(g, "time", H5T_NATIVE_DOUBLE, 0, NULL, 0);
    h5io_attr_vlstring(s->time, "unit", H5MD_UNIT_TIME);
    /* values come as doubles; HDF5 converts them to an integer dataset's type when written */
    s->value = h5io_series_create(g, "value", integer ? H5T_NATIVE_LLONG : H5T_NATIVE_DOUBLE,
                                  ninner, inner, 0);
    if (unit && *unit)
        h5io_attr_vlstring(s->value, "unit", unit);
    if (description && *description)
        h5io_attr_string(s->value, "description", description);
    H5Gclose(g);
    return h->nseries++;
}

int h5md_series_create(mpc_h5md *h, const char *name, int width, const char *unit,
                       const char *description, int integer)
{
    hsize_t inner[1] = {(hsize_t)width};
    return series_in(h, h->observables, name, width ? 1 : 0, inner, unit, description, integer);
}

int h5md_ring_create(mpc_h5md *h, const char *name, int n, double lx, double ly)
{
    if (h->append) {
        char path[128];
        snprintf(path, sizeof path, "particles/%s", name);
        hid_t g = H5IO_CHECK(h->file, H5Gopen2(h->file, path, H5P_DEFAULT));
        hid_t pos = series_group(g, "position");
        H5Gclose(g);
        if (pos < 0)
            MPC_DIE("the output file lacks particles/%s/position: it was not written by this "
                    "scene", name);
        return series_reopen(h, pos);
    }
    hid_t particles = h5io_group(h->file, "particles");
    hid_t g = h5io_group(particles, name);
    hid_t box = h5io_group(g, "box");
    h5io_attr_int(box, "dimension", 2);
    const char *const boundary[2] = {"periodic", "none"};
    h5io_attr_string_array(box, "boundary", 2, boundary);
    const hsize_t two = 2;
    const double edges[2] = {lx, ly};
    H5Dclose(h5io_dataset(box, "edges", H5T_NATIVE_DOUBLE, 1, &two, edges));
    H5Gclose(box);
    hsize_t inner[2] = {(hsize_t)n, 2};
    int id = series_in(h, g, "position", 2, inner, "a", "x unwrapped (not folded into the box)", 0);
    H5Gclose(g);
    H5Gclose(particles);

    hid_t conn = h5io_group(h->file, "connectivity");
    const hsize_t dims[2] = {(hsize_t)n, 2};
    int *bonds = mpc_malloc(2 * (size_t)n * sizeof *bonds);
    for (int i = 0; i < n; i++) {
        bonds[2 * i] = i ? i - 1 : n - 1;
        bonds[2 * i + 1] = i;
    }
    hid_t d = h5io_dataset(conn, name, H5T_NATIVE_INT, 2, dims, bonds);
    char group[128];
    snprintf(group, sizeof group, "/particles/%s", name);
    h5io_attr_reference(d, "particles_group", group);
    H5Dclose(d);
    H5Gclose(conn);
    free(bonds);
    return id;
}

void h5md_series_append(mpc_h5md *h, int id, long step, double time, const double *value)
{
    h5md_series *s = &h->series[id];
    long long st = step;
    h5io_series_append(s->step, H5T_NATIVE_LLONG, s->rows, &st);
    h5io_series_append(s->time, H5T_NATIVE_DOUBLE, s->rows, &time);
    h5io_series_append(s->value, H5T_NATIVE_DOUBLE, s->rows, value);
    s->rows++;
}

void h5md_flush(mpc_h5md *h)
{
    if (h->file > 0)
        H5IO_CHECK(h->file, H5Fflush(h->file, H5F_SCOPE_GLOBAL));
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
    h5md_flush(h); /* checked, with the file's name, before the close */
    H5Fclose(h->file);
    memset(h, 0, sizeof *h);
}
