/* report.c — what a run prints on rank 0: the banner (the scene's derived parameters, the real
 * domain split and the stages that will run), progress lines, and the end-of-run summary (the
 * registry's means, then the comparisons with theory and the self-check). */
#include <math.h>
#include <signal.h>
#include <stdio.h>

#include "sim_internal.h"

/* Where eta_out came from, for the banner and the summary. */
static const char *eta_out_source(const mpc_scene *sc)
{
    static char buf[600];
    if (sc->derived.eta_out_from_formula)
        return "formula";
    if (!sc->eta_out_file[0])
        return "scene";
    snprintf(buf, sizeof buf, "reference %s, +- %.3g", sc->eta_out_file, sc->eta_out_error);
    return buf;
}

void report_banner(const mpc_sim *s)
{
    const mpc_scene *sc = &s->sc;
    double tmom = sc->derived.momentum_diffusion_time;
    printf("mpcves %s: %s on %d rank%s, slabs of", MPCVES_VERSION, sc->path, s->size,
           s->size > 1 ? "s" : "");
    for (int r = 0; r < s->size; r++)
        printf("%s%d", r ? "/" : " ", s->dom.col_start[r + 1] - s->dom.col_start[r]);
    printf(" columns\n");
    printf("  box %d x %d cells, n = %g, %lld particles, dt = %g, kT = %g, %s%s\n", sc->cells_x,
           sc->cells_y, sc->density, s->n_start, sc->derived.dt, sc->kT,
           sc->collision == MPC_AT_PLUS_A ? "AT+a" : sc->collision == MPC_SRD ? "SRD" : "AT-a", sc->grid_shift ? "" : ", no grid shift");
    if (sc->walls_enabled)
        printf("  walls: v_wall = %g, shear rate %.6g, Ma = %.4f; body force %g\n", sc->derived.wall_velocity,
               sc->derived.gamma_dot, sc->derived.mach, sc->body_force);
    else
        printf("  no walls: y is periodic\n");
    printf("  eta (formula) = %.6g; momentum diffusion time L_y^2 rho/eta = %.4g = %.0f steps\n",
           sc->derived.eta_formula, tmom, tmom / sc->derived.dt);
    if (sc->has_vesicle) {
        printf("  vesicle: R0 = %g, S* = %g, N_p = %d, r0 = %.4g, r_v = %.4g, lambda = %g (m_in), "
               "kappa = %.5g (kappa/(kT R0) = %g)\n",
               sc->radius, sc->reduced_area, sc->beads, sc->derived.r0, sc->derived.rv,
               sc->viscosity_contrast, sc->derived.kappa, sc->bending);
        printf("  eta_out = %.5g (%s), gamma_dot* = %g -> gamma_dot = %.5g, v_wall = %.5g\n",
               sc->derived.eta_out, eta_out_source(sc), sc->reduced_shear_rate,
               sc->derived.gamma_dot, sc->derived.wall_velocity);
        printf("  Re = %.4f, Ma = %.4f, Pe = %.4g, tau_c = %.5g = %.0f steps, phi = %.4f\n",
               sc->derived.reynolds, sc->derived.mach, sc->derived.peclet, sc->derived.tau_c, sc->derived.tau_c / sc->derived.dt, sc->derived.phi);
        printf("  viscous stress / pressure eta_out gamma_dot / (n kT) = %.3g%s\n", sc->derived.stress_ratio,
               sc->derived.stress_ratio > MPC_COMPRESSION_NOTE
                   ? ": the flow compresses the solvent near the vesicle (the summary says what it does to eta_I)"
                   : "");
        printf("  membrane: dt_p = dt/%d, fastest mode %s omega = %.4g, omega dt_p = %.3f\n",
               sc->substeps, sc->derived.omega_mode, sc->derived.omega_max, sc->derived.omega_dtp);
        if (sc->coupling == MPC_COUPLING_PAPER)
            printf("  coupling: paper (nearest approaching bead, one check per step)");
        else
            printf("  coupling: normal (nearest bond, %d checks per step)", sc->derived.coupling_checks);
        printf(", scattered particles %s the collision\n", sc->derived.skip_collision ? "skip" : "join");
        /* the slope matters only where the box fits; the strip is placed before the banner */
        if (sc->strip_region == STRIP_REGION_STRIP)
            printf("  eta_I (strip): wall to wall (vesicle.strip_region = strip)\n");
        else {
            printf("  eta_I (strip): %s where it fits", sc->strip_region == STRIP_REGION_BOX
                                                            ? "a box around the beads"
                                                            : "a region that follows the beads' contour");
            if (s->strip.full_y)
                printf("; it does not at the start, where the strip runs wall to wall (the summary "
                       "counts the steps)\n");
            else if (sc->derived.bulk_slope_source)
                printf(", bulk slope %.5g from the %s\n", sc->bulk_slope, sc->derived.bulk_slope_source);
            else
                printf(", bulk slope 1: %s, so the box reads 1-2 %% low where the walls slip (1.7 %% on "
                       "the rigid ring; docs/stresslet.md)\n",
                       sc->eta_out_file[0] ? "the reference file predates the slope (remeasure it with "
                                             "mpcves reference)"
                                           : "no reference file gives it (vesicle.eta_out = REF.h5 from "
                                             "mpcves reference does)");
        }
        printf("  run: %.4g tau_c\n", sc->steps * sc->derived.dt / sc->derived.tau_c);
    }
    printf("  stages:");
    for (int k = 0; k < s->nstages; k++)
        printf(" %s", TIMER_NAMES[s->stages[k]]);
    printf("\n  %ld steps, sample every %ld, output %s\n", sc->steps, sc->sample_every, sc->output);
    fflush(stdout);
}

void report_progress(mpc_sim *s, double now)
{
    const mpc_scene *sc = &s->sc;
    long done = s->step - s->start_step; /* this leg's steps: t0 is this leg's start */
    double elapsed = now - s->t0, rate = (double)s->n_start * done / elapsed;
    double eta_time = done ? elapsed / done * (sc->steps - s->step) : 0;
    printf("step %ld/%ld  t = %.6g", s->step, sc->steps, s->step * sc->derived.dt);
    const mpc_series *eta = s->obs.series[OBS_VISCOSITY], *temp = s->obs.series[OBS_TEMPERATURE];
    if (eta && eta->n)
        printf("  <eta> = %.5g (formula %.5g)", stats_mean(eta->v, eta->n), sc->derived.eta_formula);
    if (temp->n)
        printf("  T = %.4f", temp->v[temp->n - 1]);
    printf("  %.3g updates/s  ETA %.0f s\n", rate, eta_time);
    fflush(stdout);
}

/* The kept time and this run's rate, for the cost of the error bars. */
static mpc_obs_cost run_cost(const mpc_sim *s, const mpc_run_record *r)
{
    const mpc_scene *sc = &s->sc;
    long done = s->step - s->start_step; /* this leg's steps: r->seconds is this leg's time */
    mpc_obs_cost c = {.time = (double)r->samples * sc->sample_every * sc->derived.dt,
                      .unit = "time units",
                      .core_hours = done > 0 ? r->seconds / done * s->step * s->size / 3600 : NAN,
                      .ranks = s->size};
    if (sc->has_vesicle) {
        c.time /= sc->derived.tau_c;
        c.unit = "tau_c";
    }
    return c;
}

void report_summary(const mpc_sim *s, const mpc_run_record *r)
{
    const mpc_scene *sc = &s->sc;
    mpc_obs_cost cost = run_cost(s, r);
    printf("summary over %d samples (after discarding the first %.0f%% of the run; costs at this "
           "run's rate):\n", r->samples, 100 * sc->discard);
    obs_print_summary(&s->obs, stdout, &cost);
    if (sc->has_vesicle) {
        printf("  vesicle: eta_out %.5g from the %s; bond variance kT/k_s = %.3g; %lld scattering "
               "events", sc->derived.eta_out, eta_out_source(sc),
               sc->derived.r0 * sc->derived.r0 / sc->bond_stiffness, r->scatter_events); /* k_s = kappa_h / r0^2 */
        if (sc->coupling == MPC_COUPLING_NORMAL)
            printf("; %lld particles found across their bond, %lld flown back", r->found_across,
                   r->sent_back);
        printf("\n");
        if (sc->strip_region != STRIP_REGION_STRIP) {
            printf("  strip %s: wall to wall on %lld of the %lld steps of this leg (where the box's "
                   "ramps would meet the walls' bands)",
                   sc->strip_region == STRIP_REGION_BOX ? "box" : "contour", r->box_wall_to_wall,
                   (long long)(r->step - s->start_step));
            if (sc->strip_region == STRIP_REGION_CONTOUR)
                printf("; the box on %lld (where the box spans the period, or a ray from the beads' "
                       "centroid meets no bead's disk)", r->contour_as_box);
            printf("\n");
        }
    }
    printf("self-check: particles %lld -> %lld (%s); momentum balance residual %.2e sqrt(N kT) (%s)",
           r->particles_start, r->particles_end,
           r->particles_start == r->particles_end ? "ok" : "LOST", r->momentum_residual,
           r->momentum_residual < 1e-8 ? "ok" : "FAILED");
    if (sc->has_vesicle)
        printf("; leaks %lld (%s)", r->leaks_max, r->leaks_max ? "LEAKING" : "ok");
    printf("\n");
    printf("%.3g particle updates in %.3g s: %.3g updates/s, %.3g per core\n", r->updates,
           r->seconds, r->updates / r->seconds, r->updates / r->seconds / s->size);
}
