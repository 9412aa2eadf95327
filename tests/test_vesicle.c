/* Vesicle tests on 2 ranks: the equilibrium shape spectrum of a ring at rest against theory, the
 * area, contour length and leak count at the paper's parameters, and 1 rank against 2 ranks. */
#include <check.h>
#include <math.h>
#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>

#include "comm.h"

#include "mpitest.h"
#include "runs.h"
#include "scenes.h"
#include "sim.h"

static int rank0(void)
{
    int r;
    MPI_Comm_rank(MPI_COMM_WORLD, &r);
    return r == 0;
}

/* A small, stiff, nearly circular ring at rest in the MPC solvent, with the default coupling
 * (normal, K = 16 checks per step; scattered particles take part in the collision). kappa/(kT R0) = 65.8
 * keeps the shape in the linear regime; n = 5 and dt = 0.02 make tau_c 52 steps, so the run spans
 * ~2000 tau_c. The soft area term leaves a small tension, fitted. The membrane's own equipartition
 * is checked exactly in test_membrane (canonical sampling); here the coupling to the solvent sets
 * the temperature. n_sub = 32 so that the 16 checks come every 2 substeps. */
static const char EQUILIBRIUM[] =
    "[box]\ncells_x = 20\ncells_y = 20\n[solvent]\ndt = 0.02\ndensity = 5\n"
    "[vesicle]\nradius = 3\nbeads = 96\nreduced_area = 0.99\nbending = 65.8\n"
    "reduced_shear_rate = 0\nsubsteps = 32\n"
    "[run]\nsteps = 120000\nsample_every = 50\nprofile_every = 10\noutput = none\n";

START_TEST(equilibrium_spectrum_in_solvent)
{
    mpc_scene sc = test_scene(EQUILIBRIUM, NULL);
    ck_assert_int_eq(sc.derived.coupling_checks, 16); /* the default */
    mpc_sim *sim = sim_create((mpc_comm[]){comm_of(MPI_COMM_WORLD)}, &sc, EQUILIBRIUM, 0, NULL, 0, NULL);
    test_run r = test_run_sim(sim);
    double R;
    const double *mean, *err;
    int nmax = sim_mode_spectrum(sim, &R, &mean, &err);
    ck_assert_int_ge(nmax, 10);
    /* Fit the reduced tension s: <|a_n|^2> = kT R / (pi kappa (n^2-1)(n^2-1+s)), n = 2..10. */
    double c = sc.kT * R / (M_PI * sc.derived.kappa), best = 0, best_chi = INFINITY;
    for (double sig = -2.5; sig <= 10; sig += 0.001) {
        double chi = 0;
        for (int q = 2; q <= 10; q++) {
            double th = c / ((q * q - 1.0) * (q * q - 1.0 + sig)), d = (mean[q] - th) / err[q];
            chi += d * d;
        }
        if (chi < best_chi) {
            best_chi = chi;
            best = sig;
        }
    }
    if (rank0())
        printf("spectrum at rest in solvent: R = %.4f, fitted reduced tension %.3f, chi2 = %.1f\n", R,
               best, best_chi);
    for (int q = 2; q <= 10; q++) {
        double th = c / ((q * q - 1.0) * (q * q - 1.0 + best));
        if (rank0())
            printf("  n = %2d: <a_n^2> = %.4e +- %.1e, theory %.4e (%+.1f%%)\n", q, mean[q], err[q], th,
                   100 * (mean[q] / th - 1));
        /* error bars of 3.3 % at most, so that a 10 % deviation is > 3 sigma; the slowest mode,
         * n = 2, has 3.4-4.6 % at this length (1 and 2 ranks, two random-number generators): held
         * to 5 % (2 sigma) */
        double emax = q == 2 ? 0.05 : 0.1 / 3;
        ck_assert_msg(err[q] < emax * th, "n = %d: error bar %.1f%% too large", q,
                      100 * err[q] / th);
        ck_assert_msg(fabs(mean[q] / th - 1) < 0.10, "n = %d: %.1f%% off theory", q,
                      100 * (mean[q] / th - 1));
    }
    double ks = sc.bond_stiffness * sc.kT / (sc.derived.r0 * sc.derived.r0);
    if (rank0())
        printf("  bond variance %.4f kT/k_s; bead kinetic temperature %.4f kT; leaks %lld\n",
               run_mean(&r, OBS_BOND_VARIANCE, 0) * ks / sc.kT, run_mean(&r, OBS_MEMBRANE_TEMPERATURE, 0) / sc.kT, r.rec.leaks_max);
    /* The run's blocking errors at this length (a bead snapshot every 50 steps): 0.005 kT and
     * 0.9 % of kT/k_s. Measured (docs/model.md): beads 1.003-1.011 kT, bond variance 1.000-1.016
     * kT/k_s (1 and 2 ranks, 7 runs). Bounds: issue 8's 2 %, 2 error bars beyond the warmest run.
     * The paper's coupling (1.135 kT, bond variance 1.106), the normal one at K = 1 and 4 (1.106,
     * 1.054 kT) fail them; the normal one with the paper's skip (1.016-1.028 kT) sits at them. */
    ck_assert(fabs(run_mean(&r, OBS_BOND_VARIANCE, 0) * ks / sc.kT - 1) < 0.02);
    ck_assert(fabs(run_mean(&r, OBS_MEMBRANE_TEMPERATURE, 0) / sc.kT - 1) < 0.02);
    ck_assert(r.rec.leaks_max == 0);
    ck_assert(r.rec.particles_end == r.rec.particles_start);
    ck_assert(r.rec.momentum_residual < 1e-10);
    sim_destroy(&sim);
}
END_TEST

/* The same ring with the paper's coupling reproduces the documented heating (beads 1.135 kT, see
 * docs/limitations.md): more than 8 % hot, about 5 error bars (0.01 kT at this length) from the
 * bound. */
START_TEST(paper_coupling_runs_hot)
{
    char *over[] = {"vesicle.coupling=paper", "run.steps=30000", NULL};
    mpc_scene sc = test_scene(EQUILIBRIUM, over);
    mpc_sim *sim = sim_create((mpc_comm[]){comm_of(MPI_COMM_WORLD)}, &sc, EQUILIBRIUM, 0, NULL, 0, NULL);
    test_run r = test_run_sim(sim);
    sim_destroy(&sim);
    if (rank0())
        printf("paper coupling at rest, %ld steps: bead kinetic temperature %.4f kT\n", sc.steps,
               run_mean(&r, OBS_MEMBRANE_TEMPERATURE, 0) / sc.kT);
    ck_assert(run_mean(&r, OBS_MEMBRANE_TEMPERATURE, 0) / sc.kT > 1.08);
    ck_assert(r.rec.momentum_residual < 1e-10);
}
END_TEST

/* The paper's S* = 0.80, kappa/(kT R0) = 6.58 (Pe = 82) case, shortened: area and contour length
 * held within 1 %, no leaks, momentum balanced, at the paper's r_v = r0 with the default (normal)
 * coupling. (With vesicle.coupling = paper particles slip between two beads here; see
 * docs/limitations.md.) */
START_TEST(paper_case_holds_area_length_and_membrane)
{
    static const char PAPER[] =
        "[box]\ncells_x = 144\ncells_y = 44\n[solvent]\ndt = 0.016\n"
        "[vesicle]\nreduced_area = 0.80\nbending = 6.58\n"
        "[run]\nsteps = 6000\nsample_every = 200\ndiscard = 0\noutput = none\n";
    mpc_scene sc = test_scene(PAPER, NULL);
    mpc_sim *sim = sim_create((mpc_comm[]){comm_of(MPI_COMM_WORLD)}, &sc, PAPER, 0, NULL, 0, NULL);
    test_run r = test_run_sim(sim);
    if (rank0())
        printf("paper case, %.2f tau_c: <S/S0-1> %+.2e (max %.2e), <L/L0-1> %+.2e (max %.2e), leaks "
               "%lld, %lld scattering events, residual %.1e\n",
               sc.steps * sc.derived.dt / sc.derived.tau_c, run_mean(&r, OBS_AREA_ERROR, 0), r.stat[OBS_AREA_ERROR][0].max_abs, run_mean(&r, OBS_LENGTH_ERROR, 0),
               r.stat[OBS_LENGTH_ERROR][0].max_abs, r.rec.leaks_max, r.rec.scatter_events, r.rec.momentum_residual);
    ck_assert(fabs(run_mean(&r, OBS_AREA_ERROR, 0)) < 0.01);
    ck_assert(fabs(run_mean(&r, OBS_LENGTH_ERROR, 0)) < 0.01);
    ck_assert(r.stat[OBS_AREA_ERROR][0].max_abs < 0.02 && r.stat[OBS_LENGTH_ERROR][0].max_abs < 0.02);
    ck_assert(r.rec.leaks_max == 0);
    ck_assert(r.rec.scatter_events > 20000);
    ck_assert(r.rec.momentum_residual < 1e-10);
    ck_assert(r.rec.particles_end == r.rec.particles_start);
    sim_destroy(&sim);
}
END_TEST

/* The vesicle demo in shear on one rank and on two: the same statistics. */
START_TEST(one_and_two_ranks_agree_with_a_vesicle)
{
    static const char DEMO[] =
        "[box]\ncells_x = 32\ncells_y = 16\n[solvent]\ndt = 0.015\n"
        "[vesicle]\nradius = 3\nbeads = 96\nsubsteps = 16\narea_stiffness = 0.006\n"
        "[run]\nsteps = 120000\nsample_every = 100\ndiscard = 0.2\noutput = none\n";
    int rank;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm self;
    MPI_Comm_split(MPI_COMM_WORLD, rank == 0 ? 0 : MPI_UNDEFINED, 0, &self);
    mpc_scene sc = test_scene(DEMO, NULL);
    test_run one = {0}, two;
    if (rank == 0) {
        mpc_sim *sim = sim_create((mpc_comm[]){comm_of(self)}, &sc, DEMO, 0, NULL, 0, NULL);
        one = test_run_sim(sim);
        sim_destroy(&sim);
        MPI_Comm_free(&self);
    }
    MPI_Bcast(&one, (int)sizeof one, MPI_BYTE, 0, MPI_COMM_WORLD);
    char *over[] = {"run.seed=2", NULL};
    mpc_scene sc2 = test_scene(DEMO, over);
    mpc_sim *sim = sim_create((mpc_comm[]){comm_of(MPI_COMM_WORLD)}, &sc2, DEMO, 0, NULL, 0, NULL);
    two = test_run_sim(sim);
    sim_destroy(&sim);
    double dA = fabs(run_mean(&one, OBS_ASPHERICITY, 0) - run_mean(&two, OBS_ASPHERICITY, 0)), eA = hypot(run_error(&one, OBS_ASPHERICITY, 0), run_error(&two, OBS_ASPHERICITY, 0));
    double dT = fabs(run_mean(&one, OBS_INCLINATION, 0) - run_mean(&two, OBS_INCLINATION, 0)), eT = hypot(run_error(&one, OBS_INCLINATION, 0), run_error(&two, OBS_INCLINATION, 0));
    if (rank == 0)
        printf("1 rank: A %.4f +- %.4f, Theta %.4f +- %.4f, kT_m %.4f; 2 ranks: A %.4f +- %.4f, Theta "
               "%.4f +- %.4f, kT_m %.4f\n",
               run_mean(&one, OBS_ASPHERICITY, 0), run_error(&one, OBS_ASPHERICITY, 0), run_mean(&one, OBS_INCLINATION, 0), run_error(&one, OBS_INCLINATION, 0), run_mean(&one, OBS_MEMBRANE_TEMPERATURE, 0),
               run_mean(&two, OBS_ASPHERICITY, 0), run_error(&two, OBS_ASPHERICITY, 0), run_mean(&two, OBS_INCLINATION, 0), run_error(&two, OBS_INCLINATION, 0), run_mean(&two, OBS_MEMBRANE_TEMPERATURE, 0));
    ck_assert(one.rec.leaks_max == 0 && two.rec.leaks_max == 0);
    ck_assert(one.rec.particles_end == one.rec.particles_start && two.rec.particles_end == two.rec.particles_start);
    ck_assert_msg(dA < 3 * eA, "asphericity differs by %.1f sigma", dA / eA);
    ck_assert_msg(dT < 3 * eT, "inclination differs by %.1f sigma", dT / eT);
    /* sharp enough to see a real difference: at 60000 steps the runs quoted 0.032 and 0.047 on Theta
     * with one random stream and 0.051 and 0.064 with the next (0.057 and 0.082 combined), so the
     * runs are twice as long: about 0.04-0.06 combined */
    ck_assert_msg(eT < 0.08 && eA < 0.02, "combined errors: Theta %.3f, A %.4f", eT, eA);
    ck_assert(fabs(run_mean(&one, OBS_MEMBRANE_TEMPERATURE, 0) - run_mean(&two, OBS_MEMBRANE_TEMPERATURE, 0)) < 0.05);
}
END_TEST

/* Hard cases stay numerically stable: a heavy (lambda = 15) and a light (lambda = 0.1) inner fluid,
 * the stiffest membrane of the paper (kappa/(kT R0) = 164.5, dt from the Mach number) and a vesicle
 * started close to a wall. Each must end with finite observables, the bead temperature bounded, the
 * area held and no particle lost. */
static void check_hard_case(const char *label, char *const *over)
{
    static const char SMALL[] =
        "[box]\ncells_x = 32\ncells_y = 16\n[solvent]\ndt = 0.015\n"
        "[vesicle]\nradius = 3\nbeads = 96\nsubsteps = 16\narea_stiffness = 0.2\ndisk_radius = 1.5\n"
        "[run]\nsteps = 6000\nsample_every = 100\ndiscard = 0\noutput = none\n";
    mpc_scene sc = test_scene(SMALL, over);
    mpc_sim *sim = sim_create((mpc_comm[]){comm_of(MPI_COMM_WORLD)}, &sc, SMALL, 0, NULL, 0, NULL);
    test_run r = test_run_sim(sim);
    sim_destroy(&sim);
    if (rank0())
        printf("hard case %-22s dt %.4g: A %.4f, Theta %.4f, y_cm %.3f, kT_m %.3f, <S/S0-1> %+.3f "
               "(max %.3f), leaks %lld\n",
               label, sc.derived.dt, run_mean(&r, OBS_ASPHERICITY, 0), run_mean(&r, OBS_INCLINATION, 0), run_mean(&r, OBS_CENTER_OF_MASS, 1), run_mean(&r, OBS_MEMBRANE_TEMPERATURE, 0), run_mean(&r, OBS_AREA_ERROR, 0),
               r.stat[OBS_AREA_ERROR][0].max_abs, r.rec.leaks_max);
    ck_assert_msg(isfinite(run_mean(&r, OBS_ASPHERICITY, 0)) && isfinite(run_mean(&r, OBS_INCLINATION, 0)) && isfinite(run_mean(&r, OBS_VISCOSITY, 0)) && isfinite(run_mean(&r, OBS_CENTER_OF_MASS, 1)),
                  "%s: non-finite observables", label);
    ck_assert_msg(run_mean(&r, OBS_MEMBRANE_TEMPERATURE, 0) < 1.5, "%s: membrane temperature %g", label, run_mean(&r, OBS_MEMBRANE_TEMPERATURE, 0));
    ck_assert_msg(fabs(run_mean(&r, OBS_AREA_ERROR, 0)) < 0.02 && r.stat[OBS_AREA_ERROR][0].max_abs < 0.10, "%s: area off by %g (max %g)",
                  label, run_mean(&r, OBS_AREA_ERROR, 0), r.stat[OBS_AREA_ERROR][0].max_abs);
    ck_assert(run_mean(&r, OBS_CENTER_OF_MASS, 1) > 0 && run_mean(&r, OBS_CENTER_OF_MASS, 1) < sc.cells_y);
    ck_assert(r.rec.particles_end == r.rec.particles_start);
    ck_assert(r.rec.momentum_residual < 1e-9);
}

START_TEST(hard_cases_stay_stable)
{
    check_hard_case("lambda = 15", (char *[]){"vesicle.viscosity_contrast=15", NULL});
    check_hard_case("lambda = 0.1", (char *[]){"vesicle.viscosity_contrast=0.1", NULL});
    check_hard_case("kappa/(kT R0) = 164.5", (char *[]){"vesicle.bending=164.5", "solvent.mach=0.2",
                                                       "vesicle.substeps=64", NULL});
    check_hard_case("near the wall", (char *[]){"vesicle.y0=3.2", NULL});
}
END_TEST

/* A deliberately leaky scene: the vesicle demo (input/vesicle_demo.ini) at dt = 0.05, three times its
 * step, at the paper's r_v = r0. The paper's trigger (vesicle.coupling = paper) lets particles
 * through here (net leaks growing through the run, see docs/limitations.md); the default normal
 * coupling must hold every particle on its side over 6000 steps. */
START_TEST(leaky_scene_holds_with_the_normal_coupling)
{
    static const char LEAKY[] =
        "[box]\ncells_x = 32\ncells_y = 16\n[solvent]\ndensity = 10\ndt = 0.05\n"
        "[vesicle]\nradius = 3\nbeads = 96\nreduced_area = 0.8\nbending = 6.58\nsubsteps = 16\n"
        "area_stiffness = 0.05\naccept_limits = true\n"
        "[run]\nsteps = 6000\nsample_every = 10\ndiscard = 0\noutput = none\n";
    mpc_scene sc = test_scene(LEAKY, NULL);
    ck_assert_int_eq(sc.coupling, 1); /* the default: normal */
    mpc_sim *sim = sim_create((mpc_comm[]){comm_of(MPI_COMM_WORLD)}, &sc, LEAKY, 0, NULL, 0, NULL);
    test_run r = test_run_sim(sim);
    sim_destroy(&sim);
    if (rank0())
        printf("leaky scene (dt 0.05, r_v = r0), normal coupling, %ld steps: leaks %lld (largest at a "
               "sample), kT_m %.3f, %lld scattering events, residual %.1e\n",
               sc.steps, r.rec.leaks_max, run_mean(&r, OBS_MEMBRANE_TEMPERATURE, 0), r.rec.scatter_events, r.rec.momentum_residual);
    ck_assert(r.rec.leaks_max == 0);
    ck_assert(r.rec.particles_end == r.rec.particles_start);
    ck_assert(r.rec.momentum_residual < 1e-10);
}
END_TEST

/* The owner's gather and scatter of variable-length pieces (the near particles' trip): rank r
 * sends r + 1 values (none from a rank with r % 3 == 2, like a rank far from the vesicle), the
 * root gets them in rank order; the root sends rank r 2 r + 1 values back. */
START_TEST(gather_and_scatter_round_trip)
{
    mpc_comm c = comm_of(MPI_COMM_WORLD);
    const int root = c.size - 1;
    size_t n = c.rank % 3 == 2 ? 0 : (size_t)c.rank + 1, cap = 0, rcap = 0;
    double mine[64], *all = NULL, *got = NULL;
    for (size_t k = 0; k < n; k++)
        mine[k] = 100 * c.rank + (double)k;
    size_t total = comm_gather_doubles(&c, mine, n, root, &all, &cap);
    size_t counts[64] = {0};
    double out[4096];
    if (c.rank == root) {
        size_t at = 0;
        for (int r = 0; r < c.size; r++)
            for (size_t k = 0; k < (r % 3 == 2 ? 0 : (size_t)r + 1); k++, at++)
                ck_assert(all[at] == 100 * r + (double)k);
        ck_assert_uint_eq(total, at);
        at = 0;
        for (int r = 0; r < c.size; r++) {
            counts[r] = 2 * (size_t)r + 1;
            for (size_t k = 0; k < counts[r]; k++)
                out[at++] = -1000.0 * r - (double)k;
        }
    } else
        ck_assert_uint_eq(total, 0);
    size_t back = comm_scatter_doubles(&c, out, counts, root, &got, &rcap);
    ck_assert_uint_eq(back, 2 * (size_t)c.rank + 1);
    for (size_t k = 0; k < back; k++)
        ck_assert(got[k] == -1000.0 * c.rank - (double)k);
    free(all);
    free(got);
}
END_TEST

int main(int argc, char **argv)
{
    MPI_Init(&argc, &argv);
    Suite *s = suite_create("vesicle");
    /* one case each, so that CK_RUN_CASE=hard (for example) runs one alone */
    const char *names[] = {"spectrum", "heating", "paper", "ranks", "hard", "leaky", "gather"};
    const TTest *tests[] = {equilibrium_spectrum_in_solvent, paper_coupling_runs_hot,
                            paper_case_holds_area_length_and_membrane,
                            one_and_two_ranks_agree_with_a_vesicle, hard_cases_stay_stable,
                            leaky_scene_holds_with_the_normal_coupling, gather_and_scatter_round_trip};
    for (int k = 0; k < 7; k++) {
        TCase *tc = tcase_create(names[k]);
        tcase_set_timeout(tc, 900);
        tcase_add_test(tc, tests[k]);
        suite_add_tcase(s, tc);
    }
    return mpitest_run(s);
}
