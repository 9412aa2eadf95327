/* Migration between slabs (2 or 3 ranks): every particle ends on the rank owning its shifted
 * column, none is lost or duplicated, and full runs conserve particles and balance momentum. */
#include <check.h>
#include <gsl/gsl_randist.h>
#include <math.h>
#include <mpi.h>

#include "cells.h"
#include "domain.h"
#include "mpitest.h"
#include "rng.h"
#include "scenes.h"
#include "sim.h"

START_TEST(particles_reach_their_owner_exactly_once)
{
    const int lx = 30;
    mpc_domain d;
    mpc_comm world = comm_world();
    char err[256];
    ck_assert_int_eq(domain_init(&d, &world, lx, 3, 0, err, sizeof err), 0);
    mpc_rng rng;
    rng_init(&rng, 5, d.rank);
    mpc_solvent s;
    solvent_init(&s, 16);
    /* Particles spread over this slab and half of each neighbour's; vx carries a unique id. */
    const int per_rank = 3000;
    for (int i = 0; i < per_rank; i++) {
        double x = d.col0 - 0.5 * d.ncols + 2.0 * d.ncols * gsl_rng_uniform(rng.local);
        solvent_append(&s, wrap_periodic(x, lx), 5 * gsl_rng_uniform(rng.local),
                       (double)(d.rank * per_rank + i), 0.0, d.rank % 2);
    }
    for (int round = 0; round < 20; round++) {
        double sx = gsl_rng_uniform(rng.shared) - 0.5;
        domain_migrate(&d, &s, sx, lx);
        double sums[3] = {(double)s.n, 0, 0}, tot[3];
        for (size_t i = 0; i < s.n; i++) {
            int col = cells_column(s.x[i], sx, lx);
            ck_assert_int_eq(domain_owner(&d, col), d.rank);
            sums[1] += s.vx[i];
            sums[2] += s.vx[i] * s.vx[i];
        }
        MPI_Allreduce(sums, tot, 3, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
        double N = (double)per_rank * d.size;
        ck_assert(tot[0] == N);
        ck_assert(tot[1] == N * (N - 1) / 2);
        ck_assert(tot[2] == (N - 1) * N * (2 * N - 1) / 6);
        /* move everything a little so that the next round migrates again */
        for (size_t i = 0; i < s.n; i++)
            s.x[i] = wrap_periodic(s.x[i] + 2.0 * (gsl_rng_uniform(rng.local) - 0.5), lx);
    }
    solvent_destroy(&s);
    rng_destroy(&rng);
    domain_destroy(&d);
}
END_TEST

static const char BULK[] = "[box]\ncells_x = 36\ncells_y = 12\n[solvent]\ndt = 1\n"
                           "[run]\nsteps = 400\nsample_every = 20\noutput = none\n";

START_TEST(periodic_run_conserves_particles_and_momentum)
{
    char *over[] = {"walls.enabled=false", NULL};
    mpc_scene sc = test_scene(BULK, over);
    mpc_sim *sim = sim_create((mpc_comm[]){comm_of(MPI_COMM_WORLD)}, &sc, BULK, 0, NULL, 0, NULL);
    mpc_run_record r;
    sim_run(sim, &r);
    ck_assert(r.particles_end == r.particles_start);
    ck_assert_msg(r.momentum_residual < 1e-10, "momentum drift %g", r.momentum_residual);
    sim_destroy(&sim);
}
END_TEST

START_TEST(channel_run_balances_momentum_with_the_walls)
{
    char *over[] = {"walls.velocity=0.2", "solvent.body_force=0.001", "solvent.dt=0.5", NULL};
    mpc_scene sc = test_scene(BULK, over);
    mpc_sim *sim = sim_create((mpc_comm[]){comm_of(MPI_COMM_WORLD)}, &sc, BULK, 0, NULL, 0, NULL);
    mpc_run_record r;
    sim_run(sim, &r);
    ck_assert(r.particles_end == r.particles_start);
    ck_assert_msg(r.momentum_residual < 1e-10, "momentum balance off by %g", r.momentum_residual);
    sim_destroy(&sim);
}
END_TEST

int main(int argc, char **argv)
{
    MPI_Init(&argc, &argv);
    Suite *s = suite_create("migrate");
    TCase *tc = tcase_create("migrate");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, particles_reach_their_owner_exactly_once);
    tcase_add_test(tc, periodic_run_conserves_particles_and_momentum);
    tcase_add_test(tc, channel_run_balances_momentum_with_the_walls);
    suite_add_tcase(s, tc);
    return mpitest_run(s);
}
