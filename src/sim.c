/* sim.c — the driver of one run (see sim.h). Talks MPI for reductions of the observables; the
 * physics lives in the kernels it calls.
 *
 * Observables are accumulated locally every step (wall momentum) or every profile_every steps
 * (velocity profile, temperature), and reduced to rank 0 once per sample window, so that nothing
 * measured is thrown away and the per-step cost of observing is a few additions.
 */
#include "sim.h"

#include <gsl/gsl_randist.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"
#include "theory.h"
#include "vesicle.h"
#include "sim_internal.h"
#include "checkpoint.h"
#include "xdmf.h"
#include <signal.h>

/* Rows next to each wall left out of the profile fits: the no-slip layer is a cell or two thick. */
#define FIT_SKIP_ROWS 2


static void total_momentum(const mpc_sim *sim, double p[2])
{
    const mpc_solvent *s = &sim->sol;
    p[0] = p[1] = 0;
    if (sim->sc.has_vesicle && sim->rank == sim->ves.owner) {
        const mpc_membrane *m = &sim->ves.mem;
        for (int i = 0; i < m->n; i++) {
            p[0] += m->mass * m->vx[i];
            p[1] += m->mass * m->vy[i];
        }
    }
    for (size_t i = 0; i < s->n; i++) {
        double m = s->mass[s->species[i]];
        p[0] += m * s->vx[i];
        p[1] += m * s->vy[i];
    }
}

/* Largest distance in columns a particle can move in one step, plus the grid-shift change. */
static int max_columns_per_step(const mpc_scene *sc)
{
    double umax = fabs(sc->wall_velocity);
    if (sc->body_force != 0)
        umax += fabs(sc->body_force) * sc->density * sc->cells_y * sc->cells_y / (8 * sc->eta_formula);
    double reach = sc->dt * (6.0 * sqrt(sc->kT) + umax) + 0.5 * fabs(sc->body_force) * sc->dt * sc->dt;
    return (int)ceil(reach + 1.0);
}

/* The owner's membrane work in columns of solvent work: N_p n_sub bead substeps against
 * L_y n particle updates per column, a bead substep costing MEMBRANE_COST of a particle update
 * (measured on the paper's case: 21 ns against 59 ns). */
#ifndef MEMBRANE_COST
#define MEMBRANE_COST 0.36
#endif
static double owner_load(const mpc_scene *sc)
{
    if (!sc->has_vesicle)
        return 0;
    return MEMBRANE_COST * sc->beads * sc->substeps / (sc->cells_y * sc->density);
}

/* Steady flow the solvent starts from: Couette line plus Poiseuille parabola. */
static double steady_flow(const mpc_scene *sc, double y)
{
    if (!sc->walls_enabled || sc->initial_flow == MPC_FLOW_REST)
        return 0.0;
    double ly = sc->cells_y;
    return sc->wall_velocity * (2.0 * y / ly - 1.0) +
           sc->density * sc->body_force / (2.0 * sc->eta_formula) * y * (ly - y);
}

static void fill_solvent(mpc_sim *s)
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
        double vx = steady_flow(sc, y) + gsl_ran_gaussian_ziggurat(r, sdv);
        double vy = gsl_ran_gaussian_ziggurat(r, sdv);
        solvent_append(&s->sol, x, y, vx, vy, species);
    }
}

static void open_output(mpc_sim *s, const char *scene_text, int nover, char *const *over,
                        int append)
{
    const mpc_scene *sc = &s->sc;
    s->have_output = strcmp(sc->output, "none") != 0;
    if (!s->have_output)
        return;
    int failed = 0;
    char msg[1400];
    snprintf(msg, sizeof msg,
             append ? "%s: [run] output = %s cannot be reopened to continue; restart with the output "
                      "of the run that wrote the checkpoint (-o PATH)"
                    : "%s: [run] output = %s cannot be created; check that its directory exists and "
                      "is writable, or pass -o PATH",
             sc->path, sc->output);
    if (s->rank == 0)
        failed = append ? h5md_open_append(&s->out, sc->output, s->step / sc->sample_every, sc) != 0
                        : h5md_create(&s->out, sc->output, sc, scene_text, nover, over) != 0;
    MPI_Bcast(&failed, 1, MPI_INT, 0, s->comm);
    if (failed)
        mpc_fail_all(s->comm, "%s", msg);
    if (s->rank)
        return;
    h5md_derived(&s->out, "gamma_dot", sc->gamma_dot);
    h5md_derived(&s->out, "eta_formula", sc->eta_formula);
    h5md_derived(&s->out, "mach", sc->mach);
    h5md_derived(&s->out, "ranks", s->size);
    h5md_derived(&s->out, "particles", (double)s->n_start);
    h5md_derived(&s->out, "momentum_diffusion_time",
                 sc->density * sc->cells_y * sc->cells_y / sc->eta_formula);
    for (int k = 0; k < S_COUNT; k++)
        s->sid[k] = -1;
    if (sc->gamma_dot != 0)
        s->sid[S_VISCOSITY] = h5md_series_create(&s->out, "viscosity", 0, "m_out/time");
    if (sc->walls_enabled)
        s->sid[S_STRESS] = h5md_series_create(&s->out, "wall_stress", 2, "m_out/time^2 (bottom, top)");
    s->sid[S_TEMPERATURE] = h5md_series_create(&s->out, "temperature", 0, "energy");
    s->sid[S_PARTICLES] = h5md_series_create(&s->out, "particles", 0, "count");
    s->sid[S_MOMENTUM] = h5md_series_create(&s->out, "momentum", 2, "m_out a/time");
    s->sid[S_PROFILE] = h5md_series_create(&s->out, "velocity_profile", sc->cells_y, "a/time");
    if (sc->body_force != 0)
        s->sid[S_POISEUILLE] = h5md_series_create(&s->out, "poiseuille_viscosity", 0, "m_out/time");
    if (!sc->has_vesicle)
        return;
    h5md_derived(&s->out, "kappa", sc->kappa);
    h5md_derived(&s->out, "eta_out", sc->eta_out);
    h5md_derived(&s->out, "eta_out_from_formula", sc->eta_out_from_formula);
    h5md_derived(&s->out, "wall_velocity", sc->wall_velocity);
    h5md_derived(&s->out, "dt", sc->dt);
    h5md_derived(&s->out, "tau_c", sc->tau_c);
    h5md_derived(&s->out, "reynolds", sc->reynolds);
    h5md_derived(&s->out, "peclet", sc->peclet);
    h5md_derived(&s->out, "phi", sc->phi);
    h5md_derived(&s->out, "r0", sc->r0);
    h5md_derived(&s->out, "disk_radius", sc->disk_radius);
    h5md_derived(&s->out, "s0", sc->s0);
    h5md_derived(&s->out, "l0", sc->l0);
    h5md_derived(&s->out, "omega_dtp", sc->omega_dtp);
    s->sid[S_ETA_I] = h5md_series_create(&s->out, "eta_intrinsic", 0, "-");
    s->sid[S_INCLINATION] = h5md_series_create(&s->out, "inclination", 0, "rad");
    s->sid[S_GYRATION] = h5md_series_create(&s->out, "gyration_eigenvalues", 2, "a^2 (major, minor)");
    s->sid[S_ASPHERICITY] = h5md_series_create(&s->out, "asphericity", 0, "-");
    s->sid[S_COM] = h5md_series_create(&s->out, "center_of_mass", 2, "a (x unwrapped, y)");
    s->sid[S_AREA] = h5md_series_create(&s->out, "area", 0, "a^2");
    s->sid[S_LENGTH] = h5md_series_create(&s->out, "contour_length", 0, "a");
    s->sid[S_LEAKS] = h5md_series_create(&s->out, "leaks", 0, "count");
    s->sid[S_MEMBRANE_T] = h5md_series_create(&s->out, "membrane_temperature", 0, "energy");
    s->sid[S_BOND_VAR] = h5md_series_create(&s->out, "bond_variance", 0, "a^2");
    s->sid[S_MODES] = h5md_series_create(&s->out, "mode_spectrum", 2 * (s->nmodes + 1),
                                         "window mean a_n^2 (n = 0..nmax), then b_n^2");
    s->sid[S_POSITION] = h5md_ring_create(&s->out, "membrane", sc->beads, sc->cells_x, sc->cells_y);
}

static void print_banner(const mpc_sim *s)
{
    const mpc_scene *sc = &s->sc;
    double tmom = sc->density * sc->cells_y * sc->cells_y / sc->eta_formula;
    printf("mpcves %s: %s on %d rank%s, slabs of %d-%d columns\n", MPCVES_VERSION, sc->path, s->size,
           s->size > 1 ? "s" : "", sc->cells_x / s->size, (sc->cells_x + s->size - 1) / s->size);
    printf("  box %d x %d cells, n = %g, %lld particles, dt = %g, kT = %g, %s%s\n", sc->cells_x,
           sc->cells_y, sc->density, s->n_start, sc->dt, sc->kT,
           sc->collision == MPC_AT_PLUS_A ? "AT+a" : "AT-a", sc->grid_shift ? "" : ", no grid shift");
    if (sc->walls_enabled)
        printf("  walls: v_wall = %g, shear rate %.6g, Ma = %.4f; body force %g\n", sc->wall_velocity,
               sc->gamma_dot, sc->mach, sc->body_force);
    else
        printf("  no walls: y is periodic\n");
    printf("  eta (formula) = %.6g; momentum diffusion time L_y^2 rho/eta = %.4g = %.0f steps\n",
           sc->eta_formula, tmom, tmom / sc->dt);
    if (sc->has_vesicle) {
        printf("  vesicle: R0 = %g, S* = %g, N_p = %d, r0 = r_v = %.4g, lambda = %g (m_in), "
               "kappa = %.5g (kappa/(kT R0) = %g)\n",
               sc->radius, sc->reduced_area, sc->beads, sc->r0, sc->viscosity_contrast, sc->kappa,
               sc->bending);
        printf("  eta_out = %.5g (%s), gamma_dot* = %g -> gamma_dot = %.5g, v_wall = %.5g\n",
               sc->eta_out, sc->eta_out_from_formula ? "formula" : "scene", sc->reduced_shear_rate,
               sc->gamma_dot, sc->wall_velocity);
        printf("  Re = %.4f, Ma = %.4f, Pe = %.4g, tau_c = %.5g = %.0f steps, phi = %.4f\n",
               sc->reynolds, sc->mach, sc->peclet, sc->tau_c, sc->tau_c / sc->dt, sc->phi);
        printf("  membrane: dt_p = dt/%d, fastest mode %s omega = %.4g, omega dt_p = %.3f\n",
               sc->substeps, sc->omega_mode, sc->omega_max, sc->omega_dtp);
        printf("  run: %.4g tau_c\n", sc->steps * sc->dt / sc->tau_c);
    }
    printf("  %ld steps, sample every %ld, output %s\n", sc->steps, sc->sample_every, sc->output);
    fflush(stdout);
}

mpc_sim *sim_create(MPI_Comm comm, const mpc_scene *sc, const char *scene_text, int noverrides,
                    char *const *overrides, int verbose, const char *restart)
{
    mpc_sim *s = mpc_calloc(1, sizeof *s);
    s->sc = *sc;
    s->comm = comm;
    s->verbose = verbose;
    MPI_Comm_rank(comm, &s->rank);
    MPI_Comm_size(comm, &s->size);
    s->wall_start = MPI_Wtime();

    s->geo = (mpc_geometry){.lx = sc->cells_x, .ly = sc->cells_y, .walls = sc->walls_enabled,
                            .wall_speed = sc->wall_velocity, .body_force = sc->body_force};
    char err[MPC_SCENE_ERRLEN];
    if (domain_init(&s->dom, comm, sc->cells_x, max_columns_per_step(sc), owner_load(sc), err,
                    sizeof err))
        mpc_fail_all(comm, "%s: %s", sc->path, err);
    cells_init(&s->cells, &s->geo, s->dom.col0, s->dom.ncols);
    rng_init(&s->rng, (unsigned long)sc->seed, s->rank);
    s->rule = (mpc_collision){.angular = sc->collision == MPC_AT_PLUS_A, .kT = sc->kT,
                              .density = sc->density};
    if (sc->has_vesicle) {
        vesicle_init(&s->ves, sc, comm, s->rng.local, steady_flow);
        s->nmodes = sc->modes < sc->beads / 2 ? sc->modes : sc->beads / 2;
        size_t nm = (size_t)s->nmodes + 1;
        s->mode_a = mpc_calloc(nm, sizeof(double));
        s->mode_b = mpc_calloc(nm, sizeof(double));
        s->mode_window = mpc_calloc(2 * nm, sizeof(double));
        s->mode_series = mpc_calloc(nm, sizeof(mpc_series));
        s->mode_mean = mpc_calloc(nm, sizeof(double));
        s->mode_err = mpc_calloc(nm, sizeof(double));
        s->pos_buf = mpc_malloc(2 * (size_t)sc->beads * sizeof(double));
        if (s->rank == s->ves.owner)
            s->modes = modes_create(sc->beads, s->nmodes);
    }
    fill_solvent(s);

    long long nloc = (long long)s->sol.n;
    MPI_Allreduce(&nloc, &s->n_start, 1, MPI_LONG_LONG, MPI_SUM, comm);
    double p[2], mloc = 0;
    total_momentum(s, p);
    MPI_Allreduce(p, s->p_start, 2, MPI_DOUBLE, MPI_SUM, comm);
    for (size_t i = 0; i < s->sol.n; i++)
        mloc += s->sol.mass[s->sol.species[i]];
    /* the body force acts on the solvent only (and is refused with a vesicle) */
    MPI_Allreduce(&mloc, &s->total_mass, 1, MPI_DOUBLE, MPI_SUM, comm);

    int ly = sc->cells_y;
    s->prof_mass = mpc_calloc((size_t)ly, sizeof(double));
    s->prof_mom = mpc_calloc((size_t)ly, sizeof(double));
    s->reduce_len = 10 + 2 * ly;
    s->reduce_buf = mpc_calloc((size_t)s->reduce_len * 2, sizeof(double));
    s->profile_mean = mpc_calloc((size_t)ly, sizeof(double));

    s->have_fields = sc->fields_every > 0 && strcmp(sc->output, "none") != 0;
    if (s->have_fields) {
        fields_path(sc->output, s->fields_file, sizeof s->fields_file);
        if (!restart) /* a restart reopens it for appending, in checkpoint_read */
            fields_open(&s->fields, sc, &s->dom, s->fields_file, -1);
    }
    if (restart)
        checkpoint_read(s, restart);
    open_output(s, scene_text, noverrides, overrides, restart != NULL);
    if (verbose >= 2 && s->rank == 0)
        print_banner(s);
    return s;
}

static void accumulate_profile(mpc_sim *s)
{
    const mpc_solvent *sol = &s->sol;
    int ly = s->sc.cells_y;
    for (size_t i = 0; i < sol->n; i++) {
        int row = (int)sol->y[i];
        row = row < 0 ? 0 : row >= ly ? ly - 1 : row;
        double m = sol->mass[sol->species[i]];
        s->prof_mass[row] += m;
        s->prof_mom[row] += m * sol->vx[i];
    }
}

static void print_progress(mpc_sim *s, double now)
{
    const mpc_scene *sc = &s->sc;
    long done = s->step - s->start_step; /* this leg's steps: t0 is this leg's start */
    double elapsed = now - s->t0, rate = (double)s->n_start * done / elapsed;
    double eta_time = done ? elapsed / done * (sc->steps - s->step) : 0;
    printf("step %ld/%ld  t = %.6g", s->step, sc->steps, s->step * sc->dt);
    if (s->eta.n)
        printf("  <eta> = %.5g (formula %.5g)", stats_mean(s->eta.v, s->eta.n), sc->eta_formula);
    if (s->temperature.n)
        printf("  T = %.4f", s->temperature.v[s->temperature.n - 1]);
    printf("  %.3g updates/s  ETA %.0f s\n", rate, eta_time);
    fflush(stdout);
}

/* Rank 0 (the owner): the vesicle's shape observables at this step, the window's spectrum. */
static void sample_vesicle(mpc_sim *s, double time, double eta, double leaks)
{
    const mpc_scene *sc = &s->sc;
    const mpc_membrane *m = &s->ves.mem;
    mpc_shape sh;
    membrane_shape(m, &sh);
    double eta_i = (eta - sc->eta_out) / (sc->eta_out * sc->phi);
    double vcx = 0, vcy = 0, kin = 0, bvar = 0;
    for (int i = 0; i < m->n; i++) {
        vcx += m->vx[i] / m->n;
        vcy += m->vy[i] / m->n;
    }
    for (int i = 0; i < m->n; i++) {
        double dx = m->vx[i] - vcx, dy = m->vy[i] - vcy;
        kin += m->mass * (dx * dx + dy * dy);
        int im = i ? i - 1 : m->n - 1;
        double b = hypot(m->x[i] - m->x[im], m->y[i] - m->y[im]) - m->r0;
        bvar += b * b / m->n;
    }
    double mem_t = kin / (2.0 * (m->n - 1));
    int nm = s->nmodes + 1;
    for (int k = 0; k < 2 * nm; k++)
        s->mode_window[k] /= s->mode_window_count ? (double)s->mode_window_count : 1.0;
    if (s->have_output) {
        double gyr[2] = {sh.big, sh.small}, com[2] = {sh.cx, sh.cy};
        h5md_series_append(&s->out, s->sid[S_ETA_I], s->step, time, &eta_i);
        h5md_series_append(&s->out, s->sid[S_INCLINATION], s->step, time, &sh.theta);
        h5md_series_append(&s->out, s->sid[S_GYRATION], s->step, time, gyr);
        h5md_series_append(&s->out, s->sid[S_ASPHERICITY], s->step, time, &sh.asphericity);
        h5md_series_append(&s->out, s->sid[S_COM], s->step, time, com);
        h5md_series_append(&s->out, s->sid[S_AREA], s->step, time, &sh.area);
        h5md_series_append(&s->out, s->sid[S_LENGTH], s->step, time, &sh.length);
        h5md_series_append(&s->out, s->sid[S_LEAKS], s->step, time, &leaks);
        h5md_series_append(&s->out, s->sid[S_MEMBRANE_T], s->step, time, &mem_t);
        h5md_series_append(&s->out, s->sid[S_BOND_VAR], s->step, time, &bvar);
        h5md_series_append(&s->out, s->sid[S_MODES], s->step, time, s->mode_window);
        for (int i = 0; i < m->n; i++) {
            s->pos_buf[2 * i] = m->x[i];
            s->pos_buf[2 * i + 1] = m->y[i];
        }
        h5md_series_append(&s->out, s->sid[S_POSITION], s->step, time, s->pos_buf);
    }
    if ((long long)leaks > s->leaks_max)
        s->leaks_max = (long long)leaks;
    series_push(&s->eta_i, eta_i);
    series_push(&s->theta, sh.theta);
    series_push(&s->asph, sh.asphericity);
    series_push(&s->ycm, sh.cy);
    series_push(&s->mem_t, mem_t);
    series_push(&s->bond_var, bvar);
    series_push(&s->area, sh.area / sc->s0 - 1);
    series_push(&s->length, sh.length / sc->l0 - 1);
    for (int q = 0; q < nm; q++)
        series_push(&s->mode_series[q], 0.5 * (s->mode_window[q] + s->mode_window[nm + q]));
    series_push(&s->radius, s->mode_window_count ? s->radius_window / s->mode_window_count : NAN);
    memset(s->mode_window, 0, 2 * (size_t)nm * sizeof(double));
    s->mode_window_count = 0;
    s->radius_window = 0;
}

/* Owner: add the current shape's a_n^2, b_n^2 to the window sums. */
static void accumulate_modes(mpc_sim *s)
{
    double R = modes_compute(s->modes, &s->ves.mem, s->mode_a, s->mode_b);
    int nm = s->nmodes + 1;
    for (int q = 0; q < nm; q++) {
        s->mode_window[q] += s->mode_a[q] * s->mode_a[q];
        s->mode_window[nm + q] += s->mode_b[q] * s->mode_b[q];
    }
    s->mode_window_count++;
    s->radius_window += R;
}

/* Collective: reduce the window to rank 0, which writes and keeps the sample. */
static void sample(mpc_sim *s)
{
    const mpc_scene *sc = &s->sc;
    int ly = sc->cells_y;
    double *loc = s->reduce_buf, *glob = s->reduce_buf + s->reduce_len, p[2];
    total_momentum(s, p);
    double leaks = sc->has_vesicle ? (double)vesicle_leaks(&s->ves, &s->sol) : 0.0;
    double local[10] = {s->dp_window.bottom[0], s->dp_window.bottom[1], s->dp_window.top[0],
                        s->dp_window.top[1], s->tsum.thermal_energy, s->tsum.dof,
                        (double)s->sol.n, p[0], p[1], leaks};
    memcpy(loc, local, sizeof local);
    memcpy(loc + 10, s->prof_mass, (size_t)ly * sizeof(double));
    memcpy(loc + 10 + ly, s->prof_mom, (size_t)ly * sizeof(double));
    MPI_Reduce(loc, glob, s->reduce_len, MPI_DOUBLE, MPI_SUM, 0, s->comm);

    for (int k = 0; k < 2; k++) {
        s->dp_total.bottom[k] += s->dp_window.bottom[k];
        s->dp_total.top[k] += s->dp_window.top[k];
    }
    memset(&s->dp_window, 0, sizeof s->dp_window);
    memset(&s->tsum, 0, sizeof s->tsum);
    memset(s->prof_mass, 0, (size_t)ly * sizeof(double));
    memset(s->prof_mom, 0, (size_t)ly * sizeof(double));
    if (s->rank)
        return;

    double time = s->step * sc->dt, norm = sc->cells_x * sc->dt * (double)sc->sample_every;
    double stress[2] = {-glob[0] / norm, glob[2] / norm};
    double eta = sc->gamma_dot != 0 ? 0.5 * (stress[0] + stress[1]) / sc->gamma_dot : NAN;
    double temp = glob[5] > 0 ? glob[4] / glob[5] : NAN;
    double *u = loc; /* reuse: profile */
    for (int j = 0; j < ly; j++)
        u[j] = glob[10 + j] > 0 ? glob[10 + ly + j] / glob[10 + j] : 0.0;
    double A = NAN, C = NAN, B = NAN, eta_p = NAN;
    int curved = sc->body_force != 0;
    if (sc->walls_enabled && stats_fit_profile(u, ly, FIT_SKIP_ROWS, curved, &A, &C, &B) == 0 &&
        curved)
        eta_p = sc->density * sc->body_force / (2.0 * A);

    if (s->have_output) {
        double mom[2] = {glob[7], glob[8]}, npart = glob[6];
        if (s->sid[S_VISCOSITY] >= 0)
            h5md_series_append(&s->out, s->sid[S_VISCOSITY], s->step, time, &eta);
        if (s->sid[S_STRESS] >= 0)
            h5md_series_append(&s->out, s->sid[S_STRESS], s->step, time, stress);
        h5md_series_append(&s->out, s->sid[S_TEMPERATURE], s->step, time, &temp);
        h5md_series_append(&s->out, s->sid[S_PARTICLES], s->step, time, &npart);
        h5md_series_append(&s->out, s->sid[S_MOMENTUM], s->step, time, mom);
        h5md_series_append(&s->out, s->sid[S_PROFILE], s->step, time, u);
        if (s->sid[S_POISEUILLE] >= 0)
            h5md_series_append(&s->out, s->sid[S_POISEUILLE], s->step, time, &eta_p);
    }
    /* Every sample is kept; the summary leaves out the leading run.discard fraction. */
    if (sc->has_vesicle)
        sample_vesicle(s, time, eta, glob[9]);
    if (sc->gamma_dot != 0) {
        series_push(&s->eta, eta);
        series_push(&s->slope, C / sc->gamma_dot);
    }
    if (sc->walls_enabled)
        for (int k = 0; k < 2; k++)
            series_push(&s->stress[k], stress[k]);
    series_push(&s->temperature, temp);
    if (curved)
        series_push(&s->curvature, A);
    for (int j = 0; j < ly; j++)
        series_push(&s->profiles, u[j]);
}

static void step(mpc_sim *s)
{
    const mpc_scene *sc = &s->sc;
    if (sc->has_vesicle) {
        timer_start(&s->timers, TIMER_MEMBRANE);
        vesicle_md(&s->ves, &s->geo, &s->dp_window);
        timer_stop(&s->timers, TIMER_MEMBRANE);
        timer_start(&s->timers, TIMER_COUPLE);
        vesicle_share(&s->ves);
        timer_stop(&s->timers, TIMER_COUPLE);
    }
    timer_start(&s->timers, TIMER_STREAM);
    stream_solvent(&s->sol, &s->geo, sc->dt, &s->dp_window);
    timer_stop(&s->timers, TIMER_STREAM);

    double sx = 0, sy = 0;
    if (sc->grid_shift) {
        sx = gsl_rng_uniform(s->rng.shared) - 0.5;
        sy = gsl_rng_uniform(s->rng.shared) - 0.5;
    }
    timer_start(&s->timers, TIMER_MIGRATE);
    domain_migrate(&s->dom, &s->sol, sx, sc->cells_x);
    timer_stop(&s->timers, TIMER_MIGRATE);

    /* Scattering after migration: the same physics as before it (positions are unshifted), and the
     * skip flags then need not travel with the particles. */
    unsigned char *skip = NULL;
    if (sc->has_vesicle) {
        timer_start(&s->timers, TIMER_COUPLE);
        if (s->sol.n > s->skip_capacity) {
            s->skip_capacity = s->sol.n + s->sol.n / 4 + 64;
            s->skip = mpc_realloc(s->skip, s->skip_capacity);
        }
        memset(s->skip, 0, s->sol.n);
        vesicle_scatter(&s->ves, &s->sol, s->skip, s->dom.col0, s->dom.ncols);
        skip = sc->skip_collision ? s->skip : NULL;
        timer_stop(&s->timers, TIMER_COUPLE);
    }
    timer_start(&s->timers, TIMER_BIN);
    size_t outside = cells_bin(&s->cells, &s->sol, &s->geo, sx, sy, skip);
    timer_stop(&s->timers, TIMER_BIN);
    if (outside)
        MPC_DIE("%zu particles outside this rank's cells after migration (a bug)", outside);

    s->step++;
    int profile_step = s->step % sc->profile_every == 0;
    timer_start(&s->timers, TIMER_COLLIDE);
    collide_solvent(&s->sol, &s->cells, &s->geo, &s->rule, s->rng.local, &s->scratch,
                    &s->dp_window, profile_step ? &s->tsum : NULL);
    timer_stop(&s->timers, TIMER_COLLIDE);

    timer_start(&s->timers, TIMER_OBSERVE);
    if (profile_step)
        accumulate_profile(s);
    if (profile_step && sc->has_vesicle && s->rank == s->ves.owner)
        accumulate_modes(s);
    if (profile_step && s->have_fields)
        fields_accumulate(&s->fields, &s->sol);
    int sampling = s->step % sc->sample_every == 0;
    if (sampling)
        sample(s);
    if (s->have_fields && s->step % sc->fields_every == 0) {
        fields_write(&s->fields, s->step, s->step * sc->dt);
        if (s->rank == 0) {
            if (s->have_output)
                h5md_flush(&s->out); /* the sidecar points at the membrane samples */
            xdmf_write(sc, s->fields_file, (long)s->fields.rows, s->fields.nfields);
        }
    }
    timer_stop(&s->timers, TIMER_OBSERVE);

    if (sampling && s->rank == 0) {
        timer_start(&s->timers, TIMER_OUTPUT);
        double now = MPI_Wtime();
        if (now >= s->next_progress) {
            if (s->have_output)
                h5md_flush(&s->out);
            if (s->verbose >= 2)
                print_progress(s, now);
            s->next_progress = now + sc->progress_interval;
        }
        timer_stop(&s->timers, TIMER_OUTPUT);
    }
}

/* Samples left out of the statistics: those at steps <= run.discard * run.steps. */
static size_t skipped(const mpc_sim *s, size_t n)
{
    size_t k = (size_t)(s->sc.discard * (double)s->sc.steps / (double)s->sc.sample_every);
    return k < n ? k : n;
}

static void mean_err(const mpc_sim *s, const mpc_series *v, double *mean, double *err)
{
    size_t k = skipped(s, v->n), n = v->n - k;
    *mean = n ? stats_mean(v->v + k, n) : NAN;
    *err = n ? stats_block_error(v->v + k, n) : NAN;
}

static double spread(const mpc_sim *s, const mpc_series *v)
{
    size_t k = skipped(s, v->n), n = v->n - k;
    if (n < 2)
        return NAN;
    double m = stats_mean(v->v + k, n), q = 0;
    for (size_t i = k; i < v->n; i++)
        q += (v->v[i] - m) * (v->v[i] - m);
    return sqrt(q / (double)(n - 1));
}

static double largest_deviation(const mpc_sim *s, const mpc_series *v)
{
    double big = 0;
    for (size_t i = skipped(s, v->n); i < v->n; i++)
        big = fmax(big, fabs(v->v[i]));
    return big;
}

static void summarize_vesicle(mpc_sim *s, mpc_results *res)
{
    mean_err(s, &s->eta_i, &res->eta_intrinsic, &res->eta_intrinsic_err);
    /* the reference viscosity's own error: d eta_I / d eta_out = -eta / (eta_out^2 phi) */
    double eta_mean, e_eta;
    mean_err(s, &s->eta, &eta_mean, &e_eta);
    double deriv = eta_mean / (s->sc.eta_out * s->sc.eta_out * s->sc.phi);
    res->eta_intrinsic_err = hypot(res->eta_intrinsic_err, deriv * s->sc.eta_out_error);
    mean_err(s, &s->theta, &res->theta, &res->theta_err);
    res->theta_sd = spread(s, &s->theta);
    mean_err(s, &s->asph, &res->asphericity, &res->asphericity_err);
    mean_err(s, &s->ycm, &res->ycm, &res->ycm_err);
    res->ycm_sd = spread(s, &s->ycm);
    double e;
    mean_err(s, &s->mem_t, &res->membrane_kT, &e);
    mean_err(s, &s->bond_var, &res->bond_variance, &e);
    mean_err(s, &s->area, &res->area_error, &e);
    mean_err(s, &s->length, &res->length_error, &e);
    res->area_error_max = largest_deviation(s, &s->area);
    res->length_error_max = largest_deviation(s, &s->length);
    res->leaks_max = s->leaks_max;
    for (int q = 0; q <= s->nmodes; q++)
        mean_err(s, &s->mode_series[q], &s->mode_mean[q], &s->mode_err[q]);
    mean_err(s, &s->radius, &s->radius_mean, &e);
}

static void summarize(mpc_sim *s, mpc_results *res, double seconds)
{
    const mpc_scene *sc = &s->sc;
    memset(res, 0, sizeof *res);
    res->seconds = seconds;
    long long nloc = (long long)s->sol.n;
    MPI_Allreduce(&nloc, &res->particles_end, 1, MPI_LONG_LONG, MPI_SUM, s->comm);
    res->particles_start = s->n_start;
    double loc[4], glob[4], p[2];
    total_momentum(s, p);
    /* wall impulse: the sampled windows plus the unsampled tail */
    loc[0] = p[0] - s->dp_total.bottom[0] - s->dp_total.top[0] - s->dp_window.bottom[0] -
             s->dp_window.top[0];
    loc[1] = p[1] - s->dp_total.bottom[1] - s->dp_total.top[1] - s->dp_window.bottom[1] -
             s->dp_window.top[1];
    loc[2] = loc[3] = 0;
    MPI_Allreduce(loc, glob, 4, MPI_DOUBLE, MPI_SUM, s->comm);
    double impulse = s->total_mass * sc->body_force * sc->dt * (double)s->step;
    res->momentum_residual = hypot(glob[0] - s->p_start[0] - impulse, glob[1] - s->p_start[1]) /
                             sqrt((double)s->n_start * sc->kT);
    res->updates = (double)s->n_start * (double)s->step;

    if (s->rank == 0) {
        mean_err(s, &s->eta, &res->eta, &res->eta_err);
        for (int k = 0; k < 2; k++)
            mean_err(s, &s->stress[k], &res->stress[k], &res->stress_err[k]);
        mean_err(s, &s->slope, &res->slope_ratio, &res->slope_ratio_err);
        mean_err(s, &s->temperature, &res->temperature, &res->temperature_err);
        /* Poiseuille eta = rho g / (2 <A>): from the mean curvature, not a mean of noisy ratios */
        double A, eA;
        mean_err(s, &s->curvature, &A, &eA);
        res->eta_poiseuille = sc->density * sc->body_force / (2.0 * A);
        res->eta_poiseuille_err = fabs(res->eta_poiseuille) * eA / fabs(A);
        if (s->slope.n) {
            /* eta_bulk = <sigma> / <slope>: a ratio of means, not a mean of noisy ratios */
            double q = res->eta / res->slope_ratio;
            res->eta_bulk = q;
            res->eta_bulk_err = fabs(q) * hypot(res->eta_err / res->eta,
                                                res->slope_ratio_err / res->slope_ratio);
        } else {
            res->eta_bulk = res->eta_bulk_err = NAN;
        }
        res->samples = (int)(s->temperature.n - skipped(s, s->temperature.n));
        if (sc->has_vesicle)
            summarize_vesicle(s, res);
        int ly = sc->cells_y;
        size_t windows = s->profiles.n / (size_t)ly, k0 = skipped(s, windows);
        for (int j = 0; j < ly; j++) {
            double sum = 0;
            for (size_t w = k0; w < windows; w++)
                sum += s->profiles.v[w * (size_t)ly + (size_t)j];
            s->profile_mean[j] = windows > k0 ? sum / (double)(windows - k0) : NAN;
        }
    }
    long long ev = sc->has_vesicle ? s->ves.events : 0, ev_all = 0;
    MPI_Reduce(&ev, &ev_all, 1, MPI_LONG_LONG, MPI_SUM, 0, s->comm);
    res->scatter_events = ev_all;
    MPI_Bcast(res, (int)sizeof *res, MPI_BYTE, 0, s->comm);
    if (sc->has_vesicle) {
        MPI_Bcast(s->mode_mean, s->nmodes + 1, MPI_DOUBLE, 0, s->comm);
        MPI_Bcast(s->mode_err, s->nmodes + 1, MPI_DOUBLE, 0, s->comm);
        MPI_Bcast(&s->radius_mean, 1, MPI_DOUBLE, 0, s->comm);
    }
    MPI_Bcast(s->profile_mean, sc->cells_y, MPI_DOUBLE, 0, s->comm);
}

static void print_summary(const mpc_sim *s, const mpc_results *r)
{
    const mpc_scene *sc = &s->sc;
    printf("summary over %d samples (after discarding the first %.0f%% of the run):\n", r->samples,
           100 * sc->discard);
    if (sc->gamma_dot != 0) {
        printf("  viscosity (wall stress)  eta = %.5g +- %.2g   formula %.5g   deviation %+.2f%% "
               "(+- %.2f%%)\n",
               r->eta, r->eta_err, sc->eta_formula, 100 * (r->eta / sc->eta_formula - 1),
               100 * r->eta_err / sc->eta_formula);
        printf("  profile slope / (2 v_wall/L_y) = %.4f +- %.4f  (slip %.2f%%)\n", r->slope_ratio,
               r->slope_ratio_err, 100 * (1 - r->slope_ratio));
        printf("  viscosity (wall stress / bulk slope) eta = %.5g +- %.2g   deviation %+.2f%%\n",
               r->eta_bulk, r->eta_bulk_err, 100 * (r->eta_bulk / sc->eta_formula - 1));
    }
    if (sc->walls_enabled)
        printf("  wall stress: bottom %.5g +- %.2g, top %.5g +- %.2g\n", r->stress[0],
               r->stress_err[0], r->stress[1], r->stress_err[1]);
    if (sc->body_force != 0)
        printf("  viscosity (Poiseuille fit) eta = %.5g +- %.2g   formula %.5g   deviation %+.2f%%\n",
               r->eta_poiseuille, r->eta_poiseuille_err, sc->eta_formula,
               100 * (r->eta_poiseuille / sc->eta_formula - 1));
    printf("  temperature %.5f +- %.5f (kT = %g)\n", r->temperature, r->temperature_err, sc->kT);
    if (sc->has_vesicle) {
        printf("  vesicle over %.4g tau_c: <eta_I> = %.4g +- %.2g (eta_out %.5g from the %s), "
               "<Theta> = %.4f +- %.4f rad, sigma_Theta = %.4f\n",
               sc->steps * (1 - sc->discard) * sc->dt / sc->tau_c, r->eta_intrinsic,
               r->eta_intrinsic_err, sc->eta_out, sc->eta_out_from_formula ? "formula" : "scene",
               r->theta, r->theta_err, r->theta_sd);
        printf("  <A> = %.4f +- %.4f, <y_cm> = %.4f +- %.4f, sigma_cm = %.4f\n", r->asphericity,
               r->asphericity_err, r->ycm, r->ycm_err, r->ycm_sd);
        printf("  area <S/S0-1> = %+.2e (max |S/S0-1| %.2e), contour <L/L0-1> = %+.2e (max %.2e)\n",
               r->area_error, r->area_error_max, r->length_error, r->length_error_max);
        printf("  membrane kT %.4f, bond variance %.3g (kT/k_s = %.3g), %lld scattering events\n",
               r->membrane_kT, r->bond_variance, sc->kT * sc->r0 * sc->r0 / sc->bond_stiffness,
               r->scatter_events);
    }
    printf("self-check: particles %lld -> %lld (%s); momentum balance residual %.2e sqrt(N kT) (%s)",
           r->particles_start, r->particles_end,
           r->particles_start == r->particles_end ? "ok" : "LOST",
           r->momentum_residual, r->momentum_residual < 1e-8 ? "ok" : "FAILED");
    if (sc->has_vesicle)
        printf("; leaks %lld (%s)", r->leaks_max, r->leaks_max ? "LEAKING" : "ok");
    printf("\n");
    printf("%.3g particle updates in %.3g s: %.3g updates/s, %.3g per core\n", r->updates,
           r->seconds, r->updates / r->seconds, r->updates / r->seconds / s->size);
}

static volatile sig_atomic_t stop_signal = 0;

void sim_request_stop(int signal_number) { stop_signal = signal_number; }

/* Collective (every STOP_CHECK steps): has a rank been signalled, or is the wall-clock limit near?
 * The limit keeps a margin of 5 % (at most a minute) for the checkpoint. */
#define STOP_CHECK 10
static int must_stop(mpc_sim *s, int *why)
{
    int local[2] = {stop_signal, 0}, all[2];
    double limit = s->sc.max_hours * 3600.0;
    if (limit > 0 && s->rank == 0) {
        double margin = fmin(60.0, 0.05 * limit);
        local[1] = MPI_Wtime() - s->wall_start > limit - margin;
    }
    MPI_Allreduce(local, all, 2, MPI_INT, MPI_MAX, s->comm);
    *why = all[0] ? all[0] : -1;
    return all[0] || all[1];
}

static void write_checkpoint(mpc_sim *s)
{
    if (!strcmp(s->sc.checkpoint, "none"))
        return;
    timer_start(&s->timers, TIMER_OUTPUT);
    if (s->rank == 0 && s->have_output)
        h5md_flush(&s->out);
    checkpoint_write(s, s->sc.checkpoint);
    timer_stop(&s->timers, TIMER_OUTPUT);
}

void sim_run(mpc_sim *s, mpc_results *res)
{
    const mpc_scene *sc = &s->sc;
    s->t0 = MPI_Wtime();
    s->next_progress = s->t0 + sc->progress_interval;
    long start_step = s->step;
    s->start_step = start_step;
    int stopped = 0, why = 0;
    while (s->step < sc->steps) {
        step(s);
        if (sc->checkpoint_every && s->step % sc->checkpoint_every == 0 && s->step < sc->steps)
            write_checkpoint(s);
        if (s->step % STOP_CHECK == 0 && s->step < sc->steps && must_stop(s, &why)) {
            stopped = 1;
            break;
        }
    }
    write_checkpoint(s);
    if (stopped && s->rank == 0 && s->verbose)
        printf("stopped at step %ld of %ld (%s); checkpoint %s; continue with: mpcves run %s "
               "--restart %s\n",
               s->step, sc->steps,
               why == SIGTERM ? "SIGTERM" : why == SIGUSR1 ? "SIGUSR1" : why > 0 ? "signal"
                                                                                 : "run.max_hours",
               sc->checkpoint, sc->path, sc->checkpoint);
    summarize(s, res, MPI_Wtime() - s->t0);
    res->stopped = stopped;
    res->step = s->step;
    res->updates = (double)s->n_start * (double)(s->step - start_step);
    if (s->rank == 0 && s->have_output)
        h5md_flush(&s->out);
    if (s->verbose && s->rank == 0)
        print_summary(s, res);
    if (s->verbose)
        timers_report(&s->timers, s->comm, res->updates, stdout);
}

const double *sim_profile(const mpc_sim *s) { return s->profile_mean; }

int sim_mode_spectrum(const mpc_sim *s, double *radius, const double **mean, const double **err)
{
    if (!s->sc.has_vesicle)
        return -1;
    *radius = s->radius_mean;
    *mean = s->mode_mean;
    *err = s->mode_err;
    return s->nmodes;
}

void sim_destroy(mpc_sim **sp)
{
    mpc_sim *s = *sp;
    if (!s)
        return;
    if (s->rank == 0 && s->have_output)
        h5md_close(&s->out);
    if (s->have_fields)
        fields_close(&s->fields);
    domain_destroy(&s->dom);
    solvent_destroy(&s->sol);
    cells_destroy(&s->cells);
    rng_destroy(&s->rng);
    cell_scratch_destroy(&s->scratch);
    free(s->prof_mass);
    free(s->prof_mom);
    free(s->reduce_buf);
    free(s->profile_mean);
    series_destroy(&s->eta);
    series_destroy(&s->stress[0]);
    series_destroy(&s->stress[1]);
    series_destroy(&s->temperature);
    series_destroy(&s->curvature);
    series_destroy(&s->profiles);
    series_destroy(&s->slope);
    if (s->sc.has_vesicle) {
        vesicle_destroy(&s->ves);
        modes_destroy(&s->modes);
        free(s->mode_a);
        free(s->mode_b);
        free(s->mode_window);
        for (int q = 0; q <= s->nmodes; q++)
            series_destroy(&s->mode_series[q]);
        free(s->mode_series);
        free(s->mode_mean);
        free(s->mode_err);
        free(s->pos_buf);
        free(s->skip);
        mpc_series *all[] = {&s->eta_i, &s->theta, &s->asph,   &s->ycm,   &s->mem_t,
                             &s->bond_var, &s->area, &s->length, &s->radius};
        for (size_t k = 0; k < sizeof all / sizeof all[0]; k++)
            series_destroy(all[k]);
    }
    free(s);
    *sp = NULL;
}
