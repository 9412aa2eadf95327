#include "fields.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"

#define CHECK(x)                                                                                   \
    do {                                                                                           \
        if ((x) < 0)                                                                               \
            MPC_DIE("HDF5 call failed in the fields file: %s", #x);                                \
    } while (0)

static const char *const NAMES[FIELDS_MAX] = {"density",       "velocity_x",       "velocity_y",
                                              "density_inner", "velocity_x_inner", "velocity_y_inner"};

void fields_path(const char *output, char *buf, size_t len)
{
    size_t n = strlen(output);
    if (n > 3 && !strcmp(output + n - 3, ".h5"))
        snprintf(buf, len, "%.*s.fields.h5", (int)(n - 3), output);
    else
        snprintf(buf, len, "%s.fields.h5", output);
}

int fields_acc_len(const mpc_fields *f) { return (f->ncols + 2) * f->ly * 4 * f->groups; }

static hid_t series(mpc_fields *f, hid_t parent, const char *name, int nd, const hsize_t *inner,
                    long append_rows, int append)
{
    hid_t d;
    if (append) {
        d = H5Dopen2(parent, name, H5P_DEFAULT);
        CHECK(d);
        hsize_t dims[3] = {0};
        hid_t fs = H5Dget_space(d);
        H5Sget_simple_extent_dims(fs, dims, NULL);
        H5Sclose(fs);
        dims[0] = dims[0] < (hsize_t)append_rows ? dims[0] : (hsize_t)append_rows;
        f->rows = dims[0];
        CHECK(H5Dset_extent(d, dims));
        return d;
    }
    hsize_t dims[3] = {0}, maxd[3] = {H5S_UNLIMITED}, chunk[3] = {1};
    for (int k = 0; k < nd; k++)
        dims[k + 1] = maxd[k + 1] = chunk[k + 1] = inner[k];
    if (!nd)
        chunk[0] = 256;
    hid_t sp = H5Screate_simple(nd + 1, dims, maxd), dcpl = H5Pcreate(H5P_DATASET_CREATE);
    CHECK(H5Pset_chunk(dcpl, nd + 1, chunk));
    d = H5Dcreate2(parent, name, nd ? H5T_NATIVE_FLOAT : (strcmp(name, "step") ? H5T_NATIVE_DOUBLE
                                                                                 : H5T_NATIVE_LLONG),
                   sp, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    CHECK(d);
    H5Pclose(dcpl);
    H5Sclose(sp);
    return d;
}

void fields_open(mpc_fields *f, const mpc_scene *sc, const mpc_domain *dom, const char *path,
                 long append_rows)
{
    memset(f, 0, sizeof *f);
    f->comm = dom->comm;
    f->rank = dom->rank;
    f->size = dom->size;
    f->left = dom->left;
    f->right = dom->right;
    f->lx = sc->cells_x;
    f->ly = sc->cells_y;
    f->col0 = dom->col0;
    f->ncols = dom->ncols;
    f->groups = sc->has_vesicle ? 2 : 1;
    f->nfields = 3 * f->groups;
    f->acc = mpc_calloc((size_t)fields_acc_len(f), sizeof(double));
    for (int k = 0; k < 2; k++) {
        f->halo_out[k] = mpc_malloc((size_t)f->ly * 4 * f->groups * sizeof(double));
        f->halo_in[k] = mpc_malloc((size_t)f->ly * 4 * f->groups * sizeof(double));
    }
    int append = append_rows >= 0;
    hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    H5Pset_fapl_mpio(fapl, f->comm, MPI_INFO_NULL);
    H5E_BEGIN_TRY
    {
        f->file = append ? H5Fopen(path, H5F_ACC_RDWR, fapl)
                         : H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
    }
    H5E_END_TRY;
    H5Pclose(fapl);
    int bad = f->file < 0, any;
    MPI_Allreduce(&bad, &any, 1, MPI_INT, MPI_LOR, f->comm);
    if (any)
        mpc_fail_all(f->comm, "cannot %s the fields file %s (next to run.output); check the directory",
                     append ? "reopen" : "create", path);
    hid_t g;
    if (append) {
        g = H5Gopen2(f->file, "fields", H5P_DEFAULT);
    } else {
        hid_t h = H5Gcreate2(f->file, "h5md", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        H5Gclose(h);
        g = H5Gcreate2(f->file, "fields", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    }
    CHECK(g);
    f->step = series(f, g, "step", 0, NULL, append_rows, append);
    f->time = series(f, g, "time", 0, NULL, append_rows, append);
    hsize_t inner[2] = {(hsize_t)f->lx, (hsize_t)f->ly};
    for (int k = 0; k < f->nfields; k++)
        f->value[k] = series(f, g, NAMES[k], 2, inner, append_rows, append);
    H5Gclose(g);
}

void fields_accumulate(mpc_fields *f, const mpc_solvent *s)
{
    const int ly = f->ly, stride = 4 * f->groups;
    for (size_t i = 0; i < s->n; i++) {
        int col = (int)s->x[i] - f->col0, row = (int)s->y[i];
        /* lab column relative to the slab, halo -1 .. ncols; the periodic seam wraps */
        if (col < -1)
            col += f->lx;
        else if (col > f->ncols)
            col -= f->lx;
        if (col < -1 || col > f->ncols)
            continue; /* cannot happen after migration; skip rather than write out of bounds */
        row = row < 0 ? 0 : row >= ly ? ly - 1 : row;
        double m = s->mass[s->species[i]];
        double *a = f->acc + ((size_t)(col + 1) * ly + row) * stride;
        a[0] += 1;
        a[1] += m;
        a[2] += m * s->vx[i];
        a[3] += m * s->vy[i];
        if (f->groups == 2 && s->species[i] == 1) {
            a[4] += 1;
            a[5] += m;
            a[6] += m * s->vx[i];
            a[7] += m * s->vy[i];
        }
    }
    f->windows++;
}

void fields_write(mpc_fields *f, long step, double time)
{
    const int ly = f->ly, stride = 4 * f->groups, n = ly * stride;
    /* Halo columns go to the neighbour that owns them: -1 to the left, ncols to the right. */
    if (f->size > 1) {
        memcpy(f->halo_out[0], f->acc, (size_t)n * sizeof(double));
        memcpy(f->halo_out[1], f->acc + (size_t)(f->ncols + 1) * n, (size_t)n * sizeof(double));
        MPI_Sendrecv(f->halo_out[0], n, MPI_DOUBLE, f->left, 20, f->halo_in[1], n, MPI_DOUBLE,
                     f->right, 20, f->comm, MPI_STATUS_IGNORE);
        MPI_Sendrecv(f->halo_out[1], n, MPI_DOUBLE, f->right, 21, f->halo_in[0], n, MPI_DOUBLE,
                     f->left, 21, f->comm, MPI_STATUS_IGNORE);
        /* halo_in[1]: the right neighbour's left halo = my last column; halo_in[0]: my first */
        double *first = f->acc + (size_t)n, *last = f->acc + (size_t)f->ncols * n;
        for (int k = 0; k < n; k++) {
            first[k] += f->halo_in[0][k];
            last[k] += f->halo_in[1][k];
        }
    } else {
        /* one rank: the halos are its own far columns */
        double *first = f->acc + (size_t)n, *last = f->acc + (size_t)f->ncols * n;
        for (int k = 0; k < n; k++) {
            last[k] += f->acc[k];
            first[k] += f->acc[(size_t)(f->ncols + 1) * n + k];
        }
    }
    float *slab = mpc_malloc((size_t)f->ncols * ly * sizeof *slab);
    hsize_t row = f->rows, dims[3] = {row + 1, (hsize_t)f->lx, (hsize_t)ly};
    hsize_t start[3] = {row, (hsize_t)f->col0, 0}, count[3] = {1, (hsize_t)f->ncols, (hsize_t)ly};
    hid_t x = H5Pcreate(H5P_DATASET_XFER);
    H5Pset_dxpl_mpio(x, H5FD_MPIO_COLLECTIVE);
    double w = f->windows ? (double)f->windows : 1.0;
    for (int q = 0; q < f->nfields; q++) {
        int g = q / 3, kind = q % 3; /* 0 density, 1 vx, 2 vy */
        for (int c = 0; c < f->ncols; c++)
            for (int j = 0; j < ly; j++) {
                const double *a = f->acc + ((size_t)(c + 1) * ly + j) * stride + 4 * g;
                double v = kind == 0 ? a[0] / w : a[1] > 0 ? a[1 + kind] / a[1] : 0.0;
                slab[(size_t)c * ly + j] = (float)v;
            }
        CHECK(H5Dset_extent(f->value[q], dims));
        hid_t fs = H5Dget_space(f->value[q]);
        H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, count, NULL);
        hid_t ms = H5Screate_simple(3, count, NULL);
        CHECK(H5Dwrite(f->value[q], H5T_NATIVE_FLOAT, ms, fs, x, slab));
        H5Sclose(ms);
        H5Sclose(fs);
    }
    /* step and time: rank 0 writes, the others select nothing */
    hsize_t one = row + 1, st = row, cnt = 1, zero = 0;
    long long stp = step;
    hid_t ds[2] = {f->step, f->time};
    const void *vals[2] = {&stp, &time};
    hid_t types[2] = {H5T_NATIVE_LLONG, H5T_NATIVE_DOUBLE};
    for (int k = 0; k < 2; k++) {
        CHECK(H5Dset_extent(ds[k], &one));
        hid_t fs = H5Dget_space(ds[k]), ms;
        if (f->rank == 0) {
            H5Sselect_hyperslab(fs, H5S_SELECT_SET, &st, NULL, &cnt, NULL);
            ms = H5Screate_simple(1, &cnt, NULL);
        } else {
            H5Sselect_none(fs);
            ms = H5Screate_simple(1, &zero, NULL);
            H5Sselect_none(ms);
        }
        CHECK(H5Dwrite(ds[k], types[k], ms, fs, x, f->rank == 0 ? vals[k] : NULL));
        H5Sclose(ms);
        H5Sclose(fs);
    }
    H5Pclose(x);
    free(slab);
    H5Fflush(f->file, H5F_SCOPE_GLOBAL);
    f->rows++;
    memset(f->acc, 0, (size_t)fields_acc_len(f) * sizeof(double));
    f->windows = 0;
}

void fields_close(mpc_fields *f)
{
    if (!f->acc)
        return;
    for (int k = 0; k < f->nfields; k++)
        H5Dclose(f->value[k]);
    H5Dclose(f->step);
    H5Dclose(f->time);
    H5Fclose(f->file);
    free(f->acc);
    for (int k = 0; k < 2; k++) {
        free(f->halo_out[k]);
        free(f->halo_in[k]);
    }
    memset(f, 0, sizeof *f);
}
