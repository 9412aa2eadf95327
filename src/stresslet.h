/* stresslet.h — the vesicle's extra shear stress from the membrane (plain arrays, no MPI).
 *
 * Batchelor's particle stress for a closed membrane in a fluid of viscosity eta_out with an inner
 * fluid of viscosity eta_in (docs/stresslet.md derives it and its signs):
 *     S_xy = -sum_i [ (x_i F_y,i + y_i F_x,i) / 2 + m_p v_x,i v_y,i ]
 *            + (eta_in - eta_out) oint (u_x n_y + u_y n_x) dl,
 * F the membrane's internal forces on the beads, positions and velocities relative to the ring's
 * centre of mass and drift, n the outward normal, u the membrane velocity (bond midpoints). The
 * first term is the force dipole the membrane exerts on the fluid (the bead inertia enters through
 * the virial theorem: <sum m x a_y> = -<sum m v_x v_y> in a steady state); the second is the
 * stress of the inner fluid that differs from the outer one. The extra viscosity is then
 * eta - eta_out = <S_xy> / (L_x L_y gamma_dot), i.e. eta_I = <S_xy> / (eta_out gamma_dot S0).
 */
#ifndef MPC_STRESSLET_H
#define MPC_STRESSLET_H

#include "membrane.h"

typedef struct {
    double virial;  /* -sum (x F_y + y F_x) / 2 */
    double kinetic; /* -sum m v_x v_y */
    double contour; /* oint (u_x n_y + u_y n_x) dl, to be multiplied by eta_in - eta_out */
    double drift;   /* -N m U_x U_y, U the ring's mean velocity: the lab frame's kinetic term less
                       the relative one above (the strip holds it, the stresslet does not) */
} mpc_stresslet;

/* The three parts for the ring m (forces fx, fy of its current positions). */
mpc_stresslet stresslet_parts(const mpc_membrane *m);
/* S_xy for a viscosity difference eta_in - eta_out. */
double stresslet_xy(const mpc_stresslet *p, double eta_difference);
/* The membrane's part of the strip's Irving-Kirkwood stress (stressstrip.h): its virial and the
 * beads' kinetic term in the lab frame, as the solvent's. */
double stresslet_strip_part(const mpc_stresslet *p);

#endif
