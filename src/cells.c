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
    c->start = mpc_calloc(c->ncells + 1, sizeof *c->start);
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

size_t cells_bin(mpc_cells *c, const mpc_solvent *s, const mpc_geometry *geo, double sx, double sy,
                 const unsigned char *skip)
{
    reserve(c, s->n);
    c->sx = sx;
    c->sy = sy;
    const double lx = geo->lx, ly = geo->ly;
    const int nrows = c->nrows, rowoff = c->walls ? 1 : 0;
    size_t outside = 0;
    size_t *start = c->start;
    memset(start, 0, (c->ncells + 1) * sizeof *start);

    for (size_t i = 0; i < s->n; i++) {
        if (skip && skip[i]) {
            c->cell[i] = -1;
            continue;
        }
        double X = wrap_periodic(s->x[i] + sx, lx);
        double Y = c->walls ? s->y[i] + sy : wrap_periodic(s->y[i] + sy, ly);
        double fx = floor(X), fy = floor(Y);
        int col = (int)fx - c->col0, row = (int)fy + rowoff;
        if (col < 0 || col >= c->ncols || row < 0 || row >= nrows) {
            c->cell[i] = -1;
            outside++;
            continue;
        }
        int cell = col * nrows + row;
        c->cell[i] = cell;
        c->rx[i] = X - fx;
        c->ry[i] = Y - fy;
        start[cell + 1]++;
    }
    for (size_t k = 0; k < c->ncells; k++)
        start[k + 1] += start[k];
    /* Fill using a running cursor per cell: start[k] is advanced, then restored. */
    for (size_t i = 0; i < s->n; i++) {
        int cell = c->cell[i];
        if (cell >= 0)
            c->order[start[cell]++] = i;
    }
    for (size_t k = c->ncells; k > 0; k--)
        start[k] = start[k - 1];
    start[0] = 0;
    return outside;
}
