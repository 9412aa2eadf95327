#include "fields.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"
#include "h5io.h"
#include "h5md.h"

static const char *const NAMES[FIELDS_MAX] = {"density",       "velocity_x",       "velocity_y",
                                              "density_inner", "velocity_x_inner", "velocity_y_inner"};

const char *fields_name(int k) { return NAMES[k]; }


/* What the XDMF readers need once: the cell corners and the polygon's node list. Collective. */
static void xdmf_static(mpc_fields *f)
{
    hid_t g = h5io_group(f->file, "xdmf");
    const int root = f->comm->rank == 0;
    const hsize_t dims[3] = {(hsize_t)f->lx + 1, (hsize_t)f->ly + 1, 2}, zero[3] = {0};
    double *pts = NULL;
    if (root) {
        pts = mpc_malloc((size_t)dims[0] * dims[1] * 2 * sizeof *pts);
        for (hsize_t i = 0; i < dims[0]; i++)
            for (hsize_t j = 0; j < dims[1]; j++) {
                pts[2 * (i * dims[1] + j)] = (double)i;
                pts[2 * (i * dims[1] + j) + 1] = (double)j;
            }
    }
    h5io_write_block(g, "points", H5T_NATIVE_DOUBLE, 3, dims, zero, root ? dims : NULL, pts);
    free(pts);
    if (f->beads) {
        const hsize_t rdims[2] = {1, (hsize_t)f->beads};
        int *ring = NULL;
        if (root) {
            ring = mpc_malloc((size_t)f->beads * sizeof *ring);
            for (int i = 0; i < f->beads; i++)
                ring[i] = i;
        }
        h5io_write_block(g, "ring", H5T_NATIVE_INT, 2, rdims, zero, root ? rdims : NULL, ring);
        free(ring);
    }
    H5Gclose(g);
}

static void frame_name(hsize_t k, char *buf, size_t len)
{
    snprintf(buf, len, "frame_%06llu", (unsigned long long)k);
}

/* The frames of the slices a restart cut away (a run killed after its last checkpoint). */
static void xdmf_cut(mpc_fields *f)
{
    hid_t g = h5io_group(f->file, "xdmf");
    H5G_info_t info;
    H5IO_CHECK(g, H5Gget_info(g, &info));
    for (hsize_t k = f->rows; k < info.nlinks; k++) {
        char name[32];
        frame_name(k, name, sizeof name);
        h5io_unlink(g, name);
    }
    H5Gclose(g);
}

void fields_path(const char *output, char *buf, size_t len)
{
    h5io_sibling(output, ".fields.h5", buf, len);
}

int fields_acc_len(const mpc_fields *f) { return (f->ncols + 2) * f->ly * 4 * f->groups; }

/* One slice per chunk of a field (a slice is written at once by all ranks), 256 per chunk of step
 * and time. A restart cuts the series back to append_rows slices. */
static hid_t series(mpc_fields *f, hid_t g, const char *name, hid_t type, int nd,
                    const hsize_t *inner, long append_rows)
{
    if (append_rows >= 0)
        return h5io_series_reopen(g, name, (hsize_t)append_rows, &f->rows);
    return h5io_series_create(g, name, type, nd, inner, nd ? 1 : 256);
}

void fields_open(mpc_fields *f, const mpc_comm *comm, const mpc_scene *sc, const mpc_domain *dom,
                 const char *path, long append_rows)
{
    memset(f, 0, sizeof *f);
    f->comm = comm;
    f->left = dom->left;
    f->right = dom->right;
    f->lx = sc->cells_x;
    f->ly = sc->cells_y;
    f->col0 = dom->col0;
    f->ncols = dom->ncols;
    f->groups = sc->has_vesicle ? 2 : 1;
    f->beads = sc->has_vesicle ? sc->beads : 0;
    f->nfields = 3 * f->groups;
    f->acc = mpc_calloc((size_t)fields_acc_len(f), sizeof(double));
    for (int k = 0; k < 2; k++)
        f->halo_in[k] = mpc_malloc((size_t)f->ly * 4 * f->groups * sizeof(double));
    int append = append_rows >= 0;
    hid_t fapl = H5IO_CHECK(-1, H5Pcreate(H5P_FILE_ACCESS));
    H5IO_CHECK(fapl, H5Pset_fapl_mpio(fapl, comm->comm, MPI_INFO_NULL));
    H5E_BEGIN_TRY
    {
        f->file = append ? H5Fopen(path, H5F_ACC_RDWR, fapl)
                         : H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
    }
    H5E_END_TRY;
    H5Pclose(fapl);
    if (comm_any(comm, f->file < 0))
        comm_fail_all(comm, "cannot %s the fields file %s (next to run.output); check the directory",
                      append ? "reopen" : "create", path);
    if (!append) {
        h5md_header(f->file);
        h5io_attr_string(f->file, "observables_file", h5io_base_name(sc->output));
    }
    hid_t g = h5io_group(f->file, "fields");
    f->step = series(f, g, "step", H5T_NATIVE_LLONG, 0, NULL, append_rows);
    f->time = series(f, g, "time", H5T_NATIVE_DOUBLE, 0, NULL, append_rows);
    const hsize_t inner[2] = {(hsize_t)f->lx, (hsize_t)f->ly};
    for (int k = 0; k < f->nfields; k++)
        f->value[k] = series(f, g, NAMES[k], H5T_NATIVE_FLOAT, 2, inner, append_rows);
    if (!append) {
        h5io_attr_vlstring(f->time, "unit", H5MD_UNIT_TIME);
        for (int k = 0; k < f->nfields; k++)
            h5io_attr_vlstring(f->value[k], "unit", k % 3 ? "a tau-1" : "a-2");
        xdmf_static(f);
    } else {
        xdmf_cut(f);
    }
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

/* xdmf/frame_<row>: the slice's fields as virtual datasets, the ring as a dataset. Collective. */
static void xdmf_frame(mpc_fields *f, const double *x, const double *y)
{
    char name[32], source[64];
    frame_name(f->rows, name, sizeof name);
    hid_t xg = h5io_group(f->file, "xdmf"), g = h5io_group(xg, name);
    for (int q = 0; q < f->nfields; q++) {
        snprintf(source, sizeof source, "/fields/%s", NAMES[q]);
        h5io_virtual_row(g, NAMES[q], source, (hsize_t)f->lx, (hsize_t)f->ly, f->rows);
    }
    if (f->beads && x) {
        const int root = f->comm->rank == 0, n = f->beads;
        const hsize_t dims[2] = {(hsize_t)n, 2}, zero[2] = {0};
        double *p = NULL;
        if (root) {
            double cx = 0;
            for (int i = 0; i < n; i++)
                cx += x[i] / n;
            double shift = f->lx * floor(cx / f->lx); /* the ring stays whole across the seam */
            p = mpc_malloc(2 * (size_t)n * sizeof *p);
            for (int i = 0; i < n; i++) {
                p[2 * i] = x[i] - shift;
                p[2 * i + 1] = y[i];
            }
        }
        h5io_write_block(g, "membrane", H5T_NATIVE_DOUBLE, 2, dims, zero, root ? dims : NULL, p);
        free(p);
    }
    H5Gclose(g);
    H5Gclose(xg);
}

void fields_write(mpc_fields *f, long step, double time, const double *x, const double *y)
{
    const int ly = f->ly, stride = 4 * f->groups, n = ly * stride;
    /* Halo columns go to the neighbour that owns them: -1 to the left, ncols to the right. */
    double *first = f->acc + (size_t)n, *last = f->acc + (size_t)f->ncols * n;
    if (f->comm->size > 1) {
        double *const send[2] = {f->acc, f->acc + (size_t)(f->ncols + 1) * n};
        const long long len[2] = {n, n};
        comm_neighbour_data(f->comm, COMM_HALO, f->left, f->right, send, len, f->halo_in, len);
        /* halo_in[0] came from the right (its column -1 is my last), halo_in[1] from the left */
        for (int k = 0; k < n; k++) {
            first[k] += f->halo_in[1][k];
            last[k] += f->halo_in[0][k];
        }
    } else {
        /* one rank: the halos are its own far columns */
        for (int k = 0; k < n; k++) {
            last[k] += f->acc[k];
            first[k] += f->acc[(size_t)(f->ncols + 1) * n + k];
        }
    }
    float *slab = mpc_malloc((size_t)f->ncols * ly * sizeof *slab);
    const hsize_t start[2] = {(hsize_t)f->col0, 0}, count[2] = {(hsize_t)f->ncols, (hsize_t)ly};
    double w = f->windows ? (double)f->windows : 1.0;
    for (int q = 0; q < f->nfields; q++) {
        int g = q / 3, kind = q % 3; /* 0 density, 1 vx, 2 vy */
        for (int c = 0; c < f->ncols; c++)
            for (int j = 0; j < ly; j++) {
                const double *a = f->acc + ((size_t)(c + 1) * ly + j) * stride + 4 * g;
                double v = kind == 0 ? a[0] / w : a[1] > 0 ? a[1 + kind] / a[1] : 0.0;
                slab[(size_t)c * ly + j] = (float)v;
            }
        h5io_series_append_all(f->value[q], H5T_NATIVE_FLOAT, f->rows, 1, start, count, slab);
    }
    free(slab);
    /* step and time: rank 0 writes, the others select nothing */
    long long stp = step;
    const int root = f->comm->rank == 0;
    h5io_series_append_all(f->step, H5T_NATIVE_LLONG, f->rows, root, NULL, NULL, &stp);
    h5io_series_append_all(f->time, H5T_NATIVE_DOUBLE, f->rows, root, NULL, NULL, &time);
    xdmf_frame(f, x, y);
    H5IO_CHECK(f->file, H5Fflush(f->file, H5F_SCOPE_GLOBAL));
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
    H5IO_CHECK(f->file, H5Fflush(f->file, H5F_SCOPE_GLOBAL)); /* checked, with the name */
    H5Fclose(f->file);
    free(f->acc);
    for (int k = 0; k < 2; k++)
        free(f->halo_in[k]);
    memset(f, 0, sizeof *f);
}
