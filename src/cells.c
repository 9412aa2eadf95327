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
    c->lx = geo->lx;
    c->ly = geo->ly;
    c->nrows = (int)geo->ly + (geo->walls ? 2 : 0);
    c->ncells = (size_t)ncols * (size_t)c->nrows;
    c->start = mpc_calloc(c->ncells + 2, sizeof *c->start);
}

void cells_destroy(mpc_cells *c)
{
    free(c->start);
    free(c->cell);
    memset(c, 0, sizeof *c);
}

static void reserve(mpc_cells *c, size_t n)
{
    if (n <= c->capacity && c->cell)
        return;
    size_t cap = n + n / 4 + 64;
    c->cell = mpc_realloc(c->cell, cap * sizeof *c->cell);
    c->capacity = cap;
}

/* From the counts in c->start (cell k's in start[k + 1], start[0] = first), the particles
 * [first, s->n) into the spare arrays in cell order, with a running cursor per cell (start[k] is
 * advanced, then restored: start[k] is then cell k's first particle). */
static void scatter_to_cells(mpc_cells *c, mpc_solvent *s, size_t first)
{
    size_t *start = c->start;
    const int *restrict cellof = c->cell;
    for (size_t k = 0; k <= c->ncells; k++)
        start[k + 1] += start[k];
    const double *restrict x = s->x, *restrict y = s->y, *restrict vx = s->vx, *restrict vy = s->vy;
    const unsigned char *restrict sp = s->species;
    double *restrict x2 = s->x2, *restrict y2 = s->y2, *restrict vx2 = s->vx2, *restrict vy2 = s->vy2;
    unsigned char *restrict sp2 = s->species2;
    for (size_t i = first; i < s->n; i++) {
        size_t j = start[cellof[i]]++;
        x2[j] = x[i];
        y2[j] = y[i];
        vx2[j] = vx[i];
        vy2[j] = vy[i];
        sp2[j] = sp[i];
    }
    for (size_t k = c->ncells + 1; k > 0; k--)
        start[k] = start[k - 1];
    start[0] = first;
}

static size_t bin_all(mpc_cells *c, mpc_solvent *s, const mpc_geometry *geo, double sx,
                      double sy, const unsigned char *skip, const unsigned char *defer)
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
            /* truncation instead of floor (a library call without SSE4.1): X >= 0, and with walls
             * Y > -1 */
            double X = wrap_periodic(s->x[i] + sx, lx);
            double Y = walls ? s->y[i] + sy : wrap_periodic(s->y[i] + sy, ly);
            int col = (int)X - c->col0, row = (walls ? (int)(Y + 1.0) - 1 : (int)Y) + rowoff;
            if (col < 0 || col >= c->ncols || row < 0 || row >= nrows)
                outside++;
            else if (!defer || !defer[col * nrows + row])
                cell = col * nrows + row;
        }
        cellof[i] = cell;
        start[cell + 1]++;
    }
    scatter_to_cells(c, s, 0);
    solvent_swap_spare(s);
    return outside;
}

size_t cells_bin(mpc_cells *c, mpc_solvent *s, const mpc_geometry *geo, double sx, double sy,
                 const unsigned char *skip)
{
    return bin_all(c, s, geo, sx, sy, skip, NULL);
}

size_t cells_bin_deferred(mpc_cells *c, mpc_solvent *s, const mpc_geometry *geo, double sx,
                          double sy, const unsigned char *defer)
{
    return bin_all(c, s, geo, sx, sy, NULL, defer);
}

size_t cells_bin_tail(mpc_cells *c, mpc_solvent *s, const mpc_geometry *geo, size_t first,
                      const unsigned char *skip, const unsigned char *defer, size_t *misplaced)
{
    reserve(c, s->n);
    const double lx = geo->lx, ly = geo->ly, sx = c->sx, sy = c->sy;
    const int nrows = c->nrows, rowoff = c->walls ? 1 : 0, out = (int)c->ncells, walls = c->walls;
    const size_t n = s->n;
    size_t outside = 0, wrong = 0;
    size_t *start = c->start;
    int *restrict cellof = c->cell;
    memset(start, 0, (c->ncells + 2) * sizeof *start);
    start[0] = first; /* the cells binned before are now empty: their particles lie below first */
    for (size_t i = first; i < n; i++) {
        int cell = out;
        if (!skip || !skip[i - first]) {
            double X = wrap_periodic(s->x[i] + sx, lx);
            double Y = walls ? s->y[i] + sy : wrap_periodic(s->y[i] + sy, ly);
            int col = (int)X - c->col0, row = (walls ? (int)(Y + 1.0) - 1 : (int)Y) + rowoff;
            if (col < 0 || col >= c->ncols || row < 0 || row >= nrows)
                outside++;
            else {
                cell = col * nrows + row;
                wrong += !defer[cell];
            }
        }
        cellof[i] = cell;
        start[cell + 1]++;
    }
    scatter_to_cells(c, s, first);
    /* back into place: only the tail moved */
    size_t m = n - first;
    memcpy(s->x + first, s->x2 + first, m * sizeof *s->x2);
    memcpy(s->y + first, s->y2 + first, m * sizeof *s->y2);
    memcpy(s->vx + first, s->vx2 + first, m * sizeof *s->vx2);
    memcpy(s->vy + first, s->vy2 + first, m * sizeof *s->vy2);
    memcpy(s->species + first, s->species2 + first, m * sizeof *s->species2);
    *misplaced = wrong;
    return outside;
}
