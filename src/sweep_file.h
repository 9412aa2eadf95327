/* sweep_file.h — the sweep file (`mpcves sweep`; docs/sweeps.md): its strict INI parser and what
 * it holds, for sweep.c. Local (one process), no MPI.
 *
 * Read in the manner of the scene parser (scene.c): lines end in LF, CRLF or CR; '#' or ';' at the
 * start or after whitespace starts a comment; every bad line is refused with FILE:LINE and the
 * fix. [sweep] holds the run settings of every point, [vary] the axes: `key = v1, v2, ...` for one
 * scene key, or `key1 key2 = a1 a2, b1 b2, ...` for keys that change together (one axis).
 */
#ifndef MPC_SWEEP_FILE_H
#define MPC_SWEEP_FILE_H

#include <stddef.h>

#define SWEEP_MAX_AXES 32
#define SWEEP_MAX_LINKED 8
#define SWEEP_MAX_POINTS 100000
#define SWEEP_PATH 4096

typedef struct {
    int nkeys, nvalues, line;
    char *key[SWEEP_MAX_LINKED];
    char **value; /* nvalues rows of nkeys */
} sweep_axis;

enum { SK_BASE, SK_RANKS, SK_TIME, SK_TARGET, SK_MIN_STEPS, SK_REPLICAS, SK_REFERENCE, SK_CKPT,
       SK_REF_ERROR, SK_LAUNCHER, SK_COUNT };
extern const char *const SWEEP_KEYS[SK_COUNT]; /* their names in the file */

typedef struct {
    const char *path;
    char base[SWEEP_PATH];
    int ranks, replicas, reference;
    double time_limit;     /* hours per job; 0: no limit */
    double reference_error; /* relative target of the reference runs; 0: mpcves reference's own */
    char target_error[512];
    char launcher[512];    /* the SLURM scripts' command that starts the ranks */
    long min_steps, checkpoint_every;
    int line[SK_COUNT];    /* line that gave each [sweep] key, 0: default */
    int naxes;
    sweep_axis axis[SWEEP_MAX_AXES];
    char *err;
    size_t errlen;
    int failed;
} sweep_spec;

/* Keeps the first failure: sp->failed set, its line in sp->err. */
void sweep_fail(sweep_spec *sp, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Parses text (len bytes, changed in place) into sp, whose path, err and errlen are set and whose
 * defaults are filled in; the first bad line fails sp. */
void sweep_parse(sweep_spec *sp, char *text, size_t len);

/* Frees what sweep_parse allocated (the axes). */
void sweep_spec_free(sweep_spec *sp);

#endif
