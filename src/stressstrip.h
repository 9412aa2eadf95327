/* stressstrip.h — the vesicle's extra shear stress from the Irving–Kirkwood stress of a region of
 * the channel around it (plain arrays, no MPI); docs/stresslet.md derives it.
 *
 * Batchelor's extra stress of a suspended body is the area integral of sigma - 2 eta_out E, zero
 * wherever the fluid is the Newtonian outer fluid; so any region that holds the body and the layer
 * where the solvent meets it gives all of it. The region here has a weight w = w_x(x) w_y(y): w_x is
 * 1 over the beads' x-range widened by a margin and falls linearly to 0 over a ramp on each side (1
 * everywhere when that is wider than the period); w_y likewise over their y-range and over a band
 * along each wall (a box: the bands hold the walls' response to the vesicle, which the bulk between
 * does not carry), or 1 from wall to wall (a strip) where the box's ramps would meet the bands'.
 * A contour keeps the box's bands and, in its y-range, follows the beads instead: w = 1 out to
 * their set widened by the margin along each of STRIP_RAYS rays from their centroid (equally spaced
 * in the diamond angle, stress_strip_diamond), then the ramp.
 * w_y = 1 at the walls either way, so integrating the strain by parts (u_x = +-v_wall at the walls,
 * as the wall stress's nominal shear rate assumes) gives
 *     Delta S_xy = int w sigma_xy dA - eta_out (2 v_wall int w_x dx - int (u_x dw/dy / s + u_y dw/dx) dA),
 * s the bulk slope over the nominal shear rate (vesicle.bulk_slope): across a box's y-ramps the
 * outer fluid's stress over its strain is eta_out / s where the walls slip,
 * with sigma_xy (sign: the wall's shear stress; impulses per step divided by dt) made of
 *     kinetic    -sum_i w m_i v_x v_y over each flight (the velocities after each collision, then
 *                 the corrections for the flights that a wall or the membrane broke)
 *     collision  -sum_cells w(cell) sum_i (y_i - Y) dp_x,i, Y any point of the cell (the impulses
 *                 sum to zero); in a box -sum_cells w_x(cell) sum_i W_y(y_i) dp_x,i, W_y the
 *                 integral of w_y (exact in y where w_y bends inside a cell); in a contour's zone
 *                 -sum_i w(middle of the path from the cell's centre) (y_i - Y) dp_x,i, Y the
 *                 centre: the mean over the rule's draws given the particles before the collision
 *                 (collide_mean_virial: the same mean, less noise); in a cell cut by a wall the
 *                 drawn impulses, Y on the wall (the virtual particles are the wall: their
 *                 impulse acts there)
 *     events     -sum y dp_x over the three bodies of each scattering event, and the hops
 *     membrane   -sum_k [(x F_y + y F_x) / 2 + m_p v_x v_y] over the beads (w = 1 there)
 * and the velocity term from the particles in the ramps, sum_i (v_x dw/dy / s + v_y dw/dx) / n. Over the
 * whole period (a strip with w = 1) this is the momentum balance of the channel: its mean is the wall
 * stress's exactly, for any bead layer. Every rule conserves angular momentum, so each part equals
 * its symmetric form. The noise is that of the region's area, not the channel's, and eta_out enters
 * over the region's area.
 */
#ifndef MPC_STRESSSTRIP_H
#define MPC_STRESSSTRIP_H

#include <math.h>

#include "solvent.h"

/* The parts of Delta S_xy, in the observable's column order. */
enum {
    STRIP_KINETIC,        /* the solvent's kinetic term, with the velocities after each collision */
    STRIP_CORRECTIONS,    /* ... its corrections for the flights broken by a wall or the membrane */
    STRIP_COLLISION_ONE,  /* collision virial of the cells holding one species */
    STRIP_COLLISION_BOTH, /* ... of the cells holding inner and outer particles together */
    STRIP_EVENTS,         /* virial of the scattering events and the sent-back hops */
    STRIP_MEMBRANE,       /* the membrane's virial and bead kinetic term (the stresslet at lambda 1) */
    STRIP_VISCOUS,        /* -eta_out int w 2 E_xy dA */
    STRIP_PARTS
};

#define STRIP_RAYS 128
/* The contour's zone reaches this far beyond the box's ramps (cells): between rays its edge may
 * bulge past them by a few thousandths of a cell. */
#define STRIP_CONTOUR_PAD 0.5

/* vesicle.strip_region: wall to wall; bounded in y as in x, with a band along each wall; or, in the
 * box's place, a region that follows the beads' contour (the bands stay). The last two fall back
 * to the strip on the steps where the box's ramps would meet the bands'. */
typedef enum { STRIP_REGION_STRIP, STRIP_REGION_BOX, STRIP_REGION_CONTOUR } mpc_strip_region;

typedef struct {
    int full;          /* the strip covers the period: w does not depend on x */
    int full_y;        /* it runs wall to wall: w does not depend on y */
    double cx, lx;     /* centre, in [0, lx), and the period */
    double x0, x1, r;  /* w_x = 1 on [x0, x1] relative to cx, ramps of width r */
    double y0, y1;     /* w_y = 1 on [y0, y1] (lab y), ramps of width r (unless full_y) ... */
    double ly;         /* ... and on the wall bands [0, STRIP_WALL_BAND], [ly - STRIP_WALL_BAND, ly] */
    double dt;         /* collision step, for the impulse virials */
    int contour;       /* in the box's y-range, a region that follows the beads instead (the bands
                          stay): w = 1 out to reach[j] along ray j from (ox, oy), then the ramp */
    double ox, oy;     /* the beads' centroid, ox relative to cx */
    double reach[STRIP_RAYS];
    double zy0, zy1;   /* the contour's zone in y: the box's y-range, its ramps and the pad */
    double rin, rout;  /* w = 1 within rin of (ox, oy), 0 beyond rout: no angle needed there */
} mpc_stress_strip;

/* The wall bands' plateau: the cells a wall cuts lie within a cell of it. */
#define STRIP_WALL_BAND 1.0

/* The region around beads x, y (n of them): their x-range widened by margin, ramps of width ramp;
 * lx the period. A box (region, walls at 0 and ly > 0): the y-range too, with a band along each
 * wall (where the walls' response to the vesicle lies), where the box's ramps do not meet the
 * bands'; else wall to wall. A contour: the box, with w in its y-range 1 out to the beads widened
 * by margin along each ray from their centroid, then the ramp. */
void stress_strip_around(mpc_stress_strip *b, int n, const double *x, const double *y, double margin,
                         double ramp, double lx, double ly, mpc_strip_region region, double dt);

/* A piecewise-linear weight of coordinate d: 1 on [a, b], 0 beyond ramps of width r; its slope. */
static inline double stress_strip_ramp(double d, double a, double b, double r, double *slope)
{
    *slope = 0;
    if (d >= a && d <= b)
        return 1;
    if (d < a) {
        if (d <= a - r)
            return 0;
        *slope = 1 / r;
        return (d - (a - r)) / r;
    }
    if (d >= b + r)
        return 0;
    *slope = -1 / r;
    return (b + r - d) / r;
}

/* x relative to the centre, nearest image (x and cx in [0, lx), x may stray by a flight: two
 * comparisons) */
static inline double stress_strip_dx(const mpc_stress_strip *b, double x)
{
    double d = x - b->cx;
    return d + (d < -0.5 * b->lx ? b->lx : d >= 0.5 * b->lx ? -b->lx : 0);
}

/* w_x at x (any image) and its slope. */
static inline double stress_strip_weight_x(const mpc_stress_strip *b, double x, double *slope)
{
    *slope = 0;
    if (b->full)
        return 1;
    return stress_strip_ramp(stress_strip_dx(b, x), b->x0, b->x1, b->r, slope);
}

/* w_y at y and its slope: a wall band's below the box's lower ramp (y < y0 - r) and above its upper
 * one (y > y1 + r), the box's between (the bands' ramps end before the box's begin:
 * stress_strip_around) */
static inline double stress_strip_weight_y(const mpc_stress_strip *b, double y, double *slope)
{
    *slope = 0;
    if (b->full_y)
        return 1;
    if (y < b->y0 - b->r)
        return stress_strip_ramp(y, -1e300, STRIP_WALL_BAND, b->r, slope);
    if (y > b->y1 + b->r)
        return stress_strip_ramp(y, b->ly - STRIP_WALL_BAND, 1e300, b->r, slope);
    return stress_strip_ramp(y, b->y0, b->y1, b->r, slope);
}

/* int_{a - r}^{d} of stress_strip_ramp(., a, b, r): 0 before the ramp, (b - a + r) after it. */
static inline double stress_strip_ramp_integral(double d, double a, double b, double r)
{
    if (d <= a - r)
        return 0;
    if (d < a)
        return (d - (a - r)) * (d - (a - r)) / (2 * r);
    if (d <= b)
        return 0.5 * r + (d - a);
    if (d < b + r)
        return b - a + r - (b + r - d) * (b + r - d) / (2 * r);
    return b - a + r;
}

/* W_y(y) = int_0^y w_y dy' (y in the channel, [0, ly]): the lever of a collision's impulses in the
 * Irving-Kirkwood stress of a weight that varies in y. An impulse dp_x carried from height y_a to
 * y_b crosses every line between, each weighted by w_y: w_y over that path is W_y(y_b) - W_y(y_a),
 * exact for any w_y, where w_y(cell centre) (y_b - y_a) is exact only where w_y is linear across
 * the cell (not at a ramp's ends). The box's three ramps do not meet (stress_strip_around), so
 * their integrals add. */
static inline double stress_strip_weight_y_integral(const mpc_stress_strip *b, double y)
{
    if (b->full_y)
        return y;
    const double B = STRIP_WALL_BAND, r = b->r;
    double d = y - B; /* the bottom band: 1 up to B, then its ramp down */
    double bottom = d <= 0 ? y : d < r ? B + d - d * d / (2 * r) : B + 0.5 * r;
    return bottom + stress_strip_ramp_integral(y, b->y0, b->y1, r) +
           stress_strip_ramp_integral(y, b->ly - B, 1e300, r);
}

/* The rays' angle coordinate: the diamond angle q in [0, 4] of (dx, dy) != 0, monotone in the polar
 * angle theta (dq/dtheta = rho^2 / a^2 in [1/2, 1], a = |dx| + |dy|) and cheaper than atan2; ray j
 * lies at q = 4 j / STRIP_RAYS. Its gradient is (-dy, dx) / a^2 in every quadrant. */
static inline double stress_strip_diamond(double dx, double dy, double *a)
{
    *a = fabs(dx) + fabs(dy);
    if (dy >= 0)
        return dx >= 0 ? dy / *a : 1 - dx / *a;
    return dx < 0 ? 2 - dy / *a : 3 + dx / *a;
}

/* The contour region's weight at (x, y) and its gradient: 1 - (rho - R(q)) / r on its ramp, R
 * linear in the diamond angle q between the rays. */
static inline double stress_strip_contour_weight(const mpc_stress_strip *b, double x, double y,
                                                 double *dwdx, double *dwdy)
{
    double dx = stress_strip_dx(b, x) - b->ox, dy = y - b->oy, rho2 = dx * dx + dy * dy;
    *dwdx = *dwdy = 0;
    if (rho2 <= b->rin * b->rin)
        return 1;
    if (rho2 >= b->rout * b->rout)
        return 0;
    double a, t = stress_strip_diamond(dx, dy, &a) * (STRIP_RAYS / 4.0);
    t -= t >= STRIP_RAYS ? STRIP_RAYS : 0; /* q = 4 just below the x-axis: the full turn */
    int j = (int)t;
    double f = t - j;
    int k = j + 1 < STRIP_RAYS ? j + 1 : 0;
    double R = b->reach[j] + f * (b->reach[k] - b->reach[j]);
    if (rho2 <= R * R)
        return 1;
    double rho = sqrt(rho2);
    if (rho >= R + b->r)
        return 0;
    double dRdq = (b->reach[k] - b->reach[j]) * (STRIP_RAYS / 4.0), a2 = a * a;
    *dwdx = -(dx / rho + dRdq * dy / a2) / b->r;
    *dwdy = -(dy / rho - dRdq * dx / a2) / b->r;
    return 1 - (rho - R) / b->r;
}

/* w = w_x w_y at (x, y) and its gradient (the contour's weight in its place). */
static inline double stress_strip_weight(const mpc_stress_strip *b, double x, double y,
                                         double *dwdx, double *dwdy)
{
    if (b->contour && y >= b->zy0 && y <= b->zy1)
        return stress_strip_contour_weight(b, x, y, dwdx, dwdy);
    double sx, sy, wx = stress_strip_weight_x(b, x, &sx), wy = stress_strip_weight_y(b, y, &sy);
    *dwdx = sx * wy;
    *dwdy = wx * sy;
    return wx * wy;
}

/* How far beyond [x0, x1] (relative to cx) w or its gradient may be nonzero. */
static inline double stress_strip_x_reach(const mpc_stress_strip *b)
{
    return b->r + (b->contour ? STRIP_CONTOUR_PAD : 0);
}

/* int w dx */
static inline double stress_strip_width(const mpc_stress_strip *b)
{
    return b->full ? b->lx : b->x1 - b->x0 + b->r;
}

/* int w_y dy over the channel's height ly */
static inline double stress_strip_height(const mpc_stress_strip *b, double ly)
{
    return b->full_y ? ly : b->y1 - b->y0 + b->r + 2 * (STRIP_WALL_BAND + 0.5 * b->r);
}

/* Adds the kinetic and velocity parts of the particles of s to part[STRIP_KINETIC] and
 * part[STRIP_VISCOUS] (its particle sum; the wall term, w_y = 1 at both walls, is added once per
 * step by the caller),
 * the weight taken at the middle of each particle's next flight of dt; eta_out and the number
 * density n scale the velocity term, and its u_x dw/dy part (a box's or a contour's) is divided by
 * bulk_slope: the outer fluid's stress over its strain is eta_out / bulk_slope where the walls
 * slip (vesicle.bulk_slope; 1 leaves it eta_out, bitwise). */
void stress_strip_particles(const mpc_stress_strip *b, const mpc_solvent *s, double eta_out,
                            double bulk_slope, double n, double *part);

/* The collision virial of one cell: -sum m_i (ry_i - y0) (vx_i - vx0_i) over its n particles,
 * offsets ry inside the cell, velocities before (vx0) and after (vx). */
static inline double stress_strip_cell_virial(int n, const double *ry, double y0, const double *vx0,
                                              const double *vx, const unsigned char *sp,
                                              const double *mass)
{
    double v = 0;
    for (int i = 0; i < n; i++)
        v -= mass[sp[i]] * (ry[i] - y0) * (vx[i] - vx0[i]);
    return v;
}

#endif
