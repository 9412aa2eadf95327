/* collide.h — the collision rules, per cell and over a rank's cells.
 *
 * collide_cell applies, to the n particles of one cell given as contiguous arrays, one of
 *   AT+a  v_i' = u + v_i^R - (sum_j m_j v_j^R)/M + (dL/I) z x r_ic
 *   AT-a  the same without the last term
 *   SRD   v_i' = u + R(+-alpha) (v_i - u)
 * with u the centre-of-mass velocity, v^R ~ N(0, kT/m_i) per component, r_ic the position from the
 * cell's centre of mass, I = sum m |r_jc|^2, dL = sum m r_jc x (v_j - v_j^R), and R(+-alpha) the
 * rotation by alpha with a random sign per cell. All conserve the cell's momentum; AT+a also its
 * angular momentum; SRD conserves its kinetic energy exactly but not its angular momentum, and has no
 * thermostat of its own: viscous heating then raises the temperature of a sheared fluid (the wall
 * particles cool only the wall cells). The optional SRD thermostat is the cell-level Maxwell-Boltzmann
 * scaling of Huang, Varghese, Gompper and Winkler, PRE 81, 056711 (2010): after the rotation the
 * relative velocities of a cell of N particles are scaled so that their kinetic energy is a fresh draw
 * of Gamma(shape (N - 1) d/2, scale kT), d = 2. Cells with fewer than two particles are left
 * unchanged (for one particle AT+a has I = 0, AT-a and SRD give v' = v anyway).
 *
 * collide_solvent runs it over every cell of a rank, on the solvent as binned (in cell order, see
 * cells.h). The cells cut by a wall are copied to scratch arrays with the virtual wall particles
 * added (Poisson number at density n on the wall side, Maxwell-Boltzmann around the wall velocity,
 * drawn afresh and then discarded); the momentum the real particles of those cells gained is the
 * collision part of the wall stress.
 */
#ifndef MPC_COLLIDE_H
#define MPC_COLLIDE_H

#include <gsl/gsl_rng.h>

#include "cells.h"
#include "scene.h"
#include "stressstrip.h"
#include "solvent.h"
#include "stream.h"

typedef struct {
    int angular;        /* 1: AT+a, 0: AT-a (ignored for SRD) */
    int srd;            /* 1: SRD instead of an AT rule */
    int srd_thermostat; /* SRD: cell-level Maxwell-Boltzmann scaling */
    double srd_cos, srd_sin; /* SRD: cos and sin of the rotation angle */
    double kT;
    double density;     /* n, for the virtual wall particles */
} mpc_collision;

/* The rule of a scene. */
mpc_collision collide_rule(const mpc_scene *sc);

/* Per-species constants of a collision: mass and thermal speed sqrt(kT/m), so that the per-particle
 * loops need no square root or division. Index COLLIDE_VIRTUAL is the virtual wall particles (m_out). */
#define COLLIDE_VIRTUAL MPC_MAX_SPECIES
typedef struct {
    double mass[MPC_MAX_SPECIES + 1], sd[MPC_MAX_SPECIES + 1];
} collide_species;

/* Species table from the MPC_MAX_SPECIES masses of the solvent (e.g. mpc_solvent.mass). */
void collide_species_init(collide_species *t, const double *mass, double kT);

/* Thermal kinetic energy sum m |v - u_cell|^2 over bulk (uncut) cells and its degrees of freedom
 * 2 (N_c - 1), for the temperature estimate. */
typedef struct {
    double thermal_energy, dof;
} mpc_temperature_sums;

/* Scratch buffers, kept between calls: a cell's offsets and, for the cut cells, its particles and
 * draws with the virtual ones added (capacity); the pass's Gaussian pairs (draw_capacity). */
typedef struct {
    size_t capacity, draw_capacity;
    double *rx, *ry, *vx, *vy, *gx, *gy, *lever;
    unsigned char *sp;
    double *draw_x, *draw_y;
} mpc_cell_scratch;

void cell_scratch_destroy(mpc_cell_scratch *w);

/* Collides one cell in place. sp: species of each particle, indexing t. gx, gy: n standard normal
 * draws each, the AT rules' random velocities in units of sqrt(kT/m) (SRD takes its sign from r
 * instead and reads neither). */
void collide_cell(int n, const double *rx, const double *ry, double *vx, double *vy,
                  const unsigned char *sp, const collide_species *t, const mpc_collision *rule,
                  gsl_rng *r, const double *gx, const double *gy);

/* The collision virial -sum_i m_i (ry_i - Y) (vx_i' - vx_i) (Y any height: the impulses sum to
 * zero) of collide_cell on these n >= 2 particles, averaged over the rule's random draws: given the
 * particles before the collision, <v_i'> is u + (L/I) z x r_ic for AT+a (L their angular momentum
 * about the centre of mass), u for AT-a, and u + <f> cos(alpha) (v_i - u) for SRD (<f> the mean
 * of its thermostat's scale factor, 1 without it). The stress strip reads it instead of the drawn
 * virial: the same mean, without the draws' noise. With lever (not NULL), -sum_i m_i lever_i
 * (vx_i' - vx_i) instead: the box's W_y(y_i) (stressstrip.h) for ry_i. */
double collide_mean_virial(int n, const double *rx, const double *ry, const double *vx,
                           const double *vy, const unsigned char *sp, const collide_species *t,
                           const mpc_collision *rule, const double *lever);

/* Collides every cell of c (binned from s). Adds the momentum given by the walls to *dp, when t is
 * not NULL the temperature sums to *t, and when strip is not NULL the collision virials of its cells
 * to strip_part[STRIP_COLLISION_ONE], [STRIP_COLLISION_BOTH] (stressstrip.h). */
void collide_solvent(mpc_solvent *s, const mpc_cells *c, const mpc_geometry *geo,
                     const mpc_collision *rule, gsl_rng *r, mpc_cell_scratch *w,
                     mpc_wall_momentum *dp, mpc_temperature_sums *t,
                     const mpc_stress_strip *strip, double *strip_part);

#endif
