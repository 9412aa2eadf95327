/* reference.h — the measured outer viscosity eta_out (docs/reference.md).
 *
 *   mpcves reference SCENE.ini [--set section.key=value]... [-o REF.h5] [--target-error E]
 *                    [--wall-velocity V] [--max-steps N] [--quiet]
 * runs the scene's solvent alone (its n, kT, dt, channel and collision rule; no vesicle, walls on)
 * at the fastest wall speed the limits allow until the wall-stress viscosity reaches the relative
 * error E (REFERENCE_DEFAULT_TARGET), and writes REF.h5: eta_out, eta_out_error and the solvent keys it belongs to.
 * `vesicle.eta_out = REF.h5` then takes it (reference_apply).
 */
#ifndef MPC_REFERENCE_H
#define MPC_REFERENCE_H

#include "comm.h"
#include "scene.h"

/* The relative error of eta_out that `mpcves reference` aims at without --target-error. */
#define REFERENCE_DEFAULT_TARGET 0.003

/* Collective: every rank gets the text of the file at path (NUL-terminated; its length, NULs
 * included, in *length), or every rank stops. */
typedef char *(*reference_read_fn)(const mpc_comm *comm, const char *path, size_t *length);

/* Collective: the `reference` command (argv[1] == "reference"); read reads the scene file.
 * Returns the exit status: 0, or 3 when --max-steps stopped it above the target error (REF.h5 is
 * written all the same, with the error reached). */
int reference_command(const mpc_comm *comm, int argc, char **argv, reference_read_fn read);

/* Collective. sc was parsed from text (path, overrides) and its vesicle.eta_out names a reference
 * file: rank 0 reads it, every rank refuses with one line a file whose solvent keys differ from
 * the scene's effective ones (naming the key and both values), then sc is parsed again with the
 * file's eta_out and error, so that gamma_dot, v_wall, tau_c ... follow from them. */
void reference_apply(const mpc_comm *comm, const char *path, const char *text, int noverrides,
                     char *const *overrides, mpc_scene *sc);
/* The same, returning -1 with the line in why instead of stopping (the ensemble's points). */
int reference_resolve(const mpc_comm *comm, const char *path, const char *text, int noverrides,
                      char *const *overrides, mpc_scene *sc, char *why, size_t len);

#endif
