/* membrane.h — the vesicle membrane: a closed ring of beads, its potentials, the velocity-Verlet
 * integrator and the shape observables. Plain arrays, no MPI.
 *
 *   U_bond = kappa_h sum (|r_i - r_{i-1}| - r0)^2 / (2 r0^2)
 *   U_bend = (kappa / r0) sum (1 - cos beta_i),  beta_i the angle between bonds i and i+1
 *   U_area = kappa_S (S - S0)^2 / (2 r0^4),      S the signed (counter-clockwise > 0) polygon area
 *
 * Bead coordinates are unwrapped in x (the ring stays one piece across the periodic boundary);
 * whoever compares them with solvent positions takes the nearest periodic image.
 */
#ifndef MPC_MEMBRANE_H
#define MPC_MEMBRANE_H

#include "stream.h"

enum { MEMBRANE_WORK = 8 };

typedef struct {
    int n;
    double *x, *y, *vx, *vy, *fx, *fy;
    double mass;                 /* m_p */
    double r0;                   /* bond rest length L0 / N_p */
    double kappa_h, kappa, kappa_s, s0;
    double *work[MEMBRANE_WORK]; /* scratch of membrane_forces, n + 2 doubles each */
} mpc_membrane;


void membrane_init(mpc_membrane *m, int n);
void membrane_destroy(mpc_membrane *m);

/* Lays the beads equally spaced (in arc length) on an ellipse, counter-clockwise, major axis along
 * x, with contour length l0 and area s_star * pi R0^2, l0 = 2 pi R0, centred at (x0, y0). */
void membrane_ellipse(mpc_membrane *m, double radius, double s_star, double x0, double y0);

/* Forces into fx, fy. */
void membrane_forces(mpc_membrane *m);
/* The potential energy U_bond + U_bend + U_area. */
double membrane_energy(const mpc_membrane *m);

/* nsub velocity-Verlet substeps of dtp; fx, fy must hold the forces of the current positions (call
 * membrane_forces once before the first step). Beads that cross a wall are bounced back like the
 * solvent; the momentum the walls give is added to *dp. */
void membrane_verlet(mpc_membrane *m, double dtp, int nsub, const mpc_geometry *geo,
                     mpc_wall_momentum *dp);

double membrane_kinetic(const mpc_membrane *m);
/* The largest distance of a bead from where (x0, y0) say it was. */
double membrane_farthest_from(const mpc_membrane *m, const double *x0, const double *y0);
double polygon_area(int n, const double *x, const double *y);
double polygon_length(int n, const double *x, const double *y);
/* Whether (px, py) lies inside the polygon (ray casting). */
int polygon_contains(int n, const double *x, const double *y, double px, double py);

typedef struct {
    double cx, cy;         /* centre of mass */
    double big, small;     /* eigenvalues of the gyration tensor, Lambda_M >= Lambda_m */
    double theta;          /* angle of the main axis to x, in (-pi/2, pi/2] */
    double asphericity;    /* ((L_M - L_m) / (L_M + L_m))^2 */
    double area, length;
} mpc_shape;

void membrane_shape(const mpc_membrane *m, mpc_shape *s);
/* The beads' angular velocity about their centre, sum r x v / sum r^2 (r, v relative to the centre
 * and its velocity): omega for a rigid rotation, whatever the shape. */
double membrane_rotation(const mpc_membrane *m);
/* Centre of mass of the beads (equal masses; x unwrapped). */
void membrane_center(const mpc_membrane *m, double *cx, double *cy);

#endif
