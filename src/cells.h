/* cells.h — binning of a rank's particles into the cells of the shifted collision grid.
 *
 * The grid is shifted by (sx, sy), each in [-1/2, 1/2]: a particle at x lies in shifted column
 * floor(wrap(x + sx)). A rank owns columns [col0, col0 + ncols). With walls the grid has two extra
 * rows, for the cells cut by each wall: row r holds shifted y in [r - 1, r). Binning is an out-of-
 * place counting sort that moves the particles themselves into cell order: afterwards particles
 * start[c] .. start[c+1]-1 of the solvent are those of cell c, and the particles left out (skipped or
 * outside) follow from start[ncells] on. The collision then reads every array contiguously. order[j]
 * is the index particle j had before the sort (for per-particle data kept outside the solvent, e.g.
 * in tests). rx, ry hold each particle's offset inside its cell, in the new order, which the
 * collision uses for angular momentum (small numbers, no wrap). The particles move only a little
 * between steps, so the sort's writes are nearly sequential.
 */
#ifndef MPC_CELLS_H
#define MPC_CELLS_H

#include <stddef.h>

#include "solvent.h"
#include "stream.h"

typedef struct {
    int col0, ncols, nrows, walls;
    double sx, sy;
    size_t ncells;
    size_t *start;   /* ncells + 2: the left-out particles are a last bucket */
    size_t *order;   /* index before the sort of each particle */
    int *cell;       /* scratch: cell of each particle before the sort */
    double *rx, *ry; /* offset of each particle in its cell, in [0, 1), in cell order */
    size_t capacity;
} mpc_cells;

void cells_init(mpc_cells *c, const mpc_geometry *geo, int col0, int ncols);
void cells_destroy(mpc_cells *c);
/* Bins the particles of s for shift (sx, sy), reordering s into cell order. Particles with
 * skip[i] != 0 (skip may be NULL, indexed before the sort) are left out. Returns the number of
 * particles outside this rank's columns (0 unless migration failed); those are left out too. */
size_t cells_bin(mpc_cells *c, mpc_solvent *s, const mpc_geometry *geo, double sx, double sy,
                 const unsigned char *skip);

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
