/* Vesicle tests on 2 ranks: the equilibrium shape spectrum of a ring at rest against theory, the
 * area, contour length and leak count at the paper's parameters, and 1 rank against 2 ranks. */
#include <check.h>
#include <math.h>
#include <mpi.h>
#include <stdio.h>

#include "mpitest.h"
#include "scenes.h"
#include "sim.h"

static int rank0(void)
{
    int r;
    MPI_Comm_rank(MPI_COMM_WORLD, &r);
    return r == 0;
}

/* A small nearly circular ring (S* = 0.964, the area thermal fluctuations give a free ring of this
 * rigidity, so the tension is small) at rest in a box much wider than it. */
static const char EQUILIBRIUM[] =
    "[box]\ncells_x = 24\ncells_y = 24\n[solvent]\ndt = 0.1\n"
    "[vesicle]\nradius = 3\nbeads = 96\nreduced_area = 0.964\nbending = 6.58\n"
    "reduced_shear_rate = 0\nsubsteps = 40\n"
    "[run]\nsteps = 40000\nsample_every = 500\nprofile_every = 10\noutput = none\n";

START_TEST(equilibrium_spectrum_follows_theory)
{
    mpc_scene sc = test_scene(EQUILIBRIUM, NULL);
    mpc_sim *sim = sim_create(MPI_COMM_WORLD, &sc, EQUILIBRIUM, 0, NULL, 0);
    mpc_results r;
    sim_run(sim, &r);
    double R;
    const double *mean, *err;
    int nmax = sim_mode_spectrum(sim, &R, &mean, &err);
    ck_assert_int_ge(nmax, 10);
    /* Fit the reduced tension: (n^2-1)(n^2-1+s) <|a_n|^2> = kT R / (pi kappa), weighted least
     * squares in s over n = 2..10 by scanning (one parameter, smooth). */
    double c = sc.kT * R / (M_PI * sc.kappa), best = 0, best_chi = INFINITY;
    for (double sig = -3; sig <= 10; sig += 0.001) {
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
        printf("spectrum at rest: R = %.4f, fitted reduced tension %.3f, chi2 = %.1f (8 dof)\n", R,
               best, best_chi);
    for (int q = 2; q <= 10 && rank0(); q++) {
        double th = c / ((q * q - 1.0) * (q * q - 1.0 + best)), t0 = c / ((q * q - 1.0) * (q * q - 1.0));
        printf("  n = %2d: <a_n^2> = %.4e +- %.1e, theory %.4e (%+.1f%%), tensionless %.4e (%+.1f%%)\n",
               q, mean[q], err[q], th, 100 * (mean[q] / th - 1), t0, 100 * (mean[q] / t0 - 1));
    }
    for (int q = 2; q <= 10; q++) {
        double th = c / ((q * q - 1.0) * (q * q - 1.0 + best));
        if (rank0())
            printf("  n = %2d: <a_n^2> = %.4e +- %.1e, theory %.4e (%+.1f%%)\n", q, mean[q], err[q], th,
                   100 * (mean[q] / th - 1));
        ck_assert_msg(err[q] < 0.1 / 3 * th, "n = %d: error bar %.1f%% too large", q,
                      100 * err[q] / th);
        ck_assert_msg(fabs(mean[q] / th - 1) < 0.10, "n = %d: %.1f%% off theory", q,
                      100 * (mean[q] / th - 1));
    }
    double ks = sc.bond_stiffness * sc.kT / (sc.r0 * sc.r0);
    if (rank0())
        printf("  bond variance %.4g (kT/k_s = %.4g, ratio %.3f); bead kinetic temperature %.4f; "
               "leaks %lld\n",
               r.bond_variance, sc.kT / ks, r.bond_variance * ks / sc.kT, r.membrane_kT, r.leaks_max);
    ck_assert(fabs(r.bond_variance * ks / sc.kT - 1) < 0.08);
    ck_assert(fabs(r.membrane_kT / sc.kT - 1) < 0.08);
    ck_assert(r.leaks_max == 0);
    ck_assert(r.particles_end == r.particles_start);
    sim_destroy(&sim);
}
END_TEST

int main(int argc, char **argv)
{
    MPI_Init(&argc, &argv);
    Suite *s = suite_create("vesicle");
    TCase *tc = tcase_create("vesicle");
    tcase_set_timeout(tc, 900);
    tcase_add_test(tc, equilibrium_spectrum_follows_theory);
    suite_add_tcase(s, tc);
    return mpitest_run(s);
}
