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

typedef enum { MPC_AT_PLUS_A = 0, MPC_AT_MINUS_A = 1 } mpc_collision_rule;
typedef enum { MPC_FLOW_STEADY = 0, MPC_FLOW_REST = 1 } mpc_initial_flow;

typedef struct {
    /* [box] */
    int cells_x, cells_y;
    /* [solvent] */
    double density, dt, kT, body_force;
    int collision;    /* mpc_collision_rule */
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
    long fields_every;     /* steps between flow-field slices; 0: no fields file */

    /* [vesicle]: present only if the scene has a [vesicle] section */
    int has_vesicle;
    double reduced_area, radius, viscosity_contrast, bending, reduced_shear_rate, bead_mass;
    double bond_stiffness, area_stiffness, x0, y0, eta_out_given; /* NaN = auto */
    double disk_factor; /* r_v / r0 */
    double eta_out_error; /* error bar of a scene-given eta_out */
    int beads, substeps, modes, accept_limits, skip_collision;
    int coupling; /* mpc_coupling (couple.h): 0 paper, 1 normal */

    /* Derived with a vesicle (see scene.c derive()): */
    double kappa;       /* bending rigidity, bending * kT * R0 */
    double eta_out;     /* outer viscosity used for gamma_dot and eta_I */
    int eta_out_from_formula;
    double tau_c, reynolds, peclet, phi; /* tau_c = eta_out R0^3/kappa; phi = S0/(L_x L_y) */
    double r0, disk_radius, s0, l0;
    double omega_max, omega_dtp; /* fastest membrane mode and omega * dt_p */
    const char *omega_mode;

    /* Derived (scene_derive): */
    double gamma_dot;   /* 2 v_wall / L_y, 0 without walls */
    double eta_formula; /* paper eq. (3) */
    double mach;        /* v_wall / sqrt(2 kT / m_out) */

    char path[512]; /* file the scene came from, for messages */
} mpc_scene;

#define MPC_SCENE_ERRLEN 1024

/* Parses scene text (the file's contents; path only names it in messages), then applies each
 * override "section.key=value" in order, validates every value and derives the rest.
 * Returns 0 on success; otherwise writes one line into err and returns -1. */
int scene_parse(const char *path, const char *text, int noverrides, char *const *overrides,
                mpc_scene *scene, char *err, size_t errlen);

/* Calls fn once for every key with its effective value as text (defaults included). */
typedef void (*scene_visit_fn)(void *user, const char *section, const char *key, const char *value,
                               const char *unit, const char *meaning);
void scene_visit(const mpc_scene *scene, scene_visit_fn fn, void *user);

/* The effective value of key number k as text. */
void scene_value(const mpc_scene *scene, int k, char *buf, size_t len);

/* "section.key=value" lines of every key that must not change across a restart (all but run.steps,
 * run.output, the checkpoint keys, run.max_hours and run.progress_interval). Returns -1 if buf is
 * too short. */
int scene_fingerprint(const mpc_scene *scene, char *buf, size_t len);

/* Prints the key table (markdown) for the README and `mpcves keys`. */
void scene_print_keys(FILE *out);

#endif
