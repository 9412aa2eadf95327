/* modes.h — Fourier spectrum of the membrane's radial deviations, with FFTW.
 *
 * Around the centre of mass, r(phi) = R [1 + sum_n (a_n cos n phi + b_n sin n phi)]. The bead radii
 * are interpolated linearly in phi onto M = N_p equally spaced angles (the ring is star-shaped at
 * the reduced areas of interest) and transformed with a real-to-complex FFT:
 * R = c_0 / M, a_n = 2 Re c_n / (M R), b_n = -2 Im c_n / (M R).
 */
#ifndef MPC_MODES_H
#define MPC_MODES_H

#include "membrane.h"

typedef struct mpc_modes mpc_modes;

mpc_modes *modes_create(int nbeads, int nmax);
void modes_destroy(mpc_modes **m);
/* Computes a_n, b_n for n = 0..nmax (a_0 = b_0 = 0) and returns R. */
double modes_compute(mpc_modes *md, const mpc_membrane *m, double *a, double *b);

#endif
