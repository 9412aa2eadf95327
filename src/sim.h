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

#include <math.h>

#include "cells.h"
#include "collide.h"
#include "comm.h"
#include "domain.h"
#include "h5md.h"
#include "observables.h"
#include "rng.h"
#include "scene.h"
#include "solvent.h"
#include "stats.h"
#include "stream.h"
#include "timers.h"

/* End of a run, identical on every rank: its self-check and timing. What it measured is the
 * registry's (observables.h), read with sim_stat. */
typedef struct {
    long long particles_start, particles_end;
    double momentum_residual; /* |P_end - P_start - wall impulse - body-force impulse| / sqrt(N kT) */
    int samples;              /* samples entering the means */
    long long leaks_max;      /* vesicle scenes: the largest leak count seen at a sample */
    long long scatter_events; /* ... in this leg of the run (and in the sample window open at its
                                 checkpoint, which a restart carries on) */
    long long found_across, sent_back; /* normal coupling, this leg: particles found on the wrong
                                          side of their nearest bond, and those flown back */
    long long box_wall_to_wall; /* vesicle.strip_region box or contour, this leg: the steps on
                                   which the box did not fit and the strip ran wall to wall */
    long long contour_as_box;   /* vesicle.strip_region contour, this leg: the steps on which it
                                   ran as the box (the box spanned the period, or a ray from the
                                   beads' centroid met no bead's disk) */
    double seconds;   /* wall-clock time of the loop */
    long step;        /* step reached */
    int stopped;      /* 1: stopped early by a signal or run.max_hours (a checkpoint was written) */
    double updates;   /* particle updates (particles x steps) */
    double stage_seconds[TIMER_COUNT]; /* per stage, mean over ranks */
} mpc_run_record;

typedef struct mpc_sim mpc_sim;

/* Collective. Builds the initial state of scene sc, or, with restart not NULL, the state of that
 * checkpoint (the output file is then appended to). comm is copied. Stops every rank with a message if the scene
 * cannot run on this many ranks or the output cannot be created. verbose (rank 0 prints): 0 nothing,
 * 1 the end-of-run summary and timers, 2 also the start banner and progress lines. */
mpc_sim *sim_create(const mpc_comm *comm, const mpc_scene *sc, const char *scene_text, int noverrides,
                    char *const *overrides, int verbose, const char *restart);
/* Local (one rank): the checks of its output and checkpoint paths that sim_create makes, without
 * taking their locks; -1 with the one line in why on a refusal. For the ensemble, which marks such
 * a point failed and goes on, where sim_create would stop every member. */
int control_check_point_files(const mpc_scene *sc, const char *restart, char *why, size_t len);
/* Local. The stages scene sc runs on `ranks` ranks, in the order of a step (timer ids into ids, at
 * most TIMER_COUNT); returns their number. */
int sim_stages(const mpc_scene *sc, int ranks, int *ids);
/* Asks the run to stop at the next check (every 10 steps): safe to call from a signal handler. */
void sim_request_stop(int signal_number);
/* Collective. Runs every step of the scene (or until told to stop) and fills *rec. */
void sim_run(mpc_sim *sim, mpc_run_record *rec);
/* The statistics of component k of observable id over the samples after run.discard
 * (OBS_STAT_NONE where the scene does not measure it; its whole error: obs_whole_error); valid
 * after sim_run, on every rank. */
mpc_obs_stat sim_stat(const mpc_sim *sim, mpc_obs_id id, int k);
/* Mean velocity profile u_x per cell row over the kept samples (length cells_y); valid after
 * sim_run, on every rank. */
const double *sim_profile(const mpc_sim *sim);
/* The shape spectrum <(a_n^2 + b_n^2) / 2>, n = 0..nmax, with block-averaged errors, and the mean
 * radius R; valid after sim_run on every rank. Returns nmax, or -1 without a vesicle. */
int sim_mode_spectrum(const mpc_sim *sim, double *radius, const double **mean, const double **err);
/* Collective. Frees everything and clears *sim. */
void sim_destroy(mpc_sim **sim);

#endif
