/* cells.h — binning of a rank's particles into the cells of the shifted collision grid.
 *
 * The grid is shifted by (sx, sy), each in [-1/2, 1/2]: a particle at x lies in shifted column
 * floor(wrap(x + sx)). A rank owns columns [col0, col0 + ncols). With walls the grid has two extra
 * rows, for the cells cut by each wall: row r holds shifted y in [r - 1, r). Binning is an out-of-
 * place counting sort that moves the particles themselves into cell order: afterwards particles
 * start[c] .. start[c+1]-1 of the solvent are those of cell c, and the particles left out (skipped or
 * outside) follow from start[ncells] on. The collision then reads every array contiguously. No
 * permutation is kept (nothing per particle lives outside the solvent's arrays, and the sort is the
 * costliest pass of the step). The particles move only a little between steps, so the sort's writes are nearly
 * sequential. The offsets of particles inside their cell (for angular momentum: small numbers, no
 * wrap) are computed by cells_offsets for the cells that need them, not stored by the sort.
 */
#ifndef MPC_CELLS_H
#define MPC_CELLS_H

#include <stddef.h>

#include "solvent.h"
#include "stream.h"

typedef struct {
    int col0, ncols, nrows, walls;
    double lx, ly;
    double sx, sy;
    size_t ncells;
    size_t *start;   /* ncells + 2: the left-out particles are a last bucket */
    int *cell;       /* cell of each particle before the sort (ncells: left out); the sort is
                      * stable, so this gives the permutation (tests/test_transport.c) */
    size_t capacity;
} mpc_cells;

void cells_init(mpc_cells *c, const mpc_geometry *geo, int col0, int ncols);
void cells_destroy(mpc_cells *c);
/* Bins the particles of s for shift (sx, sy), reordering s into cell order. Particles with
 * skip[i] != 0 (skip may be NULL, indexed before the sort) are left out. Returns the number of
 * particles outside this rank's columns (0 unless migration failed); those are left out too. */
size_t cells_bin(mpc_cells *c, mpc_solvent *s, const mpc_geometry *geo, double sx, double sy,
                 const unsigned char *skip);

/* In two parts, so that a rank can collide most of its cells while the vesicle's owner still works
 * on the particles near the membrane. cells_bin_deferred bins as cells_bin (no skip) but leaves out,
 * with the particles outside, those in the cells marked in defer (ncells entries): they follow from
 * start[ncells] on, and the marked cells are empty. After the collision of the others and with
 * particles appended to s, cells_bin_tail bins the particles from index first (= start[ncells] of
 * the first part) into their cells; skip (may be NULL) is indexed from first; every cell not marked
 * is then empty. Returns the number outside this rank's columns; *misplaced counts the binned
 * particles that fell into a cell not marked in defer (already collided: 0 unless the marking was
 * wrong). */
size_t cells_bin_deferred(mpc_cells *c, mpc_solvent *s, const mpc_geometry *geo, double sx,
                          double sy, const unsigned char *defer);
size_t cells_bin_tail(mpc_cells *c, mpc_solvent *s, const mpc_geometry *geo, size_t first,
                      const unsigned char *skip, const unsigned char *defer, size_t *misplaced);

/* The lab position of cell `cell`'s lower left corner (x not wrapped into the period). */
static inline void cells_corner(const mpc_cells *c, size_t cell, double *x0, double *y0)
{
    const int row = (int)(cell % (size_t)c->nrows);
    *x0 = c->col0 + (double)(cell / (size_t)c->nrows) - c->sx;
    *y0 = row - (c->walls ? 1 : 0) - c->sy;
}

/* Offsets in [0, 1) (to round-off) inside cell `cell` of its n particles at lab positions x, y (the
 * solvent's arrays from start[cell] on, after cells_bin), written to rx, ry. */
static inline void cells_offsets(const mpc_cells *c, size_t cell, int n, const double *x,
                                 const double *y, double *rx, double *ry)
{
    double x0, y0;
    cells_corner(c, cell, &x0, &y0);
    for (int i = 0; i < n; i++) {
        double dx = x[i] - x0, dy = y[i] - y0;
        /* across the periodic seam the offset is off by a period; the margins keep round-off at a
         * cell edge (-1e-16, 1 + 1e-16) from being taken for that (periods >= 2) */
        rx[i] = dx < -0.5 ? dx + c->lx : dx > 1.5 ? dx - c->lx : dx;
        ry[i] = c->walls ? dy : dy < -0.5 ? dy + c->ly : dy > 1.5 ? dy - c->ly : dy;
    }
}

/* Shifted column of lab position x. */
static inline int cells_column(double x, double sx, double lx)
{
    int col = (int)wrap_periodic(x + sx, lx);
    return col >= (int)lx ? (int)lx - 1 : col;
}

/* With walls: the rows cut by the bottom and top walls, and the fraction f of those cells on the
 * wall side (the bottom cell is wall for offsets ry < f, the top one for ry >= f). */
static inline void cells_wall_rows(const mpc_cells *c, int *bottom, int *top, double *f)
{
    double fl = __builtin_floor(c->sy);
    *bottom = (int)fl + 1;
    *top = c->nrows - 2 + (int)fl + 1;
    *f = c->sy - fl;
}

#endif
