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
    for (int k = 0; k < MEMBRANE_WORK; k++)
        m->work[k] = mpc_calloc((size_t)n + 2, sizeof(double));
}

void membrane_destroy(mpc_membrane *m)
{
    free(m->x);
    free(m->y);
    free(m->vx);
    free(m->vy);
    free(m->fx);
    free(m->fy);
    for (int k = 0; k < MEMBRANE_WORK; k++)
        free(m->work[k]);
    memset(m, 0, sizeof *m);
}

/* Perimeter of the ellipse with semi-axes a, b, by a fine polygon: its k points (a c[i], b s[i]),
 * c[i] and s[i] the cos and sin of 2 pi i / k, i = 1 ... k (the first point is (a, 0)). */
static double ellipse_perimeter(double a, double b, int k, const double *c, const double *s)
{
    double p = 0, px = a, py = 0;
    for (int i = 1; i <= k; i++) {
        double x = a * c[i], y = b * s[i];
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
    /* the fine polygon's angles, once for the ~55 perimeters of the bisection (16 bytes x 64 N_p:
     * 0.5 MB for the paper's 480 beads) */
    double *c = mpc_malloc(2 * ((size_t)fine + 1) * sizeof *c), *s = c + fine + 1;
    for (int i = 1; i <= fine; i++) {
        double t = 2 * M_PI * i / fine;
        c[i] = cos(t);
        s[i] = sin(t);
    }
    /* Semi-major axis a (b = ab / a) such that the perimeter is l0: bisection, P grows with a,
     * until lo and hi are neighbouring doubles (about 55 halvings; more would change nothing) */
    double lo = sqrt(ab), hi = 4 * radius;
    for (int it = 0; it < 200; it++) {
        double mid = 0.5 * (lo + hi);
        if (!(mid > lo && mid < hi))
            break;
        if (ellipse_perimeter(mid, ab / mid, fine, c, s) < l0)
            lo = mid;
        else
            hi = mid;
    }
    double a = 0.5 * (lo + hi), b = ab / a;
    double perim = ellipse_perimeter(a, b, fine, c, s);
    /* Walk the fine polygon and drop a bead every perim / n of arc length. */
    double step = perim / m->n, walked = 0, px = a, py = 0;
    int placed = 0;
    m->x[placed] = x0 + a;
    m->y[placed] = y0;
    placed++;
    for (int i = 1; i <= fine && placed < m->n; i++) {
        double x = a * c[i], y = b * s[i];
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
    free(c);
    m->r0 = l0 / m->n;
}

/* membrane_forces in three passes over plain arrays (the bonds, the angles, each bead's sum), none
 * of which writes a neighbour's entry, so that each vectorizes; the arrays are parameters, for
 * restrict to hold. Bond b runs from bead b to b + 1 (mod n), angle i lies between bonds i - 1 and
 * i; both are stored at index b + 1 (i + 1) of arrays of n + 2, with the last entry copied before
 * the first and the first after the last (ghosts), so that no pass wraps around the ring. */
/* On x86-64 the passes also exist as AVX2 copies, chosen at run time; they give the same bits (no
 * FMA contraction under -std=c11, and every operation is elementwise). */
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define SIMD_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define SIMD_CLONES
#endif

static inline void ghosts(double *a, int n)
{
    a[0] = a[n];
    a[n + 1] = a[1];
}

SIMD_CLONES static void bond_pass(int n, double kb, double r0, const double *restrict x,
                      const double *restrict y, double *restrict ex, double *restrict ey,
                      double *restrict il, double *restrict fb)
{
    for (int b = 0; b < n - 1; b++) {
        ex[b + 1] = x[b + 1] - x[b];
        ey[b + 1] = y[b + 1] - y[b];
    }
    ex[n] = x[0] - x[n - 1];
    ey[n] = y[0] - y[n - 1];
    for (int k = 1; k <= n; k++) {
        double l = sqrt(ex[k] * ex[k] + ey[k] * ey[k]);
        il[k] = 1.0 / l;
        fb[k] = kb * (l - r0); /* pulls the bond's first bead towards its second when stretched */
    }
    ghosts(ex, n);
    ghosts(ey, n);
    ghosts(il, n);
    ghosts(fb, n);
}

/* cos(beta_i) = u_a . u_i (a = i - 1, u the unit bond vectors); its gradients with respect to the
 * two bond vectors are (u_i - cos u_a) / l_a and (u_a - cos u_i) / l_i. */
SIMD_CLONES static void angle_pass(int n, double kbend, const double *restrict ex, const double *restrict ey,
                       const double *restrict il, double *restrict g1x, double *restrict g1y,
                       double *restrict g2x, double *restrict g2y)
{
    for (int k = 1; k <= n; k++) {
        double uax = ex[k - 1] * il[k - 1], uay = ey[k - 1] * il[k - 1];
        double uix = ex[k] * il[k], uiy = ey[k] * il[k], c = uax * uix + uay * uiy;
        double k1 = kbend * il[k - 1], k2 = kbend * il[k];
        g1x[k] = k1 * (uix - c * uax);
        g1y[k] = k1 * (uiy - c * uay);
        g2x[k] = k2 * (uax - c * uix);
        g2y[k] = k2 * (uay - c * uiy);
    }
    ghosts(g1x, n);
    ghosts(g1y, n);
    ghosts(g2x, n);
    ghosts(g2y, n);
}

/* Bead i (index k = i + 1) starts bond i and ends bond i - 1; it is the middle of angle i, the end
 * of angle i - 1 and the start of angle i + 1. The area term's y_{i+1} - y_{i-1} is the sum of its
 * two bonds' ey; g is its coefficient. */
SIMD_CLONES static void bead_pass(int n, double g, const double *restrict ex, const double *restrict ey,
                      const double *restrict il, const double *restrict fb,
                      const double *restrict g1x, const double *restrict g1y,
                      const double *restrict g2x, const double *restrict g2y, double *restrict fx,
                      double *restrict fy)
{
    for (int k = 1; k <= n; k++) {
        double ta = fb[k - 1] * il[k - 1], ti = fb[k] * il[k];
        fx[k - 1] = ti * ex[k] - ta * ex[k - 1] + g1x[k] - g2x[k] + g2x[k - 1] - g1x[k + 1] -
                    g * (ey[k] + ey[k - 1]);
        fy[k - 1] = ti * ey[k] - ta * ey[k - 1] + g1y[k] - g2y[k] + g2y[k - 1] - g1y[k + 1] +
                    g * (ex[k] + ex[k - 1]);
    }
}

void membrane_forces(mpc_membrane *m)
{
    const int n = m->n;
    double *const *w = m->work;
    const double r0 = m->r0, kb = m->kappa_h / (r0 * r0), kbend = m->kappa / r0;
    const double g = 0.5 * m->kappa_s / (r0 * r0 * r0 * r0) * (polygon_area(n, m->x, m->y) - m->s0);
    bond_pass(n, kb, r0, m->x, m->y, w[0], w[1], w[2], w[3]);
    angle_pass(n, kbend, w[0], w[1], w[2], w[4], w[5], w[6], w[7]);
    bead_pass(n, g, w[0], w[1], w[2], w[3], w[4], w[5], w[6], w[7], m->fx, m->fy);
}

/* Written apart from the forces, from the definitions in membrane.h, so that the tests' finite
 * differences of it check the forces' algebra. */
double membrane_energy(const mpc_membrane *m)
{
    const int n = m->n;
    const double r0 = m->r0, kb = m->kappa_h / (r0 * r0), kbend = m->kappa / r0;
    const double ka = m->kappa_s / (r0 * r0 * r0 * r0);
    double e = 0;
    for (int i = 0; i < n; i++) {
        int a = i ? i - 1 : n - 1, p = i + 1 < n ? i + 1 : 0;
        double t1x = m->x[i] - m->x[a], t1y = m->y[i] - m->y[a];
        double t2x = m->x[p] - m->x[i], t2y = m->y[p] - m->y[i];
        double l1 = hypot(t1x, t1y), l2 = hypot(t2x, t2y);
        e += 0.5 * kb * (l1 - r0) * (l1 - r0) + kbend * (1 - (t1x * t2x + t1y * t2y) / (l1 * l2));
    }
    double ds = polygon_area(n, m->x, m->y) - m->s0;
    return e + 0.5 * ka * ds * ds;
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

/* Moves every bead for time t; the exact bounce-backs only when a bead would cross a wall. */
SIMD_CLONES static void drift(mpc_membrane *m, double t, const mpc_geometry *geo, mpc_wall_momentum *dp)
{
    const int n = m->n;
    double *restrict x = m->x, *restrict y = m->y;
    const double *restrict vx = m->vx, *restrict vy = m->vy;
    int out = 0;
    if (geo->walls)
        for (int i = 0; i < n; i++) {
            double yn = y[i] + vy[i] * t;
            out |= (yn < 0) | (yn > geo->ly);
        }
    if (out) {
        for (int i = 0; i < n; i++)
            move_bead(m, i, t, geo, dp);
        return;
    }
    for (int i = 0; i < n; i++) {
        x[i] += vx[i] * t;
        y[i] += vy[i] * t;
    }
}

SIMD_CLONES static void kick(mpc_membrane *m, double h)
{
    const int n = m->n;
    double *restrict vx = m->vx, *restrict vy = m->vy;
    const double *restrict fx = m->fx, *restrict fy = m->fy;
    for (int i = 0; i < n; i++) {
        vx[i] += h * fx[i];
        vy[i] += h * fy[i];
    }
}

void membrane_verlet(mpc_membrane *m, double dtp, int nsub, const mpc_geometry *geo,
                     mpc_wall_momentum *dp)
{
    /* the closing half kick of one substep and the opening one of the next, as one */
    const double h = 0.5 * dtp / m->mass;
    kick(m, h);
    for (int s = 0; s < nsub; s++) {
        drift(m, dtp, geo, dp);
        membrane_forces(m);
        kick(m, s + 1 < nsub ? 2 * h : h);
    }
}

double membrane_farthest_from(const mpc_membrane *m, const double *x0, const double *y0)
{
    double d2max = 0;
    for (int i = 0; i < m->n; i++) {
        double dx = m->x[i] - x0[i], dy = m->y[i] - y0[i], d2 = dx * dx + dy * dy;
        d2max = d2 > d2max ? d2 : d2max;
    }
    return sqrt(d2max);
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
    /* four partial sums: one chain of additions would wait on each (membrane_forces calls this
     * every substep) */
    double s[4] = {0, 0, 0, 0};
    int i = 0;
    for (; i + 4 < n; i += 4)
        for (int q = 0; q < 4; q++)
            s[q] += x[i + q] * y[i + q + 1] - x[i + q + 1] * y[i + q];
    for (; i < n; i++) {
        int ip = i + 1 < n ? i + 1 : 0;
        s[0] += x[i] * y[ip] - x[ip] * y[i];
    }
    return 0.5 * ((s[0] + s[1]) + (s[2] + s[3]));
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

double membrane_rotation(const mpc_membrane *m)
{
    double cx, cy, ux = 0, uy = 0, lz = 0, r2 = 0;
    membrane_center(m, &cx, &cy);
    for (int i = 0; i < m->n; i++) {
        ux += m->vx[i] / m->n;
        uy += m->vy[i] / m->n;
    }
    for (int i = 0; i < m->n; i++) {
        double dx = m->x[i] - cx, dy = m->y[i] - cy;
        lz += dx * (m->vy[i] - uy) - dy * (m->vx[i] - ux);
        r2 += dx * dx + dy * dy;
    }
    return r2 > 0 ? lz / r2 : NAN;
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
