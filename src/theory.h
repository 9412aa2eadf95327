/* theory.h — closed-form results for the 2D MPC solvent, used by the end-of-run summary and the
 * tests. All take kT and the particle mass m explicitly; a = 1, n particles per cell on average.
 *
 * Shear viscosities, one per collision rule. Each is a kinetic part proportional to dt plus a
 * collisional part proportional to 1/dt (so eta(dt) = A dt + B/dt for every rule). */
#ifndef MPC_THEORY_H
#define MPC_THEORY_H

/* MPC-AT+a, the large-n form of the paper's eq. (3) (Noguchi and Gompper, PRE 78, 016706 (2008)):
 * eta = (m/dt) [ (l/a)^2 (n^2/(n-1) - n/2) + (n - 7/5)/24 ],  l = dt sqrt(kT/m). */
double theory_viscosity_at_plus_a(double n, double dt, double kT, double m);

/* MPC-AT-a (Gompper, Ihle, Kroll and Winkler, Adv. Polym. Sci. 221, 1 (2009), sec. 5, with d = 2):
 * eta = n kT dt [ n/(n - 1 + e^-n) - 1/2 ] + (m/(12 dt)) (n - 1 + e^-n). */
double theory_viscosity_at_minus_a(double n, double dt, double kT, double m);

/* SRD with rotation by +-alpha (radians) in 2D (Kikuchi, Pooley, Ryder and Yeomans, J. Chem. Phys.
 * 119, 6388 (2003); Ihle and Kroll, PRE 67, 066705 (2003); Gompper et al. 2009 sec. 5, d = 2):
 * eta = (n kT dt/2) [ n/((n - 1 + e^-n) sin^2 alpha) - 1 ] + (m/(12 dt)) (n - 1 + e^-n)(1 - cos alpha).
 * Kinetic part: the xy stress of the relative velocities turns by 2 alpha, so it keeps the fraction
 * 1 - 2 sin^2(alpha) (n - 1 + e^-n)/n per collision; collisional part: a^2/(6 d dt) times the same
 * Poisson weight and (1 - cos alpha). Molecular chaos; with the grid shift. */
double theory_viscosity_srd(double n, double dt, double kT, double m, double alpha);

/* One-collision velocity retention <v'.v>/<v.v> for Poisson cell occupancy (cells of one particle
 * are left unchanged): AT+a (3/(2n))(1 - e^-n) - e^-n/2, AT-a (1 - e^-n)/n. Exact at any dt. */
double theory_retention(double n, int angular);

/* Self-diffusion of AT+a in 2D under molecular chaos (mean free path >~ a):
 * D = (kT dt/m) [2n/(2n - 3 + (n + 3)e^-n) - 1/2]. */
double theory_diffusion(double n, double dt, double kT, double m);

#endif
