#include "collide.h"

#include <gsl/gsl_randist.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"
#include "rng.h"
#include "stressstrip.h"

mpc_collision collide_rule(const mpc_scene *sc)
{
    double a = sc->srd_angle * M_PI / 180.0;
    return (mpc_collision){.angular = sc->collision == MPC_AT_PLUS_A, .srd = sc->collision == MPC_SRD,
                           .srd_thermostat = sc->srd_thermostat, .srd_cos = cos(a),
                           .srd_sin = sin(a), .kT = sc->kT, .density = sc->density};
}

void collide_species_init(collide_species *t, const double *mass, double kT)
{
    for (int k = 0; k <= MPC_MAX_SPECIES; k++) {
        t->mass[k] = k == COLLIDE_VIRTUAL ? 1.0 : mass[k];
        t->sd[k] = sqrt(kT / t->mass[k]);
    }
}

/* SRD: rotate the velocities relative to u by +-alpha, then optionally rescale them. */
static void collide_srd(int n, double *vx, double *vy, const unsigned char *sp,
                        const collide_species *t, const mpc_collision *rule, gsl_rng *r)
{
    double M = 0, px = 0, py = 0;
    for (int i = 0; i < n; i++) {
        double mi = t->mass[sp[i]];
        M += mi;
        px += mi * vx[i];
        py += mi * vy[i];
    }
    double ux = px / M, uy = py / M;
    double c = rule->srd_cos, s = gsl_rng_uniform(r) < 0.5 ? -rule->srd_sin : rule->srd_sin;
    if (rule->srd_thermostat) {
        /* The rotation keeps E, so the scale factor can be computed first and folded into it. */
        double e = 0;
        for (int i = 0; i < n; i++) {
            double dx = vx[i] - ux, dy = vy[i] - uy;
            e += t->mass[sp[i]] * (dx * dx + dy * dy);
        }
        double want = 2.0 * gsl_ran_gamma(r, (double)(n - 1), rule->kT); /* sum m v^2 = 2 E */
        double f = e > 0 ? sqrt(want / e) : 1.0;
        c *= f;
        s *= f;
    }
    for (int i = 0; i < n; i++) {
        double dx = vx[i] - ux, dy = vy[i] - uy;
        vx[i] = ux + c * dx - s * dy;
        vy[i] = uy + s * dx + c * dy;
    }
}

void collide_cell(int n, const double *rx, const double *ry, double *vx, double *vy,
                  const unsigned char *sp, const collide_species *t, const mpc_collision *rule,
                  gsl_rng *r, const double *gx, const double *gy)
{
    if (n < 2)
        return;
    if (rule->srd) {
        collide_srd(n, vx, vy, sp, t, rule, r);
        return;
    }
    /* Local restrict copies: the stores to vx, vy cannot then alias the tables or the draws. */
    const double *restrict mass = t->mass, *restrict sd = t->sd, *restrict GX = gx, *restrict GY = gy;
    const double *restrict X0 = rx, *restrict Y0 = ry;
    double *restrict VX = vx, *restrict VY = vy;
    double M = 0, px = 0, py = 0, prx = 0, pry = 0;
    if (!rule->angular) {
        for (int i = 0; i < n; i++) {
            double mi = mass[sp[i]], s = sd[sp[i]];
            M += mi;
            px += mi * VX[i];
            py += mi * VY[i];
            prx += mi * s * GX[i];
            pry += mi * s * GY[i];
        }
        /* Velocity each particle keeps besides its own random draw. */
        double im = 1.0 / M, cx = (px - prx) * im, cy = (py - pry) * im;
        for (int i = 0; i < n; i++) {
            double s = sd[sp[i]];
            VX[i] = cx + s * GX[i];
            VY[i] = cy + s * GY[i];
        }
        return;
    }
    double sx = 0, sy = 0, lv = 0, lr = 0, irr = 0;
    for (int i = 0; i < n; i++) {
        double mi = mass[sp[i]], s = sd[sp[i]];
        double wx = s * GX[i], wy = s * GY[i], x = X0[i], y = Y0[i];
        M += mi;
        px += mi * VX[i];
        py += mi * VY[i];
        prx += mi * wx;
        pry += mi * wy;
        sx += mi * x;
        sy += mi * y;
        lv += mi * (x * VY[i] - y * VX[i]);
        lr += mi * (x * wy - y * wx);
        irr += mi * (x * x + y * y);
    }
    double im = 1.0 / M, cx = (px - prx) * im, cy = (py - pry) * im;
    double X = sx * im, Y = sy * im;
    double inertia = irr - M * (X * X + Y * Y);
    /* Angular momentum about the centre of mass of (v - v^R). */
    double dl = (lv - lr) - (X * (py - pry) - Y * (px - prx));
    double omega = inertia > 0 ? dl / inertia : 0.0;
    for (int i = 0; i < n; i++) {
        double s = sd[sp[i]];
        VX[i] = cx + s * GX[i] - omega * (Y0[i] - Y);
        VY[i] = cy + s * GY[i] + omega * (X0[i] - X);
    }
}

double collide_mean_virial(int n, const double *rx, const double *ry, const double *vx,
                           const double *vy, const unsigned char *sp, const collide_species *t,
                           const mpc_collision *rule, const double *lever)
{
    double M = 0, sx = 0, sy = 0, px = 0, py = 0;
    for (int i = 0; i < n; i++) {
        double m = t->mass[sp[i]];
        M += m;
        sx += m * rx[i];
        sy += m * ry[i];
        px += m * vx[i];
        py += m * vy[i];
    }
    double X = sx / M, Y = sy / M, ux = px / M, uy = py / M;
    /* a = sum m dy v_x (the virial of a draw that gives every particle u), l the angular momentum
     * about the centre of mass, ixx + iyy its moment of inertia, e the energy sum m |v - u|^2 */
    double a = 0, l = 0, ixx = 0, iyy = 0, e = 0;
    for (int i = 0; i < n; i++) {
        double m = t->mass[sp[i]], dx = rx[i] - X, dy = ry[i] - Y;
        double wx = vx[i] - ux, wy = vy[i] - uy;
        a += m * dy * vx[i];
        l += m * (dx * vy[i] - dy * vx[i]);
        ixx += m * dx * dx;
        iyy += m * dy * dy;
        e += m * (wx * wx + wy * wy);
    }
    /* the rotation's part: sum m dy L, iyy with the lever for dy */
    double rot = iyy;
    if (lever) { /* and a as sum m L (v_x - u_x) */
        a = rot = 0;
        for (int i = 0; i < n; i++) {
            double m = t->mass[sp[i]];
            a += m * lever[i] * (vx[i] - ux);
            rot += m * (ry[i] - Y) * lever[i];
        }
    }
    if (rule->srd) {
        /* <f> = <sqrt(2 G / e)>, G ~ Gamma(n - 1, kT): sqrt(2 kT / e) Gamma(n - 1/2) / Gamma(n - 1) */
        double f = rule->srd_thermostat && e > 0
                       ? sqrt(2 * rule->kT / e) * exp(lgamma(n - 0.5) - lgamma(n - 1.0))
                       : 1.0;
        return (1 - f * rule->srd_cos) * a;
    }
    if (!rule->angular || ixx + iyy <= 0)
        return a;
    return a + l / (ixx + iyy) * rot;
}

static void scratch_reserve(mpc_cell_scratch *w, size_t n)
{
    if (n <= w->capacity)
        return;
    size_t cap = n + 32;
    double **arrays[] = {&w->rx, &w->ry, &w->vx, &w->vy, &w->lever};
    for (size_t k = 0; k < sizeof arrays / sizeof arrays[0]; k++)
        *arrays[k] = mpc_realloc(*arrays[k], cap * sizeof(double));
    w->gx = mpc_realloc(w->gx, cap * sizeof(double));
    w->gy = mpc_realloc(w->gy, cap * sizeof(double));
    w->sp = mpc_realloc(w->sp, cap);
    w->capacity = cap;
}

/* Fills the pass's n Gaussian pairs from key (rng.h). */
static void draw_pairs(mpc_cell_scratch *w, uint64_t key, size_t n, const double **x,
                       const double **y)
{
    if (rng_pairs_rounded(n) > w->draw_capacity) {
        size_t cap = rng_pairs_rounded(n + n / 4 + 64);
        w->draw_x = mpc_realloc(w->draw_x, cap * sizeof(double));
        w->draw_y = mpc_realloc(w->draw_y, cap * sizeof(double));
        w->draw_capacity = cap;
    }
    rng_gaussian_pairs(key, 0, n, w->draw_x, w->draw_y);
    *x = w->draw_x;
    *y = w->draw_y;
}

void cell_scratch_destroy(mpc_cell_scratch *w)
{
    free(w->rx);
    free(w->ry);
    free(w->vx);
    free(w->vy);
    free(w->gx);
    free(w->gy);
    free(w->lever);
    free(w->sp);
    free(w->draw_x);
    free(w->draw_y);
    memset(w, 0, sizeof *w);
}

/* Appends the virtual particles of a cut cell: wall side ry in [lo, hi), mean velocity (u, 0). */
static int add_virtual(mpc_cell_scratch *w, int n, double lo, double hi, double u,
                       const collide_species *t, const mpc_collision *rule, gsl_rng *r)
{
    unsigned int k = gsl_ran_poisson(r, rule->density * (hi - lo));
    scratch_reserve(w, (size_t)n + k);
    double sd = t->sd[COLLIDE_VIRTUAL];
    for (unsigned int j = 0; j < k; j++, n++) {
        w->rx[n] = gsl_rng_uniform(r);
        w->ry[n] = lo + (hi - lo) * gsl_rng_uniform(r);
        w->vx[n] = u + gsl_ran_gaussian_ziggurat(r, sd);
        w->vy[n] = gsl_ran_gaussian_ziggurat(r, sd);
        w->sp[n] = COLLIDE_VIRTUAL;
    }
    return n;
}

/* The stress strip's weight at the centre of a cell. */
static double strip_cell_weight(const mpc_cells *c, size_t cell, const mpc_stress_strip *strip)
{
    double x0, y0, dwdx, dwdy;
    cells_corner(c, cell, &x0, &y0);
    return stress_strip_weight(strip, x0 + 0.5, y0 + 0.5, &dwdx, &dwdy);
}

/* Whether a cell meets the contour region's zone (the box's y-range, where it replaces the box). */
static int strip_contour_cell(const mpc_cells *c, size_t cell, const mpc_stress_strip *strip)
{
    if (!strip->contour)
        return 0;
    double x0, y0;
    cells_corner(c, cell, &x0, &y0);
    return y0 + 1 > strip->zy0 && y0 < strip->zy1;
}

/* A bulk cell's weight for its collision virial, 0 if it is outside the region: in a box (w_y not
 * 1 from wall to wall) w_x at the cell's centre, the y-part going to the levers below; in the
 * contour's zone 1 where the cell meets its x-range, all of w going to the levers. */
static double strip_bulk_cell_weight(const mpc_cells *c, size_t cell, const mpc_stress_strip *strip)
{
    if (strip->full_y)
        return strip_cell_weight(c, cell, strip);
    double x0, y0, slope;
    cells_corner(c, cell, &x0, &y0);
    if (strip_contour_cell(c, cell, strip)) {
        double d = stress_strip_dx(strip, x0 + 0.5), reach = stress_strip_x_reach(strip);
        return d + 0.5 > strip->x0 - reach && d - 0.5 < strip->x1 + reach;
    }
    double wx = stress_strip_weight_x(strip, x0 + 0.5, &slope);
    if (!(wx > 0) || stress_strip_weight_y_integral(strip, y0 + 1) == stress_strip_weight_y_integral(strip, y0))
        return 0; /* w_y = 0 across the whole cell */
    return wx;
}

/* A box's levers of a cell's n particles (offsets ry in w->ry), in w->lever: W_y(y_i) -
 * W_y(centre), exact across the ramps' ends, where the centre's w_y is not
 * (stress_strip_weight_y_integral). */
static const double *strip_box_levers(const mpc_cells *c, size_t cell, const mpc_stress_strip *strip,
                                      int n, mpc_cell_scratch *w)
{
    double x0, y0;
    cells_corner(c, cell, &x0, &y0);
    double centre = stress_strip_weight_y_integral(strip, y0 + 0.5);
    for (int j = 0; j < n; j++)
        w->lever[j] = stress_strip_weight_y_integral(strip, y0 + w->ry[j]) - centre;
    return w->lever;
}

/* The contour's levers: w at the middle of each particle's path from the cell's centre times its
 * offset ry - 1/2 (the midpoint rule of w along the path the impulse takes). */
static const double *strip_contour_levers(const mpc_cells *c, size_t cell, const mpc_stress_strip *strip,
                                          int n, mpc_cell_scratch *w)
{
    double x0, y0, gx, gy;
    cells_corner(c, cell, &x0, &y0);
    for (int j = 0; j < n; j++)
        w->lever[j] = (w->ry[j] - 0.5) * stress_strip_weight(strip, x0 + 0.5 * (0.5 + w->rx[j]),
                                                              y0 + 0.5 * (0.5 + w->ry[j]), &gx, &gy);
    return w->lever;
}

/* Whether a cell holds inner and outer particles together. */
static int strip_mixed(int n, const unsigned char *sp)
{
    int both = 0;
    for (int j = 1; j < n; j++)
        both |= sp[j] != sp[0];
    return both;
}

/* A cell cut by a wall (bottom: the bottom wall, f the wall's offset in the cell's rows): its real
 * particles and the virtual ones in scratch collide together; d gets the real particles' change
 * of momentum, the wall's. gx, gy: the real particles' draws (NULL for SRD). */
static void collide_cut_cell(mpc_solvent *s, const mpc_cells *c, size_t cell, int bottom, double f,
                             const mpc_geometry *geo, const collide_species *spt,
                             const mpc_collision *rule, gsl_rng *r, mpc_cell_scratch *w,
                             const double *gx, const double *gy, const mpc_stress_strip *strip,
                             double *strip_part, double d[2])
{
    size_t b = c->start[cell];
    int nreal = (int)(c->start[cell + 1] - b);
    double *vx = s->vx + b, *vy = s->vy + b;
    const unsigned char *spc = s->species + b;
    scratch_reserve(w, (size_t)nreal);
    double p0x = 0, p0y = 0;
    cells_offsets(c, cell, nreal, s->x + b, s->y + b, w->rx, w->ry);
    for (int j = 0; j < nreal; j++) {
        w->vx[j] = vx[j];
        w->vy[j] = vy[j];
        w->sp[j] = spc[j];
        p0x += spt->mass[spc[j]] * vx[j];
        p0y += spt->mass[spc[j]] * vy[j];
        if (gx) {
            w->gx[j] = gx[j];
            w->gy[j] = gy[j];
        }
    }
    int n = bottom ? add_virtual(w, nreal, 0.0, f, -geo->wall_speed, spt, rule, r)
                   : add_virtual(w, nreal, f, 1.0, geo->wall_speed, spt, rule, r);
    if (gx) { /* the virtual particles' draws, from the GSL stream */
        rng_gaussians(r, w->gx + nreal, (size_t)(n - nreal));
        rng_gaussians(r, w->gy + nreal, (size_t)(n - nreal));
    }
    collide_cell(n, w->rx, w->ry, w->vx, w->vy, w->sp, spt, rule, r, w->gx, w->gy);
    /* the real particles' virial about the wall, where the virtual ones take their impulse */
    double wc = strip ? strip_cell_weight(c, cell, strip) : 0;
    if (wc > 0)
        strip_part[STRIP_COLLISION_ONE] +=
            wc * stress_strip_cell_virial(nreal, w->ry, f, vx, w->vx, spc, spt->mass) / strip->dt;
    double p1x = 0, p1y = 0;
    for (int j = 0; j < nreal; j++) {
        vx[j] = w->vx[j];
        vy[j] = w->vy[j];
        p1x += spt->mass[spc[j]] * vx[j];
        p1y += spt->mass[spc[j]] * vy[j];
    }
    d[0] = p1x - p0x;
    d[1] = p1y - p0y;
}

void collide_solvent(mpc_solvent *s, const mpc_cells *c, const mpc_geometry *geo,
                     const mpc_collision *rule, gsl_rng *r, mpc_cell_scratch *w,
                     mpc_wall_momentum *dp, mpc_temperature_sums *t,
                     const mpc_stress_strip *strip, double *strip_part)
{
    int bottom = -1, top = -1;
    double f = 0;
    if (c->walls)
        cells_wall_rows(c, &bottom, &top, &f);
    collide_species sp;
    collide_species_init(&sp, s->mass, rule->kT);
    double bx = 0, by = 0, tx = 0, ty = 0, ke = 0, dof = 0;
    /* the AT rules' draws of every binned particle, by its index from the first cell's */
    size_t first = c->start[0];
    const double *draw_x = NULL, *draw_y = NULL;
    if (!rule->srd)
        draw_pairs(w, rng_key(r), c->start[c->ncells] - first, &draw_x, &draw_y);

    for (size_t cell = 0; cell < c->ncells; cell++) {
        size_t b = c->start[cell], e = c->start[cell + 1];
        int nreal = (int)(e - b);
        if (nreal == 0)
            continue;
        int row = (int)(cell % (size_t)c->nrows);
        double *vx = s->vx + b, *vy = s->vy + b;
        const unsigned char *spc = s->species + b;
        if (row != bottom && row != top) {
            /* in the stress region: the collision's mean virial, weighted at the cell's centre
             * (in a box, w_y along each impulse's path; in a contour's zone, w at its middle) */
            double wc = strip && nreal >= 2 ? strip_bulk_cell_weight(c, cell, strip) : 0;
            scratch_reserve(w, (size_t)nreal);
            if (wc > 0 || (rule->angular && !rule->srd))
                cells_offsets(c, cell, nreal, s->x + b, s->y + b, w->rx, w->ry);
            const double *lever = NULL;
            if (wc > 0 && !strip->full_y)
                lever = strip_contour_cell(c, cell, strip) ? strip_contour_levers(c, cell, strip, nreal, w)
                                                           : strip_box_levers(c, cell, strip, nreal, w);
            if (wc > 0)
                strip_part[strip_mixed(nreal, spc) ? STRIP_COLLISION_BOTH : STRIP_COLLISION_ONE] +=
                    wc * collide_mean_virial(nreal, w->rx, w->ry, vx, vy, spc, &sp, rule, lever) / strip->dt;
            collide_cell(nreal, w->rx, w->ry, vx, vy, spc, &sp, rule, r,
                         draw_x ? draw_x + (b - first) : NULL, draw_y ? draw_y + (b - first) : NULL);
            if (t && nreal >= 2) {
                double M = 0, px = 0, py = 0, q = 0;
                for (int j = 0; j < nreal; j++) {
                    double m = sp.mass[spc[j]];
                    M += m;
                    px += m * vx[j];
                    py += m * vy[j];
                    q += m * (vx[j] * vx[j] + vy[j] * vy[j]);
                }
                ke += q - (px * px + py * py) / M; /* sum m |v - u|^2 */
                dof += 2.0 * (nreal - 1);
            }
            continue;
        }
        double d[2];
        collide_cut_cell(s, c, cell, row == bottom, f, geo, &sp, rule, r, w,
                         draw_x ? draw_x + (b - first) : NULL, draw_y ? draw_y + (b - first) : NULL,
                         strip, strip_part, d);
        if (row == bottom) {
            bx += d[0]; /* zero when the draw gave no virtual particle */
            by += d[1];
        } else {
            tx += d[0];
            ty += d[1];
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
