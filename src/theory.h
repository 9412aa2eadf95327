/* theory.h — closed-form results for the 2D MPC-AT solvent, used by the end-of-run summary and the
 * tests. All take kT and the particle mass m explicitly; a = 1. */
#ifndef MPC_THEORY_H
#define MPC_THEORY_H

/* Shear viscosity of MPC-AT+a in 2D, the large-n form of the paper's eq. (3):
 * eta = (m/dt) [ (l/a)^2 (n^2/(n-1) - n/2) + (n - 7/5)/24 ],  l = dt sqrt(kT/m). */
double theory_viscosity(double n, double dt, double kT, double m);

/* One-collision velocity retention <v'.v>/<v.v> for Poisson cell occupancy (cells of one particle
 * are left unchanged): AT+a (3/(2n))(1 - e^-n) - e^-n/2, AT-a (1 - e^-n)/n. Exact at any dt. */
double theory_retention(double n, int angular);

/* Self-diffusion of AT+a in 2D under molecular chaos (mean free path >~ a):
 * D = (kT dt/m) [2n/(2n - 3 + (n + 3)e^-n) - 1/2]. */
double theory_diffusion(double n, double dt, double kT, double m);

#endif
