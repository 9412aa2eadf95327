/* setup.c — the initial state of a run and the load balance of its slabs.
 *
 * The solvent starts from the steady flow the scene will reach (Couette line plus Poiseuille
 * parabola), so that the measuring need not wait out a momentum-diffusion time, with
 * Maxwell-Boltzmann noise per species; no particle starts inside a bead's disk.
 */
#include <gsl/gsl_randist.h>
#include <math.h>

#include "sim_internal.h"

double setup_steady_flow(const mpc_scene *sc, double y)
{
    if (!sc->walls_enabled || sc->initial_flow == MPC_FLOW_REST)
        return 0.0;
    double ly = sc->cells_y;
    return sc->derived.wall_velocity * (2.0 * y / ly - 1.0) +
           sc->density * sc->body_force / (2.0 * sc->derived.eta_formula) * y * (ly - y);
}

/* Largest distance in columns a particle can move in one step, plus the grid-shift change. */
int setup_max_columns_per_step(const mpc_scene *sc)
{
    double umax = fabs(sc->derived.wall_velocity);
    if (sc->body_force != 0)
        umax += fabs(sc->body_force) * sc->density * sc->cells_y * sc->cells_y / (8 * sc->derived.eta_formula);
    double reach = sc->derived.dt * (MPC_FAST_SPEEDS * sqrt(sc->kT / scene_lightest_mass(sc)) + umax) +
                   0.5 * fabs(sc->body_force) * sc->derived.dt * sc->derived.dt;
    return (int)ceil(reach + 1.0);
}

/* The owner's serial work in columns of solvent work: N_p n_sub bead substeps, each costing
 * MPCVES_MEMBRANE_COST particle updates, and with the normal coupling K checks, each costing
 * MPCVES_CHECK_COST particle updates per bead (grid, streaming and search of the near particles,
 * whose number goes with the contour), against L_y n particle updates per column. CMake options,
 * measured on the paper's case (docs/speed.md): 23 ns per bead substep and 56 ns per bead and check
 * against 50 ns per particle update. With the normal coupling the other ranks collide most of
 * their cells while the owner works, so its whole serial work is to be balanced. */
double setup_owner_load(const mpc_scene *sc)
{
    if (!sc->has_vesicle)
        return 0;
    double checks = sc->coupling == MPC_COUPLING_NORMAL ? MPCVES_CHECK_COST * sc->derived.coupling_checks : 0;
    return (MPCVES_MEMBRANE_COST * sc->substeps + checks) * sc->beads / (sc->cells_y * sc->density);
}

void setup_total_momentum(const mpc_sim *s, double p[2])
{
    const mpc_solvent *sol = &s->sol;
    p[0] = p[1] = 0;
    if (s->sc.has_vesicle && s->rank == s->ves.owner) {
        const mpc_membrane *m = &s->ves.mem;
        for (int i = 0; i < m->n; i++) {
            p[0] += m->mass * m->vx[i];
            p[1] += m->mass * m->vy[i];
        }
    }
    for (size_t i = 0; i < sol->n; i++) {
        double m = sol->mass[sol->species[i]];
        p[0] += m * sol->vx[i];
        p[1] += m * sol->vy[i];
    }
}

void setup_fill_solvent(mpc_sim *s)
{
    const mpc_scene *sc = &s->sc;
    double area = (double)s->dom.ncols * sc->cells_y;
    size_t n = (size_t)llround(sc->density * area);
    solvent_init(&s->sol, n + n / 4);
    gsl_rng *r = s->rng.local;
    double sd = sqrt(sc->kT);
    if (sc->has_vesicle)
        s->sol.mass[1] = sc->viscosity_contrast;
    for (size_t i = 0; i < n; i++) {
        double x = s->dom.col0 + s->dom.ncols * gsl_rng_uniform(r);
        double y = sc->cells_y * gsl_rng_uniform(r);
        int species = 0;
        if (sc->has_vesicle) {
            if (vesicle_overlaps(&s->ves, x, y))
                continue; /* no particle starts inside a bead's disk */
            species = vesicle_inside(&s->ves, x, y);
        }
        double sdv = sd / sqrt(s->sol.mass[species]);
        double vx = setup_steady_flow(sc, y) + gsl_ran_gaussian_ziggurat(r, sdv);
        double vy = gsl_ran_gaussian_ziggurat(r, sdv);
        solvent_append(&s->sol, x, y, vx, vy, species);
    }
}
