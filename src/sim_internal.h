/* sim_internal.h — the state of a run, shared by the driver (sim.c) and the checkpoints
 * (checkpoint.c). Not part of the public interface (sim.h). */
#ifndef MPC_SIM_INTERNAL_H
#define MPC_SIM_INTERNAL_H

#include "sim.h"
#include "vesicle.h"
#include "fields.h"

enum { S_VISCOSITY, S_STRESS, S_TEMPERATURE, S_PARTICLES, S_MOMENTUM, S_PROFILE, S_POISEUILLE,
       S_ETA_I, S_INCLINATION, S_GYRATION, S_ASPHERICITY, S_COM, S_AREA, S_LENGTH, S_LEAKS,
       S_MEMBRANE_T, S_BOND_VAR, S_MODES, S_POSITION, S_COUNT };

struct mpc_sim {
    mpc_scene sc;
    MPI_Comm comm;
    int rank, size, verbose;
    mpc_geometry geo;
    mpc_domain dom;
    mpc_solvent sol;
    mpc_cells cells;
    mpc_rng rng;
    mpc_collision rule;
    mpc_cell_scratch scratch;
    mpc_timers timers;
    long step, start_step; /* start_step: where this leg (run or restart) began */
    double wall_start; /* MPI_Wtime at sim_create: run.max_hours counts from here */
    double total_mass;

    /* Window accumulators (local), and totals since the start for the momentum balance. */
    mpc_wall_momentum dp_window, dp_total;
    mpc_temperature_sums tsum;
    double *prof_mass, *prof_mom; /* per row */
    double *reduce_buf;
    int reduce_len;

    /* Start values (every rank). */
    long long n_start;
    double p_start[2];

    /* Rank 0: output and the series kept for the summary. */
    int have_output;
    mpc_h5md out;
    int sid[S_COUNT];
    /* One value per sample (profiles: L_y values per sample); the summary skips the leading
     * run.discard fraction, so that it does not depend on where a run was restarted. */
    mpc_series eta, stress[2], temperature, curvature, slope, profiles;
    double *profile_mean; /* at the end, every rank */
    double next_progress, t0;

    /* Flow fields (run.fields_every > 0 and an output file). */
    int have_fields;
    mpc_fields fields;
    char fields_file[600];

    /* Vesicle (has_vesicle only). Shape observables and the spectrum live on rank 0, the owner. */
    mpc_vesicle ves;
    unsigned char *skip;
    size_t skip_capacity;
    mpc_modes *modes;
    int nmodes;
    double *mode_a, *mode_b, *mode_window; /* window sums of a_n^2 (n = 0..nmax), then b_n^2 */
    long mode_window_count;
    mpc_series *mode_series; /* per n: window means of (a_n^2 + b_n^2) / 2 */
    double *mode_mean, *mode_err; /* at the end, every rank */
    double radius_window, radius_mean;
    mpc_series radius;
    double *pos_buf;
    mpc_series eta_i, theta, asph, ycm, mem_t, bond_var, area, length;
    long long leaks_max;
};

#endif
