/* scene.h — the scene file: keys, parsing, validation and derived parameters.
 *
 * Every key is described once, in the table in scene.c (section, name, type, default, allowed
 * range, unit, meaning). Parsing, validation, the `mpcves keys` listing, and the parameters/ group of
 * the output are all driven by that table, so they cannot disagree. This module does no MPI: the
 * driver reads the file on rank 0, broadcasts the text, and every rank parses the same text, so that
 * every rank reaches the same verdict.
 *
 * Units: lengths in cells (a), masses in solvent-particle masses (m_out), energies in the unit in
 * which solvent.kT is given (kT = 1 by default), times in a*sqrt(m_out/energy unit).
 */
#ifndef MPC_SCENE_H
#define MPC_SCENE_H

#include <stddef.h>
#include <stdio.h>

typedef enum { MPC_AT_PLUS_A = 0, MPC_AT_MINUS_A = 1, MPC_SRD = 2 } mpc_collision_rule;
typedef enum { MPC_FLOW_STEADY = 0, MPC_FLOW_REST = 1 } mpc_initial_flow;

/* Values derived from the keys, computed once by scene_parse (scene.c derive()); the banner,
 * parameters/derived and the summary print from them. */
typedef struct {
    double dt;            /* the collision step: solvent.dt, or in a vesicle scene with solvent.mach
                             the one that Mach number gives */
    double wall_velocity; /* walls.velocity, or in a vesicle scene the one gamma_dot* gives */
    int coupling_checks;  /* vesicle.coupling_checks, at most substeps unless given */
    int skip_collision;   /* vesicle.skip_collision, true for the paper's coupling unless given */
    double gamma_dot;   /* 2 v_wall / L_y, 0 without walls */
    double eta_formula; /* the collision rule's formula viscosity at dt */
    double momentum_diffusion_time; /* L_y^2 rho / eta_formula: the flow's start-up time */
    double mach;        /* v_wall / sqrt(2 kT / m_out) */
    /* with a vesicle: */
    double kappa;       /* bending rigidity, bending * kT * R0 */
    double eta_out;     /* outer viscosity used for gamma_dot and eta_I */
    int eta_out_from_formula;
    const char *bulk_slope_source; /* "key", "reference" or NULL: vesicle.bulk_slope's default, 1 */
    double tau_c, reynolds, peclet, phi; /* tau_c = eta_out R0^3/kappa; phi = S0/(L_x L_y) */
    /* eta_out gamma_dot / (n kT) = gamma_dot* kappa / (R0^3 n kT): the viscous stress over the
     * pressure, about the fraction by which the flow compresses the solvent near the vesicle */
    double stress_ratio;
    double r0, rv, s0, l0; /* bond length L0/N_p, disk radius r_v, area S0, contour L0 */
    double omega_max, omega_dtp; /* fastest membrane mode and omega * dt_p */
    double x0, y0;               /* the initial centre (vesicle.x0, y0 or their auto values) */
    const char *omega_mode;
} mpc_derived;

/* The keys as given, or their defaults, and what is derived from them. The run uses derived.dt,
 * derived.wall_velocity, derived.coupling_checks and derived.skip_collision, which a vesicle scene
 * derives from other keys (solvent.mach, vesicle.reduced_shear_rate, substeps, coupling);
 * scene_value (the output's parameters/, the checkpoint's fingerprint) reports those for the four
 * keys. */
typedef struct {
    /* [box] */
    int cells_x, cells_y;
    /* [solvent] */
    double density, dt, kT, body_force;
    int collision;    /* mpc_collision_rule */
    double srd_angle; /* SRD rotation angle, degrees */
    int srd_thermostat; /* SRD: cell-level Maxwell-Boltzmann scaling (bool) */
    int grid_shift;   /* bool */
    int initial_flow; /* mpc_initial_flow */
    double mach_target; /* target Mach number: derives dt (vesicle scenes); NaN = use dt */
    /* [walls] */
    int walls_enabled;
    double wall_velocity;
    /* [run] */
    long steps, sample_every, profile_every;
    long seed;
    double discard, progress_interval;
    char output[512];
    char checkpoint[512]; /* "auto": OUTPUT with .h5 -> .ckpt.h5; "none": never */
    long checkpoint_every; /* steps; 0: only at the end and when stopped */
    double max_hours;      /* wall-clock limit of this job; 0: none */
    char target_error[512]; /* "name:error, ..." or "none" (observables.c parses it) */
    long min_steps;        /* target_error is not checked before this step */
    long fields_every;     /* steps between flow-field slices; 0: no fields file */

    /* [vesicle]: present only if the scene has a [vesicle] section */
    int has_vesicle;
    double reduced_area, radius, viscosity_contrast, bending, reduced_shear_rate, bead_mass;
    double bond_stiffness, area_stiffness, x0, y0, eta_out_given; /* as given, NaN = auto */
    double disk_radius; /* r_v / r0 */
    double strip_margin, strip_ramp; /* the stress strip's (stressstrip.h), cells */
    int strip_region;               /* mpc_strip_region: the strip, a box, the contour */
    double bulk_slope; /* the pure channel's bulk shear rate over the nominal one: the box's ramps */
    double eta_out_error; /* error bar of a scene-given eta_out (or of the reference file's) */
    char eta_out_file[512]; /* the reference file vesicle.eta_out names, "" for auto or a number */
    int beads, substeps, modes, accept_limits, skip_collision;
    int coupling; /* mpc_coupling (couple.h): 0 paper, 1 normal */
    int coupling_checks; /* K: overlap checks per collision step (normal coupling) */

    mpc_derived derived;
    char path[512]; /* file the scene came from, for messages */
} mpc_scene;

#define MPC_SCENE_ERRLEN 1024

/* Parses scene text (the file's contents; path only names it in messages), then applies each
 * override "section.key=value" in order, validates every value and derives the rest.
 * Returns 0 on success; otherwise writes one line into err and returns -1. */
int scene_parse(const char *path, const char *text, int noverrides, char *const *overrides,
                mpc_scene *scene, char *err, size_t errlen);
/* The same for a text of len bytes that may hold NUL bytes (refused with their line): the driver
 * should call this one with the file's length, so that a NUL is named instead of cutting the file. */
int scene_parse_text(const char *path, const char *text, size_t len, int noverrides,
                     char *const *overrides, mpc_scene *scene, char *err, size_t errlen);

/* The range of vesicle.bulk_slope, and of a reference file's bulk_slope. */
#define MPC_BULK_SLOPE_MIN 0.5
#define MPC_BULK_SLOPE_MAX 1.5

/* A measured outer viscosity and its error bar, as read from a reference file, and its bulk slope
 * (the bulk shear rate over the nominal one, in the range above; NaN where the file lacks it). */
typedef struct {
    double eta, err, bulk_slope;
} mpc_eta_reference;
/* When vesicle.eta_out names a file (scene->eta_out_file), scene_parse cannot read it (no I/O
 * here): eta_out and what follows from it (gamma_dot, v_wall, tau_c, Re, Ma) are then the
 * formula's. The driver reads the file (reference.c reference_apply) and parses again with its
 * values through this function; ref = NULL is scene_parse_text. */
int scene_parse_reference(const char *path, const char *text, size_t len, int noverrides,
                          char *const *overrides, const mpc_eta_reference *ref, mpc_scene *scene,
                          char *err, size_t errlen);

/* Bounds the validation applies (scene.c check_limits), whatever the number of ranks:
 *  - mean free path dt sqrt(kT/m) >= MPC_MIN_MEAN_FREE_PATH cells for every species: below it a
 *    particle needs more than 10^4 steps to cross a cell, the collisional viscosity ~ 1/dt grows
 *    without bound (dt = 1e-300 gave eta = 3e299: the Schmidt number ~ 1/lambda^2) and a run spans
 *    no diffusion time in any affordable number of steps; the smallest shipped scene
 *    (paper_S0.80_k164.5, dt = 0.0018) has 1.8e-3, an 18x margin;
 *  - mean free path <= the box (Knudsen number <= 1): beyond it particles cross the channel between
 *    collisions (free-molecular flow, no viscosity), and the streaming kernel's absurd-velocity
 *    guard (MPC_STREAM_MAX_CROSSINGS box lengths per step) is then ~1000 sigma away;
 *  - v_wall dt <= MPC_MAX_WALL_STEP cell: a bounce turns v into 2 v_wall - v, so the wall alone
 *    moves a particle up to 2 v_wall dt along x per step; more than a cell per step and the wall
 *    cells' no-slip layer (one cell thick) and the grid shift no longer see the wall's motion
 *    resolved; the same bound for the body force on g dt^2 and on the Poiseuille centre velocity
 *    g n L_y^2/(8 eta) times dt;
 *  - a vesicle's bead spacing r0 = 2 pi R0/N_p <= MPC_MAX_BEAD_SPACING cells and N_p >=
 *    MPC_MIN_BEADS (see derive_vesicle);
 *  - cells_x (cells_y + 2) <= INT_MAX and density cells_x cells_y <= MPC_MAX_PARTICLES (int
 *    indices and MPI counts);
 *  - the memory (memory.h, checked by the driver before it allocates). */
#define MPC_MIN_MEAN_FREE_PATH 1e-4
/* The paper's Mach limit v_wall / sqrt(2 kT / m_out) of a vesicle scene (accept_limits lifts it);
 * `mpcves reference` shears at it. */
#define MPC_MAX_MACH 0.25
/* above this eta_out gamma_dot / (n kT) the summary says that the flow compresses the solvent
 * enough to move eta_I (strip) off the wall stress: 0.02 at 0.011 (from the solvent's density), 0.13
 * at 0.11 and about 0.6 at 0.28 (measured; docs/stresslet.md); no ratio between 0.011 and 0.11 was run */
#define MPC_COMPRESSION_NOTE 0.05
#define MPC_MAX_WALL_STEP 1.0
#define MPC_MAX_BEAD_SPACING 0.5
#define MPC_MIN_BEADS 32
/* The kind of a key's value: SCENE_REAL_AUTO is a real or "auto" (the value the program derives,
 * in mpc_scene.derived), SCENE_REAL_FILE the same or the path of a file holding the value
 * (vesicle.eta_out: a reference of `mpcves reference`), SCENE_ENUM one word of a fixed list. */
typedef enum {
    SCENE_INT,
    SCENE_LONG,
    SCENE_REAL,
    SCENE_REAL_AUTO,
    SCENE_BOOL,
    SCENE_STRING,
    SCENE_ENUM,
    SCENE_REAL_FILE
} scene_kind;
/* Calls fn once for every key with its kind and effective value as text (defaults included;
 * "auto" for a SCENE_REAL_AUTO key left to the program, "true"/"false" for a SCENE_BOOL). */
typedef void (*scene_visit_fn)(void *user, const char *section, const char *key, scene_kind kind,
                               const char *value, const char *unit, const char *meaning);
void scene_visit(const mpc_scene *scene, scene_visit_fn fn, void *user);

/* Calls fn once for every derived value the scene has (the vesicle's only in vesicle scenes, and
 * the effective dt and v_wall there), as parameters/derived of the output names them; integer
 * marks a count or flag (is_bool: a flag). */
typedef void (*scene_derived_fn)(void *user, const char *name, double value, int integer,
                                 int is_bool);
void scene_visit_derived(const mpc_scene *scene, scene_derived_fn fn, void *user);

/* The effective value of key number k as text. */
void scene_value(const mpc_scene *scene, int k, char *buf, size_t len);
/* The number k of key section.name, or -1. */
int scene_key_index(const char *section, const char *name);

/* "section.key=value" lines of every key that must not change across a restart (all but run.steps,
 * run.output, the checkpoint keys, run.max_hours, run.progress_interval, run.target_error and
 * run.min_steps). Returns -1 if buf is
 * too short. */
int scene_fingerprint(const mpc_scene *scene, char *buf, size_t len);

/* The formula viscosity of the scene's collision rule at time step dt for particles of mass m. */
double scene_formula_viscosity(const mpc_scene *sc, double dt, double m);
/* The lighter solvent species' mass, so the faster one: the inner fluid's (lambda) when lambda < 1
 * in a vesicle scene, else the outer's (1). */
double scene_lightest_mass(const mpc_scene *sc);
/* Thermal speeds sqrt(kT/m) that a particle's speed is taken not to exceed in a step's reach. */
#define MPC_FAST_SPEEDS 6.0

/* The scene file's syntax, for the other INI readers (sweep files): a line with its inline
 * comment ('#' or ';' after whitespace, not inside quotes that open after a blank, an '=' or at the
 * start) and surrounding blanks removed, in place; a value without the one pair of quotes around
 * it ("..." or '...'), in place: 0, or -1 when it opens a quote that it does not close; a number as
 * a scene value reads it (integer: also in exponent form when integral). 0 on success. */
void scene_strip_line(char *s);
int scene_unquote(char *v);
int scene_parse_number(const char *s, int integer, double *out);

/* Prints the key table (markdown) for the README and `mpcves keys`. */
void scene_print_keys(FILE *out);

#endif
