#include "cells.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"

void cells_init(mpc_cells *c, const mpc_geometry *geo, int col0, int ncols)
{
    memset(c, 0, sizeof *c);
    c->col0 = col0;
    c->ncols = ncols;
    c->walls = geo->walls;
    c->nrows = (int)geo->ly + (geo->walls ? 2 : 0);
    c->ncells = (size_t)ncols * (size_t)c->nrows;
    c->start = mpc_calloc(c->ncells + 2, sizeof *c->start);
}

void cells_destroy(mpc_cells *c)
{
    free(c->start);
    free(c->order);
    free(c->cell);
    free(c->rx);
    free(c->ry);
    memset(c, 0, sizeof *c);
}

static void reserve(mpc_cells *c, size_t n)
{
    if (n <= c->capacity && c->order)
        return;
    size_t cap = n + n / 4 + 64;
    c->order = mpc_realloc(c->order, cap * sizeof *c->order);
    c->cell = mpc_realloc(c->cell, cap * sizeof *c->cell);
    c->rx = mpc_realloc(c->rx, cap * sizeof *c->rx);
    c->ry = mpc_realloc(c->ry, cap * sizeof *c->ry);
    c->capacity = cap;
}

/* Shifted cell coordinates of (x, y): the column and row before the offsets col0 and rowoff, and the
 * offsets inside the cell. Truncation instead of floor (a library call without SSE4.1): X >= 0, and
 * with walls Y > -1. */
static inline void shifted(double x, double y, double sx, double sy, double lx, double ly, int walls,
                           int *col, int *row, double *ox, double *oy)
{
    double X = wrap_periodic(x + sx, lx);
    double Y = walls ? y + sy : wrap_periodic(y + sy, ly);
    *col = (int)X;
    *row = walls ? (int)(Y + 1.0) - 1 : (int)Y;
    *ox = X - *col;
    *oy = Y - *row;
}

size_t cells_bin(mpc_cells *c, mpc_solvent *s, const mpc_geometry *geo, double sx, double sy,
                 const unsigned char *skip)
{
    reserve(c, s->n);
    c->sx = sx;
    c->sy = sy;
    const double lx = geo->lx, ly = geo->ly;
    const int nrows = c->nrows, rowoff = c->walls ? 1 : 0, out = (int)c->ncells, walls = c->walls;
    const size_t n = s->n;
    size_t outside = 0;
    size_t *start = c->start;
    int *restrict cellof = c->cell;
    memset(start, 0, (c->ncells + 2) * sizeof *start);

    for (size_t i = 0; i < n; i++) {
        int cell = out;
        if (!skip || !skip[i]) {
            int col, row;
            double ox, oy;
            shifted(s->x[i], s->y[i], sx, sy, lx, ly, walls, &col, &row, &ox, &oy);
            col -= c->col0;
            row += rowoff;
            if (col < 0 || col >= c->ncols || row < 0 || row >= nrows)
                outside++;
            else
                cell = col * nrows + row;
        }
        cellof[i] = cell;
        start[cell + 1]++;
    }
    for (size_t k = 0; k <= c->ncells; k++)
        start[k + 1] += start[k];
    /* Scatter into the spare arrays with a running cursor per cell (start[k] is advanced, then
     * restored). The offsets are recomputed rather than stored by the first pass: less memory
     * traffic. */
    const double *restrict x = s->x, *restrict y = s->y, *restrict vx = s->vx, *restrict vy = s->vy;
    const unsigned char *restrict sp = s->species;
    double *restrict x2 = s->x2, *restrict y2 = s->y2, *restrict vx2 = s->vx2, *restrict vy2 = s->vy2;
    double *restrict rx = c->rx, *restrict ry = c->ry;
    unsigned char *restrict sp2 = s->species2;
    size_t *restrict order = c->order;
    for (size_t i = 0; i < n; i++) {
        int cell = cellof[i];
        size_t j = start[cell]++;
        order[j] = i;
        x2[j] = x[i];
        y2[j] = y[i];
        vx2[j] = vx[i];
        vy2[j] = vy[i];
        sp2[j] = sp[i];
        int col, row;
        double ox = 0, oy = 0;
        if (cell != out)
            shifted(x[i], y[i], sx, sy, lx, ly, walls, &col, &row, &ox, &oy);
        rx[j] = ox;
        ry[j] = oy;
    }
    for (size_t k = c->ncells + 1; k > 0; k--)
        start[k] = start[k - 1];
    start[0] = 0;
    solvent_swap_spare(s);
    return outside;
}
