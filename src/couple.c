/* couple.c — the solvent-membrane scattering (see couple.h): the bead grid, the nearest-bead and
 * nearest-bond searches, the three-body map and the two couplings that fire it. */
#include "couple.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"

void bead_grid_destroy(mpc_bead_grid *g)
{
    free(g->start);
    free(g->order);
    free(g->bin);
    free(g->ex);
    free(g->ey);
    free(g->l2);
    free(g->nx_);
    free(g->ny_);
    free(g->seen);
    free(g->xb);
    free(g->yb);
    memset(g, 0, sizeof *g);
}

/* Bonds b -> b + 1 for b in [b0, b1) (c = b + 1, or 0 for the last); the arrays as parameters, for
 * restrict to hold and the loop to vectorize. */
static void grid_bond_range(double *restrict ex, double *restrict ey, double *restrict l2,
                            double *restrict nx, double *restrict ny, const double *restrict x,
                            const double *restrict y, int b0, int b1, int wrap)
{
    for (int b = b0; b < b1; b++) {
        int c = wrap ? 0 : b + 1;
        ex[b] = x[c] - x[b];
        ey[b] = y[c] - y[b];
        l2[b] = ex[b] * ex[b] + ey[b] * ey[b];
        double l = sqrt(l2[b]);
        nx[b] = ey[b] / l; /* outward for a counter-clockwise ring */
        ny[b] = -ex[b] / l;
    }
}

/* The bonds' geometry from the beads as they are: the same expressions try_bond used per query,
 * once per build or follow. Returns the largest squared bond length. */
static double grid_bonds(mpc_bead_grid *g, const mpc_membrane *m)
{
    /* the last bond apart so that the loop vectorizes, and the maximum in four partial ones */
    const int n = m->n;
    grid_bond_range(g->ex, g->ey, g->l2, g->nx_, g->ny_, m->x, m->y, 0, n - 1, 0);
    grid_bond_range(g->ex, g->ey, g->l2, g->nx_, g->ny_, m->x, m->y, n - 1, n, 1);
    double top[4] = {0, 0, 0, 0};
    int b = 0;
    for (; b + 4 <= n; b += 4)
        for (int q = 0; q < 4; q++)
            top[q] = g->l2[b + q] > top[q] ? g->l2[b + q] : top[q];
    for (; b < n; b++)
        top[0] = g->l2[b] > top[0] ? g->l2[b] : top[0];
    double a = top[0] > top[1] ? top[0] : top[1], c = top[2] > top[3] ? top[2] : top[3];
    return a > c ? a : c;
}

/* A bond within r of a point has a bead within sqrt(r^2 + l^2 / 4) of it, and the 3 x 3 bins
 * around the point's hold every bead binned within h of it, drift away from where it is now. */
static double grid_cover(const mpc_bead_grid *g, double drift, double l2max)
{
    double c = (g->h - drift) * (g->h - drift) - 0.25 * l2max;
    return drift < g->h && c > 0 ? sqrt(c) : 0;
}

void bead_grid_build(mpc_bead_grid *g, const mpc_membrane *m, double rv, double lx)
{
    bead_grid_build_margin(g, m, rv, rv, lx);
}

void bead_grid_build_margin(mpc_bead_grid *g, const mpc_membrane *m, double rv, double margin,
                            double lx)
{
    /* plain comparisons: fmin/fmax are library calls at -O3 (the beads are finite) */
    double xmin = m->x[0], xmax = xmin, ymin = m->y[0], ymax = ymin;
    for (int i = 1; i < m->n; i++) {
        double x = m->x[i], y = m->y[i];
        xmin = x < xmin ? x : xmin;
        xmax = x > xmax ? x : xmax;
        ymin = y < ymin ? y : ymin;
        ymax = y > ymax ? y : ymax;
    }
    g->rv = rv;
    g->lx = lx;
    g->h = 2 * rv;
    g->x0 = xmin - margin;
    g->y0 = ymin - margin;
    g->nx = (int)((xmax - xmin + 2 * margin) / g->h) + 1;
    g->ny = (int)((ymax - ymin + 2 * margin) / g->h) + 1;
    size_t nbins = (size_t)g->nx * (size_t)g->ny;
    if (nbins + 1 > g->bins_capacity) {
        g->bins_capacity = nbins + 1 + nbins / 4;
        g->start = mpc_realloc(g->start, g->bins_capacity * sizeof *g->start);
    }
    const int n = m->n;
    if (n > g->beads_capacity) {
        g->beads_capacity = n;
        g->order = mpc_realloc(g->order, (size_t)n * sizeof *g->order);
        g->bin = mpc_realloc(g->bin, (size_t)n * sizeof *g->bin);
        double **arrays[] = {&g->ex, &g->ey, &g->l2, &g->nx_, &g->ny_, &g->xb, &g->yb};
        for (size_t k = 0; k < sizeof arrays / sizeof arrays[0]; k++)
            *arrays[k] = mpc_realloc(*arrays[k], (size_t)n * sizeof(double));
        g->seen = mpc_realloc(g->seen, (size_t)n * sizeof *g->seen);
        memset(g->seen, 0, (size_t)n * sizeof *g->seen);
        g->stamp = 0;
    }
    memset(g->start, 0, (nbins + 1) * sizeof *g->start);
    for (int i = 0; i < n; i++) {
        int bx = (int)((m->x[i] - g->x0) / g->h), by = (int)((m->y[i] - g->y0) / g->h);
        g->bin[i] = bx * g->ny + by;
        g->start[g->bin[i] + 1]++;
    }
    for (size_t b = 0; b < nbins; b++)
        g->start[b + 1] += g->start[b];
    for (int i = 0; i < n; i++)
        g->order[g->start[g->bin[i]]++] = i;
    for (size_t b = nbins; b > 0; b--)
        g->start[b] = g->start[b - 1];
    g->start[0] = 0;
    memcpy(g->xb, m->x, (size_t)n * sizeof *g->xb);
    memcpy(g->yb, m->y, (size_t)n * sizeof *g->yb);
    g->slack = 0;
    g->cover = grid_cover(g, 0, grid_bonds(g, m));
}

void bead_grid_follow(mpc_bead_grid *g, const mpc_membrane *m, double rv, double reach, double lx)
{
    const double slack = BEAD_GRID_SLACK * rv;
    if (g->nx > 0 && g->slack == slack && g->rv == rv) {
        double l2max = grid_bonds(g, m), d = membrane_farthest_from(m, g->xb, g->yb);
        double cover = grid_cover(g, d, l2max);
        if (d <= slack && cover >= reach) {
            g->cover = cover;
            return;
        }
    }
    bead_grid_build_margin(g, m, rv, reach + slack, lx);
    g->slack = slack;
}

double bead_grid_image(const mpc_bead_grid *g, double x)
{
    /* the image in [x0, x0 + lx); the ring's unwrapped x may be many periods away */
    double k = ceil((g->x0 - x) / g->lx);
    double xi = x + k * g->lx;
    return xi >= g->x0 + g->lx ? xi - g->lx : xi;
}

/* The bins [ix0, ix1] x [iy0, iy1] clipped to the grid, into r = {ix0, ix1, iy0, iy1}. */
static void clip_bins(const mpc_bead_grid *g, int ix0, int ix1, int iy0, int iy1, int r[4])
{
    r[0] = ix0 < 0 ? 0 : ix0;
    r[1] = ix1 >= g->nx ? g->nx - 1 : ix1;
    r[2] = iy0 < 0 ? 0 : iy0;
    r[3] = iy1 >= g->ny ? g->ny - 1 : iy1;
}

/* The bins that meet the square of side 2 r around (x, y) (x already the image in the grid). */
static void bins_of_square(const mpc_bead_grid *g, double x, double y, double r, int out[4])
{
    clip_bins(g, (int)floor((x - r - g->x0) / g->h), (int)floor((x + r - g->x0) / g->h),
              (int)floor((y - r - g->y0) / g->h), (int)floor((y + r - g->y0) / g->h), out);
}

int bead_grid_nearest(const mpc_bead_grid *g, const mpc_membrane *m, double x, double y,
                      const double *v)
{
    double fx = (x - g->x0) / g->h, fy = (y - g->y0) / g->h;
    if (fx < 0 || fy < 0 || fx >= g->nx || fy >= g->ny)
        return -1;
    int bx = (int)fx, by = (int)fy, best = -1, r[4];
    double best_d2 = g->rv * g->rv;
    clip_bins(g, bx - 1, bx + 1, by - 1, by + 1, r); /* the 3 x 3 block around the bin */
    for (int ix = r[0]; ix <= r[1]; ix++) {
        for (int iy = r[2]; iy <= r[3]; iy++) {
            size_t b = (size_t)ix * g->ny + iy;
            for (int k = g->start[b]; k < g->start[b + 1]; k++) {
                int j = g->order[k];
                double dx = m->x[j] - x, dy = m->y[j] - y, d2 = dx * dx + dy * dy;
                if (d2 < best_d2 &&
                    (!v || dx * (m->vx[j] - v[0]) + dy * (m->vy[j] - v[1]) < 0)) {
                    best_d2 = d2;
                    best = j;
                }
            }
        }
    }
    return best;
}

long bead_grid_bin(const mpc_bead_grid *g, double x, double y)
{
    double fx = (bead_grid_image(g, x) - g->x0) / g->h, fy = (y - g->y0) / g->h;
    if (!(fx >= 0 && fy >= 0 && fx < g->nx && fy < g->ny))
        return -1;
    return (long)fx * g->ny + (long)fy;
}

void bead_grid_mark(const mpc_bead_grid *g, const mpc_membrane *m, double r, unsigned char *mask)
{
    memset(mask, 0, (size_t)g->nx * (size_t)g->ny);
    for (int j = 0; j < m->n; j++) {
        int q[4];
        bins_of_square(g, m->x[j], m->y[j], r, q);
        for (int ix = q[0]; ix <= q[1]; ix++)
            if (q[3] >= q[2])
                memset(mask + (size_t)ix * g->ny + q[2], 1, (size_t)(q[3] - q[2] + 1));
    }
}

int bead_grid_any_within(const mpc_bead_grid *g, const mpc_membrane *m, double x, double y, double r)
{
    /* the image nearest the box's centre */
    double xc = g->x0 + 0.5 * g->nx * g->h;
    x += g->lx * round((xc - x) / g->lx);
    int q[4];
    bins_of_square(g, x, y, r, q);
    const double r2 = r * r;
    for (int ix = q[0]; ix <= q[1]; ix++)
        for (int iy = q[2]; iy <= q[3]; iy++) {
            size_t b = (size_t)ix * g->ny + iy;
            for (int k = g->start[b]; k < g->start[b + 1]; k++) {
                int j = g->order[k];
                double dx = m->x[j] - x, dy = m->y[j] - y;
                if (dx * dx + dy * dy < r2)
                    return 1;
            }
        }
    return 0;
}

void couple_three_body(const double m[3], const double x[3], const double y[3], double vx[3],
                       double vy[3])
{
    /* Positions relative to body 0 keep the lever arms (~r_v) free of the round-off of the
     * absolute coordinates. */
    double rx[3], ry[3], M = 0, cx = 0, cy = 0, px = 0, py = 0;
    for (int l = 0; l < 3; l++) {
        rx[l] = x[l] - x[0];
        ry[l] = y[l] - y[0];
        M += m[l];
        cx += m[l] * rx[l];
        cy += m[l] * ry[l];
        px += m[l] * vx[l];
        py += m[l] * vy[l];
    }
    cx /= M;
    cy /= M;
    double gx = px / M, gy = py / M, inertia = 0, lz = 0;
    for (int l = 0; l < 3; l++) {
        rx[l] -= cx;
        ry[l] -= cy;
        inertia += m[l] * (rx[l] * rx[l] + ry[l] * ry[l]);
        lz += m[l] * (rx[l] * (vy[l] - gy) - ry[l] * (vx[l] - gx));
    }
    double omega = inertia > 0 ? lz / inertia : 0.0;
    for (int l = 0; l < 3; l++) {
        vx[l] = 2 * (gx - omega * ry[l]) - vx[l];
        vy[l] = 2 * (gy + omega * rx[l]) - vy[l];
    }
}

/* One event: the three-body map on particle i (at the imaged position px, py) and beads j, k; the
 * beads' momentum change is added to (dpx, dpy), the event's virial -sum y dp_x to *virial and,
 * with skip not NULL, the particle flagged to skip the collision. */
static void scatter_event(mpc_solvent *s, mpc_membrane *m, size_t i, double px, double py, int j,
                          int k, double *dpx, double *dpy, unsigned char *skip, double *virial)
{
    double mass[3] = {s->mass[s->species[i]], m->mass, m->mass};
    double x[3] = {px, m->x[j], m->x[k]}, y[3] = {py, m->y[j], m->y[k]};
    double vx[3] = {s->vx[i], m->vx[j], m->vx[k]}, vy[3] = {s->vy[i], m->vy[j], m->vy[k]};
    double vx0[3] = {vx[0], vx[1], vx[2]};
    couple_three_body(mass, x, y, vx, vy);
    for (int l = 0; l < 3; l++) /* the impulses sum to zero: any origin */
        *virial -= y[l] * mass[l] * (vx[l] - vx0[l]);
    dpx[j] += m->mass * (vx[1] - m->vx[j]);
    dpy[j] += m->mass * (vy[1] - m->vy[j]);
    dpx[k] += m->mass * (vx[2] - m->vx[k]);
    dpy[k] += m->mass * (vy[2] - m->vy[k]);
    s->vx[i] = vx[0];
    s->vy[i] = vy[0];
    m->vx[j] = vx[1];
    m->vy[j] = vy[1];
    m->vx[k] = vx[2];
    m->vy[k] = vy[2];
    if (skip)
        skip[i] = 1;
}

size_t couple_scatter(mpc_solvent *s, mpc_membrane *m, const mpc_bead_grid *g, double *dpx,
                      double *dpy, unsigned char *skip, double *virial)
{
    size_t events = 0;
    const int n = m->n;
    const double y1 = g->y0 + g->ny * g->h;
    for (size_t i = 0; i < s->n; i++) {
        double py = s->y[i];
        if (py < g->y0 || py >= y1)
            continue; /* most particles: above or below the membrane's box */
        double px = bead_grid_image(g, s->x[i]);
        double v[2] = {s->vx[i], s->vy[i]};
        int j = bead_grid_nearest(g, m, px, py, v);
        if (j < 0)
            continue;
        int a = j ? j - 1 : n - 1, b = j + 1 < n ? j + 1 : 0;
        double da = hypot(m->x[a] - px, m->y[a] - py), db = hypot(m->x[b] - px, m->y[b] - py);
        int k = da < db ? a : b;
        scatter_event(s, m, i, px, py, j, k, dpx, dpy, skip, virial);
        events++;
    }
    return events;
}

/* Bond b -> b + 1 (mod n) against the point (x, y): fills h if it is nearer than h->dist2 (or as
 * near, through the same vertex, with the point further off the bond's line). */
static inline void try_bond(const mpc_bead_grid *g, const mpc_membrane *m, int b, double x,
                            double y, mpc_bond_hit *h)
{
    double l2 = g->l2[b];
    if (!(l2 > 0))
        return;
    int c = b + 1 < m->n ? b + 1 : 0;
    double px = x - m->x[b], py = y - m->y[b], nx = g->nx_[b], ny = g->ny_[b];
    /* the projection's side of each end without a division; t only for a bond kept */
    double dot = px * g->ex[b] + py * g->ey[b], d = px * nx + py * ny, d2;
    if (dot <= 0)
        d2 = px * px + py * py;
    else if (dot >= l2) {
        double qx = x - m->x[c], qy = y - m->y[c];
        d2 = qx * qx + qy * qy;
    } else
        d2 = d * d;
    if (d2 > h->dist2)
        return;
    if (d2 < h->dist2 || (h->j >= 0 && d2 == h->dist2 && fabs(d) > fabs(h->d))) {
        h->j = b;
        h->k = c;
        h->t = dot / l2;
        h->d = d;
        h->nx = nx;
        h->ny = ny;
        h->dist2 = d2;
    }
}

int bead_grid_nearest_bond(mpc_bead_grid *g, const mpc_membrane *m, double x, double y,
                           double reach, mpc_bond_hit *h)
{
    h->j = -1;
    h->dist2 = reach * reach;
    double fx = (x - g->x0) / g->h, fy = (y - g->y0) / g->h;
    if (fx < 0 || fy < 0 || fx >= g->nx || fy >= g->ny)
        return -1;
    /* A bond met again (from its other bead) cannot change the result: only a strictly better
     * bond replaces the best, so each bond is tried once, at its first meeting, as before. */
    if (++g->stamp == 0) {
        memset(g->seen, 0, (size_t)g->beads_capacity * sizeof *g->seen);
        g->stamp = 1;
    }
    const unsigned stamp = g->stamp;
    unsigned *seen = g->seen;
    int bx = (int)fx, by = (int)fy, n = m->n, r[4];
    clip_bins(g, bx - 1, bx + 1, by - 1, by + 1, r); /* the 3 x 3 block around the bin */
    for (int ix = r[0]; ix <= r[1]; ix++) {
        for (int iy = r[2]; iy <= r[3]; iy++) {
            size_t b = (size_t)ix * g->ny + iy;
            for (int q = g->start[b]; q < g->start[b + 1]; q++) {
                int j = g->order[q], a = j ? j - 1 : n - 1;
                if (seen[a] != stamp) {
                    seen[a] = stamp;
                    try_bond(g, m, a, x, y, h);
                }
                if (seen[j] != stamp) {
                    seen[j] = stamp;
                    try_bond(g, m, j, x, y, h);
                }
            }
        }
    }
    return h->j;
}

/* Whether a particle may be moved to lab x (any, wrapped later) and y: inside the channel and in
 * this rank's shifted columns, so that the collision's binning still finds it. */
static int may_move_to(const mpc_couple_bounds *bd, double x, double y)
{
    if (bd->ly > 0 && !(y > 0 && y < bd->ly))
        return 0;
    if (bd->ncols <= 0)
        return 1;
    double X = x + bd->sx;
    X -= bd->lx * floor(X / bd->lx);
    int col = (int)floor(X);
    return col >= bd->col0 && col < bd->col0 + bd->ncols;
}

size_t couple_scatter_normal(mpc_solvent *s, mpc_membrane *m, mpc_bead_grid *g,
                             const mpc_couple_bounds *bd, double *dpx, double *dpy,
                             unsigned char *skip, int skip_scattered, mpc_couple_ahead *ahead,
                             mpc_couple_counts *counts)
{
    size_t events = 0;
    const double rv = g->rv, reach = COUPLE_RETURN_REACH * rv;
    double far = ahead ? COUPLE_AHEAD_REACH * rv : reach;
    far = far < g->cover ? far : g->cover;
    far = far > reach ? far : reach; /* the search is exact to reach (bead_grid_follow) */
    const double y1 = g->y0 + g->ny * g->h;
    for (size_t i = 0; i < s->n; i++) {
        if (ahead) {
            /* it and the beads closed at most this much of its room since the last check */
            double speed = sqrt(s->vx[i] * s->vx[i] + s->vy[i] * s->vy[i]) + 2 * fabs(ahead->wall_speed);
            double room = ahead->room[i] - speed * ahead->since - ahead->moved;
            ahead->room[i] = room > 0 ? room : 0;
            if (room > 0)
                continue;
        }
        double py = s->y[i];
        if (py < g->y0 || py >= y1)
            continue;
        double px = bead_grid_image(g, s->x[i]);
        mpc_bond_hit h;
        /* the nearest bond within far, if within reach, is the nearest within reach */
        int found = bead_grid_nearest_bond(g, m, px, py, far, &h) >= 0;
        if (!found || h.dist2 > reach * reach) {
            /* outside the box a bond may be nearer than far (the beads drift after a build); a
             * margin for the round-off of the room's sums */
            int in_box = px >= g->x0 && px < g->x0 + g->nx * g->h;
            if (ahead)
                ahead->room[i] = found ? sqrt(h.dist2) - reach - 1e-9 * rv
                                       : in_box ? far - reach - 1e-9 * rv : 0;
            continue;
        }
        int j = h.j, k = h.k;
        double sigma = s->species[i] == 1 ? -1.0 : 1.0;
        int wrong = sigma * h.d < 0;
        if (!wrong && h.dist2 >= rv * rv)
            continue; /* on its side, beyond the layer */
        double vsx = (1 - h.t) * m->vx[j] + h.t * m->vx[k];
        double vsy = (1 - h.t) * m->vy[j] + h.t * m->vy[k];
        double un = (s->vx[i] - vsx) * h.nx + (s->vy[i] - vsy) * h.ny;
        if (sigma * un < 0) {
            scatter_event(s, m, i, px, py, j, k, dpx, dpy, skip_scattered ? skip : NULL,
                          counts ? &counts->virial : &(double){0});
            double v2 = s->vx[i] * s->vx[i] + s->vy[i] * s->vy[i];
            if (bd->join_speed2 > 0 && v2 > bd->join_speed2)
                skip[i] = 1;
            events++;
        }
        if (wrong) {
            /* Sent back by free flight along its (new) velocity to the mirror distance on its own
             * side of the bond's line: a free flight keeps momentum, angular momentum and energy. */
            if (counts)
                counts->wrong_side++;
            double wn = sigma * (s->vx[i] * h.nx + s->vy[i] * h.ny);
            double tau = wn > 0 ? 2 * fabs(h.d) / wn : INFINITY;
            double hop = tau * hypot(s->vx[i], s->vy[i]);
            if (tau <= bd->dt && hop <= COUPLE_RETURN_HOP * rv) {
                double xn = s->x[i] + tau * s->vx[i], yn = py + tau * s->vy[i];
                if (may_move_to(bd, xn, yn)) {
                    /* the hop is a free flight: its kinetic stress is an impulse virial's */
                    if (counts)
                        counts->virial -= s->mass[s->species[i]] * s->vx[i] * (yn - py);
                    xn -= bd->lx * floor(xn / bd->lx);
                    s->x[i] = xn < bd->lx ? xn : 0.0;
                    s->y[i] = yn;
                    if (counts)
                        counts->returned++;
                }
            }
            skip[i] = 1;
        }
    }
    return events;
}
