/* checkpoint.h — checkpoint files and their sections. Collective (parallel HDF5).
 *
 * A checkpoint is one HDF5 file written by every rank at once: written to PATH.tmp, closed, then
 * renamed over PATH, so that the last complete checkpoint survives a run killed while writing. Its
 * attributes name the format, the run id, the scene's fingerprint (the keys that must not change across a
 * restart), the step, the number of ranks and the random generator; header_crc32 is the CRC-32 of
 * the run id, step and ranks, so that a damaged step is refused like a damaged dataset. The state itself lives in
 * sections (HDF5 groups), each written and read by the module that owns the state (state.c: the
 * solvent, the membrane and the random streams; sample.c: the window accumulators and the kept
 * series; fields: the flow-field window); this module knows files and sections, not their fields.
 *
 * A dataset is one of three layouts: CONCAT (each rank's items, concatenated in rank order: the
 * solvent particles), ROWS (one row of fixed length per rank: accumulators, random states) and
 * ROOT (rank 0's items). Every dataset NAME has a companion NAME_crc32: the CRC-32 (zlib's) of each
 * writer rank's block (CONCAT, ROWS) or of the whole (ROOT). Reading refuses, with one line on every
 * rank, a dataset that is missing, has another shape than the scene needs, or fails its checksum;
 * what the values mean (inside the box, finite, ...) the owners check (state.c).
 */
#ifndef MPC_CHECKPOINT_H
#define MPC_CHECKPOINT_H

#include <stddef.h>

#include "comm.h"
#include "scene.h"

typedef enum { CKPT_DOUBLE, CKPT_LLONG, CKPT_UCHAR } mpc_ckpt_type;

typedef struct mpc_ckpt mpc_ckpt;

/* Creates PATH.tmp for writing at step, of a run that was to reach step goal (its attribute
 * steps: above step, a run stopped before its end, kept for --restart). Stops every rank with a
 * message if it cannot. */
mpc_ckpt *ckpt_create(const mpc_comm *c, const char *path, const mpc_scene *sc, long step, long goal,
                      const char *generator, const char *run_id);
/* Closes the file and renames PATH.tmp over PATH; returns 0. If an HDF5 write failed on any rank
 * (h5io_failed), renames nothing and returns -1: the caller closes its files and calls
 * ckpt_fault_exit, which removes the .tmp. */
int ckpt_commit(mpc_ckpt **ck);
/* Collective: after an HDF5 write failed on some rank (h5io_failed), removes a checkpoint .tmp
 * being written, prints one line from the lowest failing rank ("no space left on DIR writing FILE;
 * the last complete checkpoint is CKPT at step N", or "cannot write FILE (...)") and exits every
 * rank with status 1, after cleanup (if not NULL; the caller's locks, say). */
void ckpt_fault_exit(const mpc_comm *c, void (*cleanup)(void)) __attribute__((noreturn));
/* Opens PATH for a restart and checks format, fingerprint and step against sc and generator. */
mpc_ckpt *ckpt_open(const mpc_comm *c, const char *path, const mpc_scene *sc, const char *generator);
void ckpt_close(mpc_ckpt **ck);

/* The attributes of an opened checkpoint. */
long ckpt_step(const mpc_ckpt *ck);
int ckpt_ranks(const mpc_ckpt *ck);
/* Whether it was written on this many ranks (then the run continues bitwise). */
int ckpt_same_ranks(const mpc_ckpt *ck);
const char *ckpt_path(const mpc_ckpt *ck);
/* The id of the run that wrote it (16 hex digits; the output carries the same). */
const char *ckpt_run_id(const mpc_ckpt *ck);

/* Sections: subsequent datasets go into group `name` (created or opened). */
void ckpt_section(mpc_ckpt *ck, const char *name);

/* Writing. n: this rank's items (CONCAT), the row length (ROWS, same on every rank), rank 0's
 * items (ROOT; only rank 0's n and data are used). */
void ckpt_put_concat(mpc_ckpt *ck, const char *name, mpc_ckpt_type t, size_t n, const void *data);
void ckpt_put_rows(mpc_ckpt *ck, const char *name, mpc_ckpt_type t, size_t n, const void *data);
void ckpt_put_root(mpc_ckpt *ck, const char *name, mpc_ckpt_type t, size_t n, const void *data);

/* Reading, on the ranks it was written on or on others. */
/* The items every writer rank held of a CONCAT dataset (array of ckpt_ranks() counts). */
void ckpt_concat_counts(mpc_ckpt *ck, const char *name, long long *counts);
/* Items [start, start + n) of a CONCAT or ROOT dataset into data (n may be 0). */
void ckpt_get_range(mpc_ckpt *ck, const char *name, mpc_ckpt_type t, size_t start, size_t n,
                    void *data);
/* Row `row` (of length n) of a ROWS dataset into data; data NULL: this rank reads nothing. */
void ckpt_get_row(mpc_ckpt *ck, const char *name, mpc_ckpt_type t, int row, size_t n, void *data);
/* Whether the section holds dataset name (the same answer on every rank). */
int ckpt_has(mpc_ckpt *ck, const char *name);
/* Length of a ROOT dataset (the same on every rank). */
size_t ckpt_root_length(mpc_ckpt *ck, const char *name);
/* Every rank reads a ROOT dataset of n items. */
void ckpt_get_root(mpc_ckpt *ck, const char *name, mpc_ckpt_type t, size_t n, void *data);
/* Stops every rank: this checkpoint cannot be used (what says why). */
void ckpt_refuse(const mpc_ckpt *ck, const char *what) __attribute__((noreturn));

#endif
