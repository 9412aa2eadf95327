/* stressstrip.c — see stressstrip.h. */
#include "stressstrip.h"

#include <math.h>

/* The farthest point along each ray from the beads' centroid of the disks of radius margin around
 * them: each bead covers the rays within asin(margin / rho) of its own polar angle, so within that
 * of its diamond angle (dq/dtheta <= 1). 0 if a ray meets none (a shape that does not hold its
 * centroid): the caller falls back to the box. */
static int contour_reach(mpc_stress_strip *b, int n, const double *x, const double *y, double c,
                          double margin)
{
    double ox = 0, oy = 0;
    for (int i = 0; i < n; i++) {
        ox += (x[i] - c) / n;
        oy += y[i] / n;
    }
    b->ox = ox;
    b->oy = oy;
    static double ray_cos[STRIP_RAYS], ray_sin[STRIP_RAYS];
    const double per = STRIP_RAYS / 4.0;
    if (ray_cos[0] == 0)
        for (int j = 0; j < STRIP_RAYS; j++) { /* the direction of diamond angle q = j / per */
            int quadrant = (int)(j / per);
            double f = j / per - quadrant, u[4][2] = {{1 - f, f}, {-f, 1 - f}, {f - 1, -f}, {f, f - 1}};
            double norm = hypot(u[quadrant][0], u[quadrant][1]);
            ray_cos[j] = u[quadrant][0] / norm;
            ray_sin[j] = u[quadrant][1] / norm;
        }
    for (int j = 0; j < STRIP_RAYS; j++)
        b->reach[j] = 0;
    for (int i = 0; i < n; i++) {
        double dx = x[i] - c - ox, dy = y[i] - oy, rho = hypot(dx, dy);
        int lo = 0, hi = STRIP_RAYS - 1;
        if (rho > margin) {
            double a, t = stress_strip_diamond(dx, dy, &a) * per, half = asin(margin / rho) * per;
            lo = (int)floor(t - half);
            hi = (int)ceil(t + half);
        }
        for (int q = lo; q <= hi; q++) {
            int j = ((q % STRIP_RAYS) + STRIP_RAYS) % STRIP_RAYS;
            double ct = ray_cos[j], st = ray_sin[j];
            double along = ct * dx + st * dy, across = ct * dy - st * dx;
            if (fabs(across) < margin) {
                double r = along + sqrt(margin * margin - across * across);
                b->reach[j] = r > b->reach[j] ? r : b->reach[j];
            }
        }
    }
    b->rin = b->reach[0];
    b->rout = 0;
    for (int j = 0; j < STRIP_RAYS; j++) {
        if (!(b->reach[j] > 0))
            return 0;
        b->rin = fmin(b->rin, b->reach[j]);
        b->rout = fmax(b->rout, b->reach[j]);
    }
    b->rout += b->r; /* R is linear between rays: it never exceeds the larger of the two */
    return 1;
}

void stress_strip_around(mpc_stress_strip *b, int n, const double *x, const double *y, double margin,
                         double ramp, double lx, double ly, mpc_strip_region region, double dt)
{
    double xmin = x[0], xmax = x[0], ymin = y[0], ymax = y[0];
    for (int i = 1; i < n; i++) {
        xmin = x[i] < xmin ? x[i] : xmin;
        xmax = x[i] > xmax ? x[i] : xmax;
        ymin = y[i] < ymin ? y[i] : ymin;
        ymax = y[i] > ymax ? y[i] : ymax;
    }
    double c = 0.5 * (xmin + xmax);
    *b = (mpc_stress_strip){.lx = lx, .dt = dt, .cx = c - lx * floor(c / lx), .r = ramp};
    b->x0 = xmin - c - margin;
    b->x1 = xmax - c + margin;
    b->full = b->x1 - b->x0 + 2 * ramp >= lx;
    b->y0 = ymin - margin;
    b->y1 = ymax + margin;
    b->ly = ly;
    const double pad = region == STRIP_REGION_CONTOUR ? STRIP_CONTOUR_PAD : 0;
    b->full_y = region == STRIP_REGION_STRIP || !(ly > 0) ||
                b->y0 - ramp - pad < STRIP_WALL_BAND + ramp ||
                b->y1 + ramp + pad > ly - STRIP_WALL_BAND - ramp;
    /* a contour as wide as the period would be cut at its seam: there the box (w_x = 1) */
    b->contour = region == STRIP_REGION_CONTOUR && !b->full && !b->full_y;
    b->zy0 = b->y0 - ramp - pad;
    b->zy1 = b->y1 + ramp + pad;
    if (b->contour)
        b->contour = contour_reach(b, n, x, y, c, margin);
}

void stress_strip_particles(const mpc_stress_strip *b, const mpc_solvent *s, double eta_out,
                            double bulk_slope, double n, double *part)
{
    const double h = 0.5 * b->dt, c = eta_out / n, per_slope = 1 / bulk_slope;
    /* beyond the x-ramps w and its gradient are 0: those particles (most of them) add exactly
     * nothing, so they are passed over before the weight and the mass are looked at */
    const double lo = b->x0 - stress_strip_x_reach(b), hi = b->x1 + stress_strip_x_reach(b);
    double kin = 0, visc = 0;
    for (size_t i = 0; i < s->n; i++) {
        double vx = s->vx[i], mx = s->x[i] + h * vx, dwdx, dwdy;
        if (!b->full) {
            double d = stress_strip_dx(b, mx);
            if (d <= lo || d >= hi)
                continue;
        }
        double vy = s->vy[i];
        double w = stress_strip_weight(b, mx, s->y[i] + h * vy, &dwdx, &dwdy);
        kin -= w * s->mass[s->species[i]] * vx * vy;
        visc += c * (vy * dwdx + vx * dwdy * per_slope);
    }
    part[STRIP_KINETIC] += kin;
    part[STRIP_VISCOUS] += visc;
}
