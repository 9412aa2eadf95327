#include "membrane.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"

void membrane_init(mpc_membrane *m, int n)
{
    memset(m, 0, sizeof *m);
    m->n = n;
    double **arrays[] = {&m->x, &m->y, &m->vx, &m->vy, &m->fx, &m->fy};
    for (int k = 0; k < 6; k++)
        *arrays[k] = mpc_calloc((size_t)n, sizeof(double));
}

void membrane_destroy(mpc_membrane *m)
{
    free(m->x);
    free(m->y);
    free(m->vx);
    free(m->vy);
    free(m->fx);
    free(m->fy);
    memset(m, 0, sizeof *m);
}

/* Perimeter of the ellipse with semi-axes a, b, by a fine polygon (k points). */
static double ellipse_perimeter(double a, double b, int k)
{
    double p = 0, px = a, py = 0;
    for (int i = 1; i <= k; i++) {
        double t = 2 * M_PI * i / k, x = a * cos(t), y = b * sin(t);
        p += hypot(x - px, y - py);
        px = x;
        py = y;
    }
    return p;
}

void membrane_ellipse(mpc_membrane *m, double radius, double s_star, double x0, double y0)
{
    const double l0 = 2 * M_PI * radius, ab = s_star * radius * radius;
    const int fine = 64 * m->n;
    /* Semi-major axis a (b = ab / a) such that the perimeter is l0: bisection, P grows with a. */
    double lo = sqrt(ab), hi = 4 * radius;
    for (int it = 0; it < 200; it++) {
        double mid = 0.5 * (lo + hi);
        if (ellipse_perimeter(mid, ab / mid, fine) < l0)
            lo = mid;
        else
            hi = mid;
    }
    double a = 0.5 * (lo + hi), b = ab / a;
    double perim = ellipse_perimeter(a, b, fine);
    /* Walk the fine polygon and drop a bead every perim / n of arc length. */
    double step = perim / m->n, walked = 0, px = a, py = 0;
    int placed = 0;
    m->x[placed] = x0 + a;
    m->y[placed] = y0;
    placed++;
    for (int i = 1; i <= fine && placed < m->n; i++) {
        double t = 2 * M_PI * i / fine, x = a * cos(t), y = b * sin(t);
        double seg = hypot(x - px, y - py);
        while (placed < m->n && walked + seg >= placed * step) {
            double f = (placed * step - walked) / seg;
            m->x[placed] = x0 + px + f * (x - px);
            m->y[placed] = y0 + py + f * (y - py);
            placed++;
        }
        walked += seg;
        px = x;
        py = y;
    }
    m->r0 = l0 / m->n;
}

double membrane_forces(mpc_membrane *m, mpc_membrane_energy *e)
{
    const int n = m->n;
    const double *restrict x = m->x, *restrict y = m->y;
    double *restrict fx = m->fx, *restrict fy = m->fy;
    const double r0 = m->r0, kb = m->kappa_h / (r0 * r0), kbend = m->kappa / r0;
    const double ka = m->kappa_s / (r0 * r0 * r0 * r0);
    double ebond = 0, ebend = 0, area2 = 0;
    memset(fx, 0, (size_t)n * sizeof *fx);
    memset(fy, 0, (size_t)n * sizeof *fy);

    /* One pass over the beads: bond (i-1, i), bending at i, and the area sum. The bond vector into
     * bead i is carried over from the previous iteration. */
    double dx = x[0] - x[n - 1], dy = y[0] - y[n - 1];
    double b = sqrt(dx * dx + dy * dy);
    for (int i = 0; i < n; i++) {
        int im = i ? i - 1 : n - 1, ip = i + 1 < n ? i + 1 : 0;
        double ext = b - r0;
        ebond += 0.5 * kb * ext * ext;
        double f = -kb * ext / b;
        fx[i] += f * dx;
        fy[i] += f * dy;
        fx[im] -= f * dx;
        fy[im] -= f * dy;
        /* bend at i between t1 = r_i - r_im and t2 = r_ip - r_i; F = kbend dcos(beta)/dr */
        double t2x = x[ip] - x[i], t2y = y[ip] - y[i], b2 = sqrt(t2x * t2x + t2y * t2y);
        double inv = 1.0 / (b * b2), c = (dx * t2x + dy * t2y) * inv;
        ebend += kbend * (1.0 - c);
        double c1 = c / (b * b), c2 = c / (b2 * b2);
        double g1x = t2x * inv - c1 * dx, g1y = t2y * inv - c1 * dy;
        double g2x = dx * inv - c2 * t2x, g2y = dy * inv - c2 * t2y;
        fx[im] -= kbend * g1x;
        fy[im] -= kbend * g1y;
        fx[i] += kbend * (g1x - g2x);
        fy[i] += kbend * (g1y - g2y);
        fx[ip] += kbend * g2x;
        fy[ip] += kbend * g2y;
        area2 += x[i] * y[ip] - x[ip] * y[i];
        dx = t2x;
        dy = t2y;
        b = b2;
    }
    double ds = 0.5 * area2 - m->s0, earea = 0.5 * ka * ds * ds, g = 0.5 * ka * ds;
    for (int i = 0; i < n; i++) {
        int im = i ? i - 1 : n - 1, ip = i + 1 < n ? i + 1 : 0;
        fx[i] -= g * (y[ip] - y[im]);
        fy[i] -= g * (x[im] - x[ip]);
    }
    if (e) {
        e->bond = ebond;
        e->bend = ebend;
        e->area = earea;
    }
    return ebond + ebend + earea;
}

/* Moves bead i for time t with bounce-back at the walls (exact crossing time). */
static void move_bead(mpc_membrane *m, int i, double t, const mpc_geometry *geo,
                      mpc_wall_momentum *dp)
{
    double x = m->x[i], y = m->y[i], vx = m->vx[i], vy = m->vy[i];
    for (;;) {
        double yn = y + vy * t;
        if (!geo->walls || (yn >= 0 && yn <= geo->ly)) {
            x += vx * t;
            y = yn;
            break;
        }
        int top = yn > geo->ly;
        double yw = top ? geo->ly : 0.0, uw = top ? geo->wall_speed : -geo->wall_speed;
        double tc = (yw - y) / vy;
        x += vx * tc;
        y = yw;
        double nvx = 2 * uw - vx, nvy = -vy;
        double *d = top ? dp->top : dp->bottom;
        d[0] += m->mass * (nvx - vx);
        d[1] += m->mass * (nvy - vy);
        vx = nvx;
        vy = nvy;
        t -= tc;
    }
    m->x[i] = x;
    m->y[i] = y;
    m->vx[i] = vx;
    m->vy[i] = vy;
}

void membrane_verlet(mpc_membrane *m, double dtp, int nsub, const mpc_geometry *geo,
                     mpc_wall_momentum *dp)
{
    const double h = 0.5 * dtp / m->mass;
    for (int s = 0; s < nsub; s++) {
        for (int i = 0; i < m->n; i++) {
            m->vx[i] += h * m->fx[i];
            m->vy[i] += h * m->fy[i];
            move_bead(m, i, dtp, geo, dp);
        }
        membrane_forces(m, NULL);
        for (int i = 0; i < m->n; i++) {
            m->vx[i] += h * m->fx[i];
            m->vy[i] += h * m->fy[i];
        }
    }
}

double membrane_kinetic(const mpc_membrane *m)
{
    double k = 0;
    for (int i = 0; i < m->n; i++)
        k += m->vx[i] * m->vx[i] + m->vy[i] * m->vy[i];
    return 0.5 * m->mass * k;
}

double polygon_area(int n, const double *x, const double *y)
{
    double s = 0;
    for (int i = 0; i < n; i++) {
        int ip = i + 1 < n ? i + 1 : 0;
        s += x[i] * y[ip] - x[ip] * y[i];
    }
    return 0.5 * s;
}

double polygon_length(int n, const double *x, const double *y)
{
    double l = 0;
    for (int i = 0; i < n; i++) {
        int ip = i + 1 < n ? i + 1 : 0;
        l += hypot(x[ip] - x[i], y[ip] - y[i]);
    }
    return l;
}

int polygon_contains(int n, const double *x, const double *y, double px, double py)
{
    int inside = 0;
    for (int i = 0, j = n - 1; i < n; j = i++)
        if ((y[i] > py) != (y[j] > py) &&
            px < (x[j] - x[i]) * (py - y[i]) / (y[j] - y[i]) + x[i])
            inside = !inside;
    return inside;
}

void membrane_center(const mpc_membrane *m, double *cx, double *cy)
{
    double sx = 0, sy = 0;
    for (int i = 0; i < m->n; i++) {
        sx += m->x[i];
        sy += m->y[i];
    }
    *cx = sx / m->n;
    *cy = sy / m->n;
}

void membrane_shape(const mpc_membrane *m, mpc_shape *s)
{
    const int n = m->n;
    double cx, cy;
    membrane_center(m, &cx, &cy);
    double gxx = 0, gxy = 0, gyy = 0;
    for (int i = 0; i < n; i++) {
        double dx = m->x[i] - cx, dy = m->y[i] - cy;
        gxx += dx * dx;
        gxy += dx * dy;
        gyy += dy * dy;
    }
    gxx /= n;
    gxy /= n;
    gyy /= n;
    double tr = gxx + gyy, root = sqrt((gxx - gyy) * (gxx - gyy) + 4 * gxy * gxy);
    s->cx = cx;
    s->cy = cy;
    s->big = 0.5 * (tr + root);
    s->small = 0.5 * (tr - root);
    s->theta = 0.5 * atan2(2 * gxy, gxx - gyy);
    if (s->theta <= -M_PI / 2)
        s->theta += M_PI;
    double q = (s->big - s->small) / (s->big + s->small);
    s->asphericity = q * q;
    s->area = polygon_area(n, m->x, m->y);
    s->length = polygon_length(n, m->x, m->y);
}
