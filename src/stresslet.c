/* stresslet.c — see stresslet.h. */
#include "stresslet.h"

mpc_stresslet stresslet_parts(const mpc_membrane *m)
{
    const int n = m->n;
    double cx = 0, cy = 0, ux = 0, uy = 0;
    for (int i = 0; i < n; i++) {
        cx += m->x[i] / n;
        cy += m->y[i] / n;
        ux += m->vx[i] / n;
        uy += m->vy[i] / n;
    }
    mpc_stresslet p = {.drift = -n * m->mass * ux * uy};
    /* orientation: the outward normal of bond b = r_i - r_{i-1} is (b_y, -b_x)/|b| on a
     * counter-clockwise ring (positive signed area), the opposite on a clockwise one */
    const double orient = polygon_area(n, m->x, m->y) >= 0 ? 1.0 : -1.0;
    for (int i = 0; i < n; i++) {
        double x = m->x[i] - cx, y = m->y[i] - cy, vx = m->vx[i] - ux, vy = m->vy[i] - uy;
        p.virial -= 0.5 * (x * m->fy[i] + y * m->fx[i]);
        p.kinetic -= m->mass * vx * vy;
        int j = i ? i - 1 : n - 1;
        double bx = m->x[i] - m->x[j], by = m->y[i] - m->y[j];
        double mx = 0.5 * (m->vx[i] + m->vx[j]), my = 0.5 * (m->vy[i] + m->vy[j]);
        /* n_x dl = orient b_y, n_y dl = -orient b_x */
        p.contour += orient * (mx * -bx + my * by);
    }
    return p;
}

double stresslet_strip_part(const mpc_stresslet *p) { return p->virial + p->kinetic + p->drift; }

double stresslet_xy(const mpc_stresslet *p, double eta_difference)
{
    return p->virial + p->kinetic + eta_difference * p->contour;
}
