#include "domain.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cells.h"
#include "error.h"

#define FIELDS 5 /* x, y, vx, vy, species */

int domain_split(int cells_x, int size, int min_cols, double owner_load, int *col_start, char *err,
                 size_t errlen)
{
    /* Equal work: (cells_x + owner_load) / size per rank, rank 0's columns reduced by owner_load
     * (but never below min_cols, nor below an even share's half). */
    double share = (cells_x + owner_load) / size;
    int first = size > 1 ? (int)(share - owner_load + 0.5) : cells_x;
    int floor_cols = min_cols > cells_x / (2 * size) ? min_cols : cells_x / (2 * size);
    if (first < floor_cols)
        first = floor_cols;
    if (owner_load <= 0 || first > cells_x / size)
        first = cells_x / size;
    col_start[0] = 0;
    for (int r = 1; r <= size; r++)
        col_start[r] = first + (int)((long)(r - 1) * (cells_x - first) / (size - 1 > 0 ? size - 1 : 1));
    if (size == 1)
        col_start[1] = cells_x;
    int narrowest = cells_x;
    for (int r = 0; r < size; r++)
        if (col_start[r + 1] - col_start[r] < narrowest)
            narrowest = col_start[r + 1] - col_start[r];
    if (size > 1 && narrowest < min_cols) {
        snprintf(err, errlen,
                 "box.cells_x = %d split over %d ranks gives slabs of %d columns, but a particle can "
                 "cross up to %d columns in one step; use at most %d rank%s, a longer box or a "
                 "smaller solvent.dt",
                 cells_x, size, narrowest, min_cols, cells_x / min_cols > 0 ? cells_x / min_cols : 1,
                 cells_x / min_cols > 1 ? "s" : "");
        return -1;
    }
    return 0;
}

int domain_init(mpc_domain *d, const mpc_comm *comm, int cells_x, int min_cols, double owner_load, char *err,
                size_t errlen)
{
    memset(d, 0, sizeof *d);
    d->comm = comm;
    d->rank = comm->rank;
    d->size = comm->size;
    d->cells_x = cells_x;
    d->left = (d->rank - 1 + d->size) % d->size;
    d->right = (d->rank + 1) % d->size;
    d->col_start = mpc_malloc((size_t)(d->size + 1) * sizeof *d->col_start);
    int rc = domain_split(cells_x, d->size, min_cols, owner_load, d->col_start, err, errlen);
    d->col0 = d->col_start[d->rank];
    d->ncols = d->col_start[d->rank + 1] - d->col0;
    return rc;
}

void domain_destroy(mpc_domain *d)
{
    free(d->col_start);
    for (int k = 0; k < 2; k++) {
        free(d->send[k]);
        free(d->recv[k]);
    }
    memset(d, 0, sizeof *d);
}

int domain_owner(const mpc_domain *d, int col)
{
    int lo = 0, hi = d->size; /* col_start[lo] <= col < col_start[hi] */
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (col >= d->col_start[mid])
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

static void grow(double **buf, size_t *cap, size_t need)
{
    if (need <= *cap)
        return;
    size_t c = need + need / 2 + 64 * FIELDS;
    *buf = mpc_realloc(*buf, c * sizeof **buf);
    *cap = c;
}

void domain_migrate(mpc_domain *d, mpc_solvent *s, double sx, double lx)
{
    if (d->size == 1)
        return;
    size_t nsend[2] = {0, 0};
    long far = 0;
    char msg[300] = "";
    const int c0 = d->col0, c1 = d->col0 + d->ncols;
    /* x in [inner_lo, inner_hi) is certainly in this slab's columns (a margin far above the
     * rounding of x + sx): most particles are decided by two comparisons */
    const double inner_lo = c0 - sx + 1e-9, inner_hi = c1 - sx - 1e-9;

    for (size_t i = s->n; i-- > 0;) {
        if (s->x[i] >= inner_lo && s->x[i] < inner_hi)
            continue;
        int col = cells_column(s->x[i], sx, lx);
        if (col >= c0 && col < c1)
            continue;
        int owner = domain_owner(d, col), dir;
        if (owner == d->left && owner == d->right)
            dir = col < c0 ? 0 : 1;
        else if (owner == d->left)
            dir = 0;
        else if (owner == d->right)
            dir = 1;
        else {
            if (!far++)
                snprintf(msg, sizeof msg,
                         "a solvent particle (x = %.3f, v = (%.3g, %.3g)) jumped to column %d, more "
                         "than one slab away from this rank's columns [%d, %d); reduce solvent.dt or "
                         "use fewer ranks",
                         s->x[i], s->vx[i], s->vy[i], col, c0, c1);
            continue;
        }
        grow(&d->send[dir], &d->send_cap[dir], (nsend[dir] + 1) * FIELDS);
        double *p = d->send[dir] + nsend[dir] * FIELDS;
        p[0] = s->x[i];
        p[1] = s->y[i];
        p[2] = s->vx[i];
        p[3] = s->vy[i];
        p[4] = s->species[i];
        nsend[dir]++;
        solvent_remove(s, i);
    }
    comm_check_all(d->comm, far > 0, msg);

    /* Counts, then data: direction 0 goes to the left neighbour and arrives from the right one. */
    long long out[2] = {(long long)nsend[0], (long long)nsend[1]}, in[2];
    comm_neighbour_counts(d->comm, COMM_MIGRATE, d->left, d->right, out, in);
    for (int k = 0; k < 2; k++)
        grow(&d->recv[k], &d->recv_cap[k], (size_t)in[k] * FIELDS);
    long long out_doubles[2] = {out[0] * FIELDS, out[1] * FIELDS};
    long long in_doubles[2] = {in[0] * FIELDS, in[1] * FIELDS};
    comm_neighbour_data(d->comm, COMM_MIGRATE, d->left, d->right, d->send, out_doubles, d->recv,
                        in_doubles);

    solvent_reserve(s, s->n + (size_t)(in[0] + in[1]));
    for (int k = 0; k < 2; k++)
        for (long long j = 0; j < in[k]; j++) {
            const double *p = d->recv[k] + j * FIELDS;
            solvent_append(s, p[0], p[1], p[2], p[3], (int)p[4]);
        }
    d->sent_total += out[0] + out[1];
}
