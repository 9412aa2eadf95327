/* The stresslet of a ring at rest (issue 9): walls still, zero shear rate, <S_xy> = 0 within its own
 * block error.
 *
 * At rest the system is symmetric under x -> -x, which flips the sign of S_xy, so <S_xy> = 0 exactly
 * however the membrane fluctuates. What a real bug does: a wrong sign of a whole term or of the
 * contour orientation leaves <S_xy> = 0 here (each term is odd under the reflection; those bugs are
 * caught under shear, tests/eta_agreement.sh), but any leak of an even quantity into S_xy gives a
 * systematic offset: a diagonal component (x F_x or y F_y: a quarter of the ring's tension virial
 * -Sum r.F, about +12 here; m v_x^2: -(N_p - 1) kT = -95), a non-symmetric index mix-up, positions
 * taken about the box origin while a force with a net sum enters, or the kinetic term taken in the
 * lab frame with a drifting ring. Checked once by hand: with y F_y in place of y F_x in
 * src/stresslet.c this test gives <S_xy> = 11.8 +- 2.4 (+4.9 error bars) and fails.
 *
 * The scene is the channel of tests/eta_agreement.sh (14 x 10, dt = 0.008) with its ring (R0 = 3,
 * 96 beads) nearly circular (S* = 0.99) at lambda = 4, so that the contour term is in (weight
 * eta_in - eta_out = 3 eta_out), and the shear rate zero. S* = 0.99 because an elongated ring at
 * rest (S* = 0.8) turns slowly between orientations, and S_xy ~ sin 2 theta with it: the block error
 * then comes from a few slow turns and is not to be trusted (one run of 100 k steps at S* = 0.8
 * gave +3.3 of its error bars). 200 k steps, about 40 s of one core: measured -0.24 +- 2.2.
 * Power: sheared (gamma_dot* = 3.4, S* = 0.8) the same ring gives <S_xy> = 35 +- 1.6 at lambda = 1
 * and 75 +- 4 at lambda = 4; the error bar here must be below 3.5, so an offset above 10.5 (14 % of
 * the sheared lambda = 4 signal, 30 % of the lambda = 1 one) fails. */
#include <check.h>
#include <math.h>
#include <mpi.h>
#include <stdio.h>

#include "comm.h"

#include "mpitest.h"
#include "scenes.h"
#include "sim.h"

static const char REST[] =
    "[box]\ncells_x = 14\ncells_y = 10\n[solvent]\ndensity = 10\ndt = 0.008\n"
    "[vesicle]\nradius = 3\nbeads = 96\nreduced_area = 0.99\nviscosity_contrast = 4\n"
    "bending = 6.58\nsubsteps = 10\narea_stiffness = 0.05\nreduced_shear_rate = 0\n"
    "[run]\nsteps = 200000\nsample_every = 200\noutput = none\n";

START_TEST(stresslet_vanishes_at_rest)
{
    mpc_scene sc = test_scene(REST, NULL);
    ck_assert(sc.derived.wall_velocity == 0);
    mpc_sim *sim = sim_create((mpc_comm[]){comm_of(MPI_COMM_WORLD)}, &sc, REST, 0, NULL, 0, NULL);
    mpc_run_record r;
    sim_run(sim, &r);
    mpc_obs_stat st = sim_stat(sim, OBS_STRESSLET, 0);
    double mean = st.mean, err = obs_whole_error(st);
    int rank;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    if (rank == 0)
        printf("ring at rest, lambda = 4, %ld steps: <S_xy> = %.3f +- %.3f (%+.2f sigma); leaks %lld\n",
               sc.steps, mean, err, mean / err, r.leaks_max);
    ck_assert_msg(err > 0 && err < 3.5, "error bar %g: no power", err);
    ck_assert_msg(fabs(mean) < 3 * err, "<S_xy> = %g +- %g at rest", mean,
                  err);
    ck_assert(r.leaks_max == 0);
    ck_assert(r.particles_end == r.particles_start);
    sim_destroy(&sim);
}
END_TEST

int main(int argc, char **argv)
{
    MPI_Init(&argc, &argv);
    Suite *s = suite_create("stresslet_rest");
    TCase *tc = tcase_create("rest");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, stresslet_vanishes_at_rest);
    suite_add_tcase(s, tc);
    return mpitest_run(s);
}
