/* h5md.h — the run's output file in the H5MD 1.1 layout. Called on rank 0 only (serial HDF5 driver);
 * every function is local, not collective.
 *
 *   h5md/            version = [1, 1]; author/name; creator/name, creator/version;
 *                    modules/units (version [1, 0], system "mpcves")
 *   parameters/      one group per scene section, one attribute per key (effective values,
 *                    defaults included; one HDF5 type per key, see write_key in h5md.c);
 *                    derived/ (gamma_dot, eta_formula, mach, ranks, ...);
 *                    scene: the raw scene text; overrides: the --set arguments
 *   observables/X/   step [T] (int64), time [T] (unit), value [T] or [T][width] (unit,
 *                    description), extendible
 *   particles/membrane/  box, position/{step,time,value [T][N_p][2]}; connectivity/membrane [N_p][2]
 *                    (particles_group: an object reference to particles/membrane)
 *
 * Datasets are chunked and grow by one row per sample, so an interrupted run keeps what it wrote up
 * to its last flush.
 */
#ifndef MPC_H5MD_H
#define MPC_H5MD_H

#include <hdf5.h>

#include "scene.h"

#define H5MD_MAX_SERIES 32

typedef struct {
    hid_t step, time, value;
    hsize_t rows;
} h5md_series;

typedef struct {
    hid_t file, observables, parameters;
    int append;          /* reopened for a restart: series are opened, not created */
    hsize_t append_rows; /* ... and cut back to this many samples */
    int nseries;
    h5md_series series[H5MD_MAX_SERIES];
} mpc_h5md;

/* The units module's system: the simulation's own units, a (the cell size), m_out (the solvent
 * particle's mass) and tau = a sqrt(m_out / E), E the energy unit solvent.kT is given in; a unit
 * string is a product of those symbols with signed integer powers ("m_out tau-2"). */
#define H5MD_UNIT_SYSTEM "mpcves"
#define H5MD_UNIT_TIME "tau"

/* The h5md group of file: version [1, 1], author, creator and modules/units (version [1, 0],
 * system). Collective when file is parallel. */
void h5md_header(hid_t file);
/* Creates (truncates) path and writes h5md/ and parameters/. Returns 0, or -1 if the file cannot be
 * created. */
int h5md_create(mpc_h5md *h, const char *path, const mpc_scene *sc, const char *scene_text,
                int noverrides, char *const *overrides);
/* Reopens an existing output for a restart at sample `rows`: the series calls below then open the
 * existing datasets and cut them back to `rows` samples (a run killed after its last checkpoint may
 * have written more); parameters/<section> is updated to this leg's keys (run.steps may have grown;
 * the physics keys cannot differ). Returns -1 if the file cannot be opened for writing. */
int h5md_open_append(mpc_h5md *h, const char *path, long rows, const mpc_scene *sc);
/* A real, an integer or (boolean set) a boolean attribute under parameters/derived. */
void h5md_derived(mpc_h5md *h, const char *name, double value);
void h5md_derived_int(mpc_h5md *h, const char *name, long long value, int boolean);
/* Declares observables/name; width 0 for a scalar per sample. unit in the units module's syntax
 * (NULL or "" for a pure number: no unit attribute), description (may be NULL) what the columns
 * are; integer: the value dataset holds int64 (the appended doubles are converted). Returns the
 * series handle. */
int h5md_series_create(mpc_h5md *h, const char *name, int width, const char *unit,
                       const char *description, int integer);
/* particles/<group>: box (2D, boundary [periodic, none], edges) and position [T][n][2]; bonds i-1 -> i
 * of a ring in connectivity/<group>. Returns the series handle of the positions. */
int h5md_ring_create(mpc_h5md *h, const char *group, int n, double lx, double ly);
void h5md_series_append(mpc_h5md *h, int id, long step, double time, const double *value);
void h5md_flush(mpc_h5md *h);
void h5md_close(mpc_h5md *h);

#endif
