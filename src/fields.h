/* fields.h — time-averaged flow fields on the cell grid, written collectively with parallel HDF5
 * (MPI-IO) to OUTPUT.fields.h5. Talks MPI: the halo sums through comm.h, the file through MPI-IO.
 *
 * Every profile_every steps each rank adds, per lab-frame cell (floor x, floor y), the mass and the
 * momentum of its particles (all species, and the inner fluid apart when there is one). A rank holds
 * the columns of its slab plus one on each side, because the grid shift lets a particle of its
 * shifted columns sit in a neighbour's lab column; before writing, those halo columns are sent to
 * the neighbour and added. Every run.fields_every steps the window means are written as one
 * time slice of fields/<name> [T][cells_x][cells_y] (with fields/step and fields/time), each rank
 * writing its slab's hyperslab.
 * Names: density (particles per cell), velocity_x, velocity_y (mass-weighted), and with an inner
 * fluid density_inner, velocity_x_inner, velocity_y_inner.
 *
 * The file is an H5MD file of its own (h5md/ with the units module, a unit on every dataset, the
 * attribute observables_file naming the OUTPUT.h5 it belongs to). For the XDMF readers, which take
 * no hyperslab of a series, xdmf/ holds per slice k a group frame_<k> of plain datasets: each field
 * [cells_x][cells_y] as a virtual view of fields/<name>[k] (no copy), and with a vesicle the ring
 * at that step, membrane [N_p][2], x shifted by a multiple of L_x so that its centre lies in
 * [0, L_x); xdmf/points [cells_x + 1][cells_y + 1][2] the cell corners and xdmf/ring [1][N_p] the
 * polygon's node list.
 */
#ifndef MPC_FIELDS_H
#define MPC_FIELDS_H

#include <hdf5.h>

#include "comm.h"
#include "domain.h"
#include "scene.h"
#include "solvent.h"

#define FIELDS_MAX 6

typedef struct {
    const mpc_comm *comm;
    int left, right;
    int lx, ly, col0, ncols, groups; /* groups: 1 (all) or 2 (all, inner) */
    double *acc;                      /* [(ncols + 2) * ly][3 * groups]: count, mass, px, py... */
    double *halo_in[2];               /* the neighbours' halos: [0] from the right, [1] from the left */
    long windows;                     /* accumulations in the current window */
    hid_t file, value[FIELDS_MAX], step, time;
    hsize_t rows;
    int nfields;
    int beads; /* 0 without a vesicle */
} mpc_fields;

/* Accumulator length per rank (for checkpoints). */
int fields_acc_len(const mpc_fields *f);
/* Collective over comm (kept by pointer: it must outlive f). Creates path, or for a restart
 * (append_rows >= 0) reopens it and cuts it back to append_rows slices. dom gives the slab and the
 * neighbours. */
void fields_open(mpc_fields *f, const mpc_comm *comm, const mpc_scene *sc, const mpc_domain *dom,
                 const char *path, long append_rows);
void fields_accumulate(mpc_fields *f, const mpc_solvent *s);
/* Collective: writes the window means as a new time slice, its xdmf/frame_<k> (with the ring
 * x, y of beads beads, the same on every rank; NULL without a vesicle) and clears the window. */
void fields_write(mpc_fields *f, long step, double time, const double *x, const double *y);
/* The field names of the fields file, in order (f->nfields of them). */
const char *fields_name(int k);
void fields_close(mpc_fields *f);
/* The fields file of an output file name ("run.h5" -> "run.fields.h5"). */
void fields_path(const char *output, char *buf, size_t len);

#endif
