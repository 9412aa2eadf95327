#include "collide.h"

#include <gsl/gsl_randist.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"

void collide_cell(int n, const double *rx, const double *ry, double *vx, double *vy, const double *m,
                  const mpc_collision *rule, gsl_rng *r, double *wx, double *wy)
{
    if (n < 2)
        return;
    double M = 0, px = 0, py = 0, sx = 0, sy = 0, prx = 0, pry = 0;
    double lv = 0, lr = 0, irr = 0;
    for (int i = 0; i < n; i++) {
        double mi = m[i], sd = sqrt(rule->kT / mi);
        wx[i] = gsl_ran_gaussian_ziggurat(r, sd);
        wy[i] = gsl_ran_gaussian_ziggurat(r, sd);
        M += mi;
        px += mi * vx[i];
        py += mi * vy[i];
        prx += mi * wx[i];
        pry += mi * wy[i];
        if (rule->angular) {
            sx += mi * rx[i];
            sy += mi * ry[i];
            lv += mi * (rx[i] * vy[i] - ry[i] * vx[i]);
            lr += mi * (rx[i] * wy[i] - ry[i] * wx[i]);
            irr += mi * (rx[i] * rx[i] + ry[i] * ry[i]);
        }
    }
    /* Velocity each particle keeps besides its own random draw. */
    double cx = (px - prx) / M, cy = (py - pry) / M;
    if (!rule->angular) {
        for (int i = 0; i < n; i++) {
            vx[i] = cx + wx[i];
            vy[i] = cy + wy[i];
        }
        return;
    }
    double X = sx / M, Y = sy / M;
    double inertia = irr - M * (X * X + Y * Y);
    /* Angular momentum about the centre of mass of (v - v^R). */
    double dl = (lv - lr) - (X * (py - pry) - Y * (px - prx));
    double omega = inertia > 0 ? dl / inertia : 0.0;
    for (int i = 0; i < n; i++) {
        double xc = rx[i] - X, yc = ry[i] - Y;
        vx[i] = cx + wx[i] - omega * yc;
        vy[i] = cy + wy[i] + omega * xc;
    }
}

static void scratch_reserve(mpc_cell_scratch *w, size_t n)
{
    if (n <= w->capacity)
        return;
    size_t cap = n + 32;
    double **arrays[] = {&w->rx, &w->ry, &w->vx, &w->vy, &w->m, &w->wx, &w->wy};
    for (size_t k = 0; k < sizeof arrays / sizeof arrays[0]; k++)
        *arrays[k] = mpc_realloc(*arrays[k], cap * sizeof(double));
    w->capacity = cap;
}

void cell_scratch_destroy(mpc_cell_scratch *w)
{
    free(w->rx);
    free(w->ry);
    free(w->vx);
    free(w->vy);
    free(w->m);
    free(w->wx);
    free(w->wy);
    memset(w, 0, sizeof *w);
}

/* Appends the virtual particles of a cut cell: wall side ry in [lo, hi), mean velocity (u, 0). */
static int add_virtual(mpc_cell_scratch *w, int n, double lo, double hi, double u,
                       const mpc_collision *rule, gsl_rng *r)
{
    unsigned int k = gsl_ran_poisson(r, rule->density * (hi - lo));
    scratch_reserve(w, (size_t)n + k);
    double sd = sqrt(rule->kT); /* virtual particles have the solvent mass m_out = 1 */
    for (unsigned int j = 0; j < k; j++, n++) {
        w->rx[n] = gsl_rng_uniform(r);
        w->ry[n] = lo + (hi - lo) * gsl_rng_uniform(r);
        w->vx[n] = u + gsl_ran_gaussian_ziggurat(r, sd);
        w->vy[n] = gsl_ran_gaussian_ziggurat(r, sd);
        w->m[n] = 1.0;
    }
    return n;
}

void collide_solvent(mpc_solvent *s, const mpc_cells *c, const mpc_geometry *geo,
                     const mpc_collision *rule, gsl_rng *r, mpc_cell_scratch *w,
                     mpc_wall_momentum *dp, mpc_temperature_sums *t)
{
    int bottom = -1, top = -1;
    double f = 0;
    if (c->walls)
        cells_wall_rows(c, &bottom, &top, &f);
    double bx = 0, by = 0, tx = 0, ty = 0, ke = 0, dof = 0;

    for (size_t cell = 0; cell < c->ncells; cell++) {
        size_t b = c->start[cell], e = c->start[cell + 1];
        int nreal = (int)(e - b);
        if (nreal == 0)
            continue;
        scratch_reserve(w, (size_t)nreal);
        for (int j = 0; j < nreal; j++) {
            size_t i = c->order[b + j];
            w->rx[j] = c->rx[i];
            w->ry[j] = c->ry[i];
            w->vx[j] = s->vx[i];
            w->vy[j] = s->vy[i];
            w->m[j] = s->mass[s->species[i]];
        }
        int row = (int)(cell % (size_t)c->nrows);
        int n = nreal;
        if (row == bottom)
            n = add_virtual(w, n, 0.0, f, -geo->wall_speed, rule, r);
        else if (row == top)
            n = add_virtual(w, n, f, 1.0, geo->wall_speed, rule, r);
        scratch_reserve(w, (size_t)n);

        double p0x = 0, p0y = 0;
        if (row == bottom || row == top)
            for (int j = 0; j < nreal; j++) {
                p0x += w->m[j] * w->vx[j];
                p0y += w->m[j] * w->vy[j];
            }
        collide_cell(n, w->rx, w->ry, w->vx, w->vy, w->m, rule, r, w->wx, w->wy);

        double p1x = 0, p1y = 0, mr = 0;
        for (int j = 0; j < nreal; j++) {
            size_t i = c->order[b + j];
            s->vx[i] = w->vx[j];
            s->vy[i] = w->vy[j];
            p1x += w->m[j] * w->vx[j];
            p1y += w->m[j] * w->vy[j];
            mr += w->m[j];
        }
        if (row == bottom) {
            bx += p1x - p0x; /* zero when the draw gave no virtual particle */
            by += p1y - p0y;
        } else if (row == top) {
            tx += p1x - p0x;
            ty += p1y - p0y;
        } else if (t && nreal >= 2) {
            double ux = p1x / mr, uy = p1y / mr;
            for (int j = 0; j < nreal; j++) {
                double dx = w->vx[j] - ux, dy = w->vy[j] - uy;
                ke += w->m[j] * (dx * dx + dy * dy);
            }
            dof += 2.0 * (nreal - 1);
        }
    }
    dp->bottom[0] += bx;
    dp->bottom[1] += by;
    dp->top[0] += tx;
    dp->top[1] += ty;
    if (t) {
        t->thermal_energy += ke;
        t->dof += dof;
    }
}
