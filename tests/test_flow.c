/* Flow tests on 2 ranks: Couette profile and wall stresses, the wall-stress viscosity at three time
 * steps against the paper's formula and AT-a's at one against its own, the Poiseuille viscosity against the wall-stress one, and 1 rank
 * against 2 ranks. Run lengths are chosen so that each statistical error bar is at most a third of
 * its tolerance; each check asserts that too, so that a noisy check cannot pass by luck. */
#include <check.h>
#include <math.h>
#include <mpi.h>
#include <stdio.h>

#include "mpitest.h"
#include "runs.h"
#include "scenes.h"
#include "sim.h"

static const char CHANNEL[] = "[box]\ncells_x = 40\ncells_y = 20\n[solvent]\ndt = 1\n"
                              "[walls]\nvelocity = 0.3\n"
                              "[run]\nsteps = 20000\nsample_every = 50\noutput = none\n";

static int rank0(void)
{
    int r;
    MPI_Comm_rank(MPI_COMM_WORLD, &r);
    return r == 0;
}

static test_run run(MPI_Comm comm, const char *text, char *const *over)
{
    mpc_scene sc = test_scene(text, over);
    mpc_sim *sim = sim_create((mpc_comm[]){comm_of(comm)}, &sc, text, 0, NULL, 0, NULL);
    test_run r = test_run_sim(sim);
    sim_destroy(&sim);
    ck_assert(r.rec.particles_end == r.rec.particles_start);
    return r;
}

/* The long Couette run at dt = 1, shared by the tests that need it (Check runs them in one process). */
static test_run couette_dt1(void)
{
    static int done = 0;
    static test_run r;
    char *over[] = {"box.cells_x=80", "run.steps=40000", NULL};
    if (!done)
        r = run(MPI_COMM_WORLD, CHANNEL, over);
    done = 1;
    return r;
}

/* Couette flow at dt = 1 (fast to converge): bulk slope and the two wall stresses. */
START_TEST(couette_profile_and_wall_stresses)
{
    test_run r = couette_dt1();
    if (rank0())
        printf("couette dt=1: slope ratio %.4f +- %.4f; stress bottom %.5f +- %.5f top %.5f +- %.5f\n",
               run_mean(&r, OBS_PROFILE_SLOPE, 0), run_error(&r, OBS_PROFILE_SLOPE, 0), run_mean(&r, OBS_WALL_STRESS, 0), run_error(&r, OBS_WALL_STRESS, 0), run_mean(&r, OBS_WALL_STRESS, 1),
               run_error(&r, OBS_WALL_STRESS, 1));
    ck_assert(run_error(&r, OBS_PROFILE_SLOPE, 0) < 0.01);
    ck_assert_msg(fabs(run_mean(&r, OBS_PROFILE_SLOPE, 0) - 1) < 0.03, "slope ratio %g", run_mean(&r, OBS_PROFILE_SLOPE, 0));
    double diff = fabs(run_mean(&r, OBS_WALL_STRESS, 0) - run_mean(&r, OBS_WALL_STRESS, 1)) / (0.5 * (run_mean(&r, OBS_WALL_STRESS, 0) + run_mean(&r, OBS_WALL_STRESS, 1)));
    ck_assert(hypot(run_error(&r, OBS_WALL_STRESS, 0), run_error(&r, OBS_WALL_STRESS, 1)) < 0.01 * run_mean(&r, OBS_WALL_STRESS, 0));
    ck_assert_msg(diff < 0.03, "wall stresses differ by %.2f%%", 100 * diff);
}
END_TEST

static void check_viscosity(const char *dt, const char *cells_x, const char *cells_y,
                            const char *steps, const test_run *given, const char *rule)
{
    char a[64], b[64], c[64], d[64], e[64];
    snprintf(a, sizeof a, "solvent.dt=%s", dt);
    snprintf(b, sizeof b, "box.cells_x=%s", cells_x);
    snprintf(c, sizeof c, "box.cells_y=%s", cells_y);
    snprintf(d, sizeof d, "run.steps=%s", steps);
    snprintf(e, sizeof e, "solvent.collision=%s", rule);
    char *over[] = {a, b, c, d, e, NULL};
    mpc_scene sc = test_scene(CHANNEL, over);
    test_run r = given ? *given : run(MPI_COMM_WORLD, CHANNEL, over);
    double dev = run_mean(&r, OBS_VISCOSITY_BULK, 0) / sc.derived.eta_formula - 1, rel = run_error(&r, OBS_VISCOSITY_BULK, 0) / sc.derived.eta_formula;
    if (rank0())
        printf("viscosity %s dt=%s: eta %.4f +- %.4f (nominal shear rate %.4f, slip %.2f%%), formula "
               "%.4f, deviation %+.2f%% +- %.2f%%\n",
               rule, dt, run_mean(&r, OBS_VISCOSITY_BULK, 0), run_error(&r, OBS_VISCOSITY_BULK, 0), run_mean(&r, OBS_VISCOSITY, 0), 100 * (1 - run_mean(&r, OBS_PROFILE_SLOPE, 0)), sc.derived.eta_formula,
               100 * dev, 100 * rel);
    ck_assert_msg(rel < 0.08 / 3, "error bar %.2f%% too large for the 8%% check", 100 * rel);
    ck_assert_msg(fabs(dev) < 0.08, "eta %.4f deviates %.2f%% from the formula %.4f", run_mean(&r, OBS_VISCOSITY_BULK, 0),
                  100 * dev, sc.derived.eta_formula);
}

START_TEST(viscosity_dt_1)
{
    test_run r = couette_dt1();
    check_viscosity("1", "80", "20", "40000", &r, "at+a");
}
END_TEST
START_TEST(viscosity_dt_0_1) { check_viscosity("0.1", "80", "10", "40000", NULL, "at+a"); }
END_TEST
START_TEST(viscosity_dt_0_02) { check_viscosity("0.02", "100", "10", "60000", NULL, "at+a"); }
END_TEST
/* AT-a against its own formula (about twice AT+a's at this dt). */
START_TEST(viscosity_at_minus_a_dt_0_1) { check_viscosity("0.1", "80", "10", "40000", NULL, "at-a"); }
END_TEST

/* Poiseuille flow between resting walls: eta from the parabola's curvature against the wall-stress
 * eta of the same solvent. */
START_TEST(poiseuille_matches_wall_stress_viscosity)
{
    test_run couette = couette_dt1();
    char *over[] = {"walls.velocity=0", "solvent.body_force=0.004", "box.cells_x=80",
                    "run.steps=40000", NULL};
    test_run pois = run(MPI_COMM_WORLD, CHANNEL, over);
    double dev = run_mean(&pois, OBS_POISEUILLE_VISCOSITY, 0) / run_mean(&couette, OBS_VISCOSITY_BULK, 0) - 1;
    double err = hypot(run_error(&pois, OBS_POISEUILLE_VISCOSITY, 0) / run_mean(&pois, OBS_POISEUILLE_VISCOSITY, 0),
                       run_error(&couette, OBS_VISCOSITY_BULK, 0) / run_mean(&couette, OBS_VISCOSITY_BULK, 0));
    if (rank0())
        printf("poiseuille dt=1: eta %.4f +- %.4f vs wall stress %.4f +- %.4f: %+.2f%% +- %.2f%%\n",
               run_mean(&pois, OBS_POISEUILLE_VISCOSITY, 0), run_error(&pois, OBS_POISEUILLE_VISCOSITY, 0), run_mean(&couette, OBS_VISCOSITY_BULK, 0), run_error(&couette, OBS_VISCOSITY_BULK, 0),
               100 * dev, 100 * err);
    ck_assert(err < 0.01);
    ck_assert_msg(fabs(dev) < 0.03, "Poiseuille and wall-stress eta differ by %.2f%%", 100 * dev);
    /* Momentum balance: each resting wall carries half the body force on the channel, rho g L_y / 2. */
    double half = 10 * 0.004 * 20 / 2.0;
    ck_assert_msg(fabs(run_mean(&pois, OBS_WALL_STRESS, 0) - half) < 4 * run_error(&pois, OBS_WALL_STRESS, 0) + 1e-3 * half &&
                      fabs(-run_mean(&pois, OBS_WALL_STRESS, 1) - half) < 4 * run_error(&pois, OBS_WALL_STRESS, 1) + 1e-3 * half,
                  "wall stresses %g, %g, expected +-%g", run_mean(&pois, OBS_WALL_STRESS, 0), run_mean(&pois, OBS_WALL_STRESS, 1), half);
}
END_TEST

/* The same scene on one rank (rank 0 alone) and on both ranks. */
START_TEST(one_and_two_ranks_agree)
{
    int rank;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm self;
    MPI_Comm_split(MPI_COMM_WORLD, rank == 0 ? 0 : MPI_UNDEFINED, 0, &self);
    char *over[] = {"run.seed=17", NULL};
    test_run one = {0};
    if (rank == 0) {
        one = run(self, CHANNEL, over);
        MPI_Comm_free(&self);
    }
    MPI_Bcast(&one, (int)sizeof one, MPI_BYTE, 0, MPI_COMM_WORLD);
    test_run two = run(MPI_COMM_WORLD, CHANNEL, NULL);
    double diff = fabs(run_mean(&one, OBS_VISCOSITY, 0) - run_mean(&two, OBS_VISCOSITY, 0)), err = hypot(run_error(&one, OBS_VISCOSITY, 0), run_error(&two, OBS_VISCOSITY, 0));
    if (rank == 0)
        printf("1 rank: eta %.4f +- %.4f; 2 ranks: eta %.4f +- %.4f (%.1f sigma)\n", run_mean(&one, OBS_VISCOSITY, 0),
               run_error(&one, OBS_VISCOSITY, 0), run_mean(&two, OBS_VISCOSITY, 0), run_error(&two, OBS_VISCOSITY, 0), diff / err);
    ck_assert(err < 0.01 * run_mean(&two, OBS_VISCOSITY, 0));
    ck_assert_msg(diff < 3 * err, "1 and 2 ranks differ by %.1f sigma", diff / err);
    ck_assert(fabs(run_mean(&one, OBS_TEMPERATURE, 0) - run_mean(&two, OBS_TEMPERATURE, 0)) <
              3 * hypot(run_error(&one, OBS_TEMPERATURE, 0), run_error(&two, OBS_TEMPERATURE, 0)) + 1e-4);
}
END_TEST

int main(int argc, char **argv)
{
    MPI_Init(&argc, &argv);
    Suite *s = suite_create("flow");
    TCase *tc = tcase_create("flow");
    tcase_set_timeout(tc, 600);
    tcase_add_test(tc, couette_profile_and_wall_stresses);
    tcase_add_test(tc, viscosity_dt_1);
    tcase_add_test(tc, viscosity_dt_0_1);
    tcase_add_test(tc, viscosity_dt_0_02);
    tcase_add_test(tc, viscosity_at_minus_a_dt_0_1);
    tcase_add_test(tc, poiseuille_matches_wall_stress_viscosity);
    tcase_add_test(tc, one_and_two_ranks_agree);
    suite_add_tcase(s, tc);
    return mpitest_run(s);
}
