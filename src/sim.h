/* sim.h — one simulation: its state and the collision-step loop. Collective.
 *
 * A step is a list of stages built at start from what the scene asks for (sim.c), in order:
 *   membrane  the vesicle owner's Verlet substeps          (vesicle scenes)
 *   handoff   bead positions and velocities to every rank  (vesicle scenes)
 *   stream    ballistic flight, wall bounce-back, the wall momentum sigma^s
 *   migrate   random grid shift (the same on every rank) and migration to the owner of the
 *             shifted column
 *   couple    solvent-bead scattering                      (vesicle scenes)
 *   bin       counting sort into the cells of the shifted grid
 *   collide   MPC collision, virtual wall particles in the cut cells (sigma^c)
 *   observe   profile and shape sums; every sample_every steps reduce and write the observables
 *   fields    flow-field sums and slices                   (run.fields_every > 0)
 *   output    flushing the output file and progress lines
 * The banner lists the stages that will run and the timer table times exactly those.
 */
#ifndef MPC_SIM_H
#define MPC_SIM_H

#include "cells.h"
#include "collide.h"
#include "comm.h"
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
    double eta_intrinsic, eta_intrinsic_err;       /* from the wall stress and eta_out */
    double eta_intrinsic_s, eta_intrinsic_s_err;   /* from the membrane's stresslet (its part) */
    double eta_intrinsic_strip, eta_intrinsic_strip_err; /* from the stress strip: complete, the one
                                                      to read */
    double stresslet, stresslet_err;               /* <S_xy> */
    double theta, theta_err, theta_sd;   /* inclination: mean, its error, spread */
    double asphericity, asphericity_err;
    double ycm, ycm_err, ycm_sd;
    double area_error, length_error;         /* <S/S0 - 1>, <L/L0 - 1> */
    double area_error_max, length_error_max; /* max |S/S0 - 1|, |L/L0 - 1| over samples */
    double membrane_kT, bond_variance;    /* bead kinetic temperature, <(b - r0)^2> */
    long long leaks_max;                  /* largest leak count seen at a sample */
    long long scatter_events;             /* in this leg of the run */
    long long found_across, sent_back;    /* normal coupling, this leg: particles found on the wrong
                                             side of their nearest bond, and those flown back */
    double seconds;   /* wall-clock time of the loop */
    long step;        /* step reached */
    int stopped;      /* 1: stopped early by a signal or run.max_hours (a checkpoint was written) */
    double updates;   /* particle updates (particles x steps) */
    double stage_seconds[TIMER_COUNT]; /* per stage, mean over ranks */
} mpc_results;

typedef struct mpc_sim mpc_sim;

/* Collective. Builds the initial state of scene sc, or, with restart not NULL, the state of that
 * checkpoint (the output file is then appended to). comm is copied. Stops every rank with a message if the scene
 * cannot run on this many ranks or the output cannot be created. verbose (rank 0 prints): 0 nothing,
 * 1 the end-of-run summary and timers, 2 also the start banner and progress lines. */
mpc_sim *sim_create(const mpc_comm *comm, const mpc_scene *sc, const char *scene_text, int noverrides,
                    char *const *overrides, int verbose, const char *restart);
/* Local. The stages scene sc runs on `ranks` ranks, in the order of a step (timer ids into ids, at
 * most TIMER_COUNT); returns their number. */
int sim_stages(const mpc_scene *sc, int ranks, int *ids);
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
