/* observables.h — the registry of everything a run measures.
 *
 * Each observable is one entry of the table in observables.c: its name (the H5MD path
 * observables/<name>, or particles/membrane/position), shape, unit, meaning, the stage that fills
 * it, when a scene needs it, how ranks combine it, and how its summary line reads. The output file,
 * the series kept for the end-of-run statistics (and checkpointed), the summary, `mpcves
 * observables` and docs/observables.md are all driven by that table, so adding an observable is one
 * entry plus the code that computes its value (in sample.c).
 *
 * An entry reduced "at the sample" is the registry's own: each rank fills its local value
 * (obs_local, in sample.c's sample_locals), the registry packs them into the sample's reduction
 * (obs_locals_pack) and sets rank 0's values from the sums (obs_locals_set). For the others, at a
 * sample rank 0 fills each active observable's value with obs_set(); obs_commit() then
 * writes the active ones to the output and pushes the kept ones onto their series. The summary
 * leaves out the samples at steps <= run.discard * run.steps, so it does not depend on where a run
 * was restarted.
 */
#ifndef MPC_OBSERVABLES_H
#define MPC_OBSERVABLES_H

#include <math.h>
#include <stdio.h>

#include "h5md.h"
#include "scene.h"
#include "stats.h"

typedef enum {
    OBS_VISCOSITY,
    OBS_VISCOSITY_BULK,
    OBS_WALL_STRESS,
    OBS_TEMPERATURE,
    OBS_KINETIC_ENERGY,
    OBS_PARTICLES,
    OBS_MOMENTUM,
    OBS_MOMENTUM_MOMENT,
    OBS_VELOCITY_PROFILE,
    OBS_POISEUILLE_VISCOSITY,
    OBS_PROFILE_SLOPE,
    OBS_PROFILE_CURVATURE,
    OBS_ETA_INTRINSIC_STRIP,
    OBS_STRIP_STRESS,
    OBS_ETA_INTRINSIC,
    OBS_STRESSLET,
    OBS_ETA_INTRINSIC_STRESSLET,
    OBS_INCLINATION,
    OBS_GYRATION,
    OBS_ASPHERICITY,
    OBS_CENTER_OF_MASS,
    OBS_CENTER_VELOCITY,
    OBS_MEMBRANE_ROTATION,
    OBS_AREA,
    OBS_AREA_ERROR,
    OBS_LENGTH,
    OBS_LENGTH_ERROR,
    OBS_LEAKS,
    OBS_MEMBRANE_TEMPERATURE,
    OBS_BOND_VARIANCE,
    OBS_MODE_SPECTRUM,
    OBS_MODE_POWER,
    OBS_MODE_RADIUS,
    OBS_MEMBRANE_POSITION,
    OBS_COUNT
} mpc_obs_id;

/* Per observable and component, over the kept samples (or, for a derived entry, from the
 * statistics of the ones it is derived from). */
typedef struct {
    double mean, err, sd, max_abs;
    double tau, independent; /* integrated autocorrelation time (samples), n / (2 tau) */
    int too_short;           /* the error bar is not to be trusted (stats.h) */
    double ref;              /* the error the reference eta_out adds (a longer run does not shrink
                                it): the whole error is hypot(err, ref) */
} mpc_obs_stat;

#define OBS_STAT_NONE ((mpc_obs_stat){NAN, NAN, NAN, NAN, NAN, NAN, 1, 0})

/* The whole error of a mean: the run's and the reference eta_out's. */
static inline double obs_whole_error(mpc_obs_stat st) { return hypot(st.err, st.ref); }

/* A target of run.target_error: the block error of component k of observable id. */
typedef struct {
    int id, k;
    double error;
} mpc_obs_target;

#define OBS_MAX_TARGETS 8
/* Fewest kept samples before a target may count as met (and the error must not be flagged as too
 * short, stats.h). */
#define OBS_TARGET_MIN_SAMPLES 64

typedef struct {
    const mpc_scene *sc;
    int active[OBS_COUNT];
    int width[OBS_COUNT];       /* values per sample (1 for a scalar) */
    double *value[OBS_COUNT];   /* this sample's values (rank 0) */
    double *local[OBS_COUNT];   /* entries reduced at the sample: this rank's part (every rank) */
    mpc_series *series[OBS_COUNT]; /* kept observables: one series per component (rank 0) */
    mpc_obs_stat *stat[OBS_COUNT]; /* per component, after obs_summarize (every rank) */
    int out_id[OBS_COUNT];      /* H5MD series handle, or -1 */
    double balance[OBS_COUNT];  /* > 0: the mean's error is taken with balance * (M_k - M_k-1) taken
                                   off each window (M the momentum moment); see obs_init */
    size_t min_window[OBS_COUNT]; /* the error's autocorrelation window spans at least this many
                                     samples (1 tau_c for the eta_I estimators; obs_init) */
    int nmodes;
    mpc_obs_target target[OBS_MAX_TARGETS];
    int ntargets;
} mpc_observables;

/* Decides which observables scene sc needs; nmodes is the highest mode of the spectrum. Local. */
void obs_init(mpc_observables *o, const mpc_scene *sc, int nmodes);
void obs_destroy(mpc_observables *o);
/* The highest mode of the shape spectrum scene sc measures (vesicle.modes, at most N_p/2; 0
 * without a vesicle). */
int obs_nmodes(const mpc_scene *sc);
/* Doubles rank 0 keeps per sample for scene sc (its kept series), for the memory estimate. */
int obs_kept_per_sample(const mpc_scene *sc);
/* Rank 0: declares the written observables in the output file. */
void obs_open_output(mpc_observables *o, mpc_h5md *out);

/* Rank 0, at a sample: sets the values of observable id (width values). */
void obs_set(mpc_observables *o, mpc_obs_id id, const double *values);
void obs_set1(mpc_observables *o, mpc_obs_id id, double value);
/* Every rank: the local part of an entry reduced at the sample (width doubles, summed over ranks
 * into its value); NULL where the scene does not measure it. */
double *obs_local(mpc_observables *o, mpc_obs_id id);
/* Every rank: copies the local parts, entry after entry, into buf (NULL: only counts them);
 * returns their number of doubles. */
size_t obs_locals_pack(const mpc_observables *o, double *buf);
/* Rank 0: sets those entries' values from their sums over the ranks, laid out as packed. */
void obs_locals_set(mpc_observables *o, const double *sums);
/* Rank 0: writes this sample (out may be NULL) and pushes the kept values. */
void obs_commit(mpc_observables *o, mpc_h5md *out, long step, double time);

/* Rank 0, after obs_summarize: sets the statistics of component k of a derived entry (or the
 * reference part of a kept one's). */
void obs_set_stat(mpc_observables *o, mpc_obs_id id, int k, mpc_obs_stat st);

/* Samples the summary leaves out of a series of n samples. */
size_t obs_discarded(const mpc_observables *o, size_t n);
/* Rank 0: statistics of every kept observable (the caller broadcasts them with obs_stat_bytes). */
void obs_summarize(mpc_observables *o);
/* The statistics of component k of id (NaN when the observable is not active). */
mpc_obs_stat obs_stat(const mpc_observables *o, mpc_obs_id id, int k);
/* Number of kept samples of id after the discard. */
size_t obs_samples(const mpc_observables *o, mpc_obs_id id);
/* What a run's error bars cost, for the summary: block errors fall as 1/sqrt(T), so half an error
 * bar needs four times the run. */
typedef struct {
    double time;       /* time spanned by the kept samples, in unit */
    const char *unit;  /* "tau_c" (vesicle scenes) or "time units" */
    double core_hours; /* of this whole run at its rate (this leg's, after a restart) */
    int ranks;
} mpc_obs_cost;
/* "after T UNIT; +- ERR/2 needs about F T UNIT, ~H core-hours on N ranks" into buf, F the factor
 * of run time that halves the error (4 for a mean of the run alone; err NaN: "half the errors
 * need ..." for a line of several means). */
void obs_cost_text(const mpc_obs_cost *cost, double err, double factor, char *buf, size_t len);
/* The cost text of one mean, with its tau_int and independent samples, or, for a mean too short
 * for an error bar, that instead (stats.h). */
void obs_error_text(const mpc_obs_stat *st, const mpc_obs_cost *cost, double factor, char *buf,
                    size_t len);
/* Rank 0: the summary, a line per observable that has a summary label: first the plain means,
 * each with its error and what half of it would cost, then the viscosities against the formula
 * and the eta_I estimators (the one to read first, each with its note). */
void obs_print_summary(const mpc_observables *o, FILE *out, const mpc_obs_cost *cost);

/* The kept series, for the checkpoints: returns the number of (observable, component) series and,
 * for index i < that number, its name (NAME, or NAME.k for component k) and series. */
int obs_kept_count(const mpc_observables *o);
mpc_series *obs_kept_series(mpc_observables *o, int i, char *name, size_t len);

/* Parses run.target_error ("none", or "name:error[, name:error]..."; name.k for component k).
 * Returns 0, or -1 with one line in err naming the bad entry. Local. */
int obs_targets_parse(mpc_observables *o, const char *spec, char *err, size_t len);
/* Rank 0: whether every target is met (each error below its target after at least
 * OBS_TARGET_MIN_SAMPLES kept samples); line gets "name +-err < target, ..." for the message. */
int obs_targets_met(const mpc_observables *o, char *line, size_t len);

/* The table as markdown, for `mpcves observables` and docs/observables.md. */
void obs_print_table(FILE *out);

#endif
