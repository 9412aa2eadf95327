/* stressstrip.c — see stressstrip.h. */
#include "stressstrip.h"

#include <math.h>

void stress_strip_around(mpc_stress_strip *b, int n, const double *x, const double *y, double margin,
                         double ramp, double lx, double ly, int box, double dt)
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
    b->full_y = !box || !(ly > 0) || b->y0 - ramp < STRIP_WALL_BAND + ramp ||
                b->y1 + ramp > ly - STRIP_WALL_BAND - ramp;
}

void stress_strip_particles(const mpc_stress_strip *b, const mpc_solvent *s, double eta_out,
                            double bulk_slope, double n, double *part)
{
    const double h = 0.5 * b->dt, c = eta_out / n, per_slope = 1 / bulk_slope;
    /* beyond the x-ramps w and its gradient are 0: those particles (most of them) add exactly
     * nothing, so they are passed over before the weight and the mass are looked at */
    const double lo = b->x0 - b->r, hi = b->x1 + b->r;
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
