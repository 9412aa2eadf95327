/* sim.h — one simulation: the state of every stage and the collision-step loop. Collective.
 *
 * A step, in order (only the stages the scene calls for run):
 *   1. stream the solvent, bounce back at the walls, count the wall momentum (sigma^s)
 *   2. draw the grid shift (shared stream: the same on every rank)
 *   3. migrate particles to the rank owning their shifted column
 *   4. bin into cells; collide, with virtual wall particles in the cut cells (sigma^c)
 *   5. accumulate the velocity profile; every sample_every steps reduce and write the observables
 */
#ifndef MPC_SIM_H
#define MPC_SIM_H

#include <mpi.h>

#include "cells.h"
#include "collide.h"
#include "domain.h"
#include "h5md.h"
#include "rng.h"
#include "scene.h"
#include "solvent.h"
#include "stats.h"
#include "stream.h"
#include "timers.h"

/* End-of-run figures, identical on every rank. Means are over the samples after run.discard. */
typedef struct {
    long long particles_start, particles_end;
    double momentum_residual; /* |P_end - P_start - wall impulse - body-force impulse| / sqrt(N kT) */
    double eta, eta_err;      /* wall stress / nominal shear rate 2 v_wall/L_y (NaN without walls
                                 in motion) */
    double eta_bulk, eta_bulk_err; /* wall stress / fitted bulk shear rate: free of wall slip */
    double stress[2], stress_err[2]; /* bottom, top wall stress sigma_xy */
    double eta_poiseuille, eta_poiseuille_err; /* from the fitted parabola (NaN without body force) */
    double slope_ratio, slope_ratio_err;       /* fitted bulk slope / (2 v_wall / L_y) */
    double temperature, temperature_err;
    int samples;      /* samples entering the means */
    /* With a vesicle (NaN otherwise): */
    double eta_intrinsic, eta_intrinsic_err;
    double theta, theta_err, theta_sd;   /* inclination: mean, its error, spread */
    double asphericity, asphericity_err;
    double ycm, ycm_err, ycm_sd;
    double area_error, length_error;         /* <S/S0 - 1>, <L/L0 - 1> */
    double area_error_max, length_error_max; /* max |S/S0 - 1|, |L/L0 - 1| over samples */
    double membrane_kT, bond_variance;    /* bead kinetic temperature, <(b - r0)^2> */
    long long leaks_max;                  /* largest leak count seen at a sample */
    long long scatter_events;
    double seconds;   /* wall-clock time of the loop */
    long step;        /* step reached */
    int stopped;      /* 1: stopped early by a signal or run.max_hours (a checkpoint was written) */
    double updates;   /* particle updates (particles x steps) */
} mpc_results;

typedef struct mpc_sim mpc_sim;

/* Collective. Builds the initial state of scene sc, or, with restart not NULL, the state of that
 * checkpoint (the output file is then appended to). Stops every rank with a message if the scene
 * cannot run on this many ranks or the output cannot be created. verbose (rank 0 prints): 0 nothing,
 * 1 the end-of-run summary and timers, 2 also the start banner and progress lines. */
mpc_sim *sim_create(MPI_Comm comm, const mpc_scene *sc, const char *scene_text, int noverrides,
                    char *const *overrides, int verbose, const char *restart);
/* Asks the run to stop at the next check (every 10 steps): safe to call from a signal handler. */
void sim_request_stop(int signal_number);
/* Collective. Runs every step of the scene (or until told to stop) and fills *res. */
void sim_run(mpc_sim *sim, mpc_results *res);
/* Mean velocity profile u_x per cell row over the kept samples (length cells_y); valid after
 * sim_run, on every rank. */
const double *sim_profile(const mpc_sim *sim);
/* The shape spectrum <(a_n^2 + b_n^2) / 2>, n = 0..nmax, with block-averaged errors, and the mean
 * radius R; valid after sim_run on every rank. Returns nmax, or -1 without a vesicle. */
int sim_mode_spectrum(const mpc_sim *sim, double *radius, const double **mean, const double **err);
/* Collective. Frees everything and clears *sim. */
void sim_destroy(mpc_sim **sim);

#endif
