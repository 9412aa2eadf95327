/* Statistical checks of the collision against exact and molecular-chaos results, in a periodic box
 * (no walls) built from the kernels alone:
 *  - one-collision velocity retention <v'.v>/<v.v>, exact at any dt for Poisson occupancy;
 *  - self-diffusion at dt = 1 (mean free path = a), where molecular chaos holds.
 * Tolerances come from each run's own scatter between independent repetitions. */
#include <check.h>
#include <gsl/gsl_randist.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cells.h"
#include "collide.h"
#include "mpitest.h"
#include "stats.h"
#include "stream.h"
#include "theory.h"

static void fill(mpc_solvent *s, gsl_rng *r, double n, int lx, int ly)
{
    s->n = 0;
    size_t count = (size_t)(n * lx * ly);
    for (size_t i = 0; i < count; i++)
        solvent_append(s, lx * gsl_rng_uniform(r), ly * gsl_rng_uniform(r), gsl_ran_gaussian(r, 1),
                       gsl_ran_gaussian(r, 1), 0);
}

/* Reorders a per-particle array the way the last cells_bin reordered the particles: the sort is
 * stable, so particle i went to the next free slot of its cell c->cell[i]. */
static void follow_sort(const mpc_cells *c, size_t n, double *a, double *tmp)
{
    size_t *next = malloc((c->ncells + 1) * sizeof *next);
    ck_assert(next);
    memcpy(next, c->start, (c->ncells + 1) * sizeof *next);
    for (size_t i = 0; i < n; i++)
        tmp[next[c->cell[i]]++] = a[i];
    memcpy(a, tmp, n * sizeof *a);
    free(next);
}

static void check_retention(double n, int angular)
{
    enum { L = 64, REPS = 64 };
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, 11 + (unsigned long)(10 * n) + angular);
    mpc_geometry geo = {.lx = L, .ly = L, .walls = 0};
    mpc_solvent s;
    solvent_init(&s, (size_t)(n * L * L) + 16);
    mpc_cells c;
    cells_init(&c, &geo, 0, L);
    mpc_collision rule = {.angular = angular, .kT = 1, .density = n};
    mpc_cell_scratch w = {0};
    double R[REPS];
    for (int k = 0; k < REPS; k++) {
        fill(&s, r, n, L, L);
        double *vx0 = malloc(s.n * sizeof *vx0), *vy0 = malloc(s.n * sizeof *vy0);
        double *tmp = malloc(s.n * sizeof *tmp);
        for (size_t i = 0; i < s.n; i++) {
            vx0[i] = s.vx[i];
            vy0[i] = s.vy[i];
        }
        cells_bin(&c, &s, &geo, gsl_rng_uniform(r) - 0.5, gsl_rng_uniform(r) - 0.5, NULL);
        follow_sort(&c, s.n, vx0, tmp);
        follow_sort(&c, s.n, vy0, tmp);
        collide_solvent(&s, &c, &geo, &rule, r, &w, &(mpc_wall_momentum){{0, 0}, {0, 0}}, NULL, NULL, NULL);
        double num = 0, den = 0;
        for (size_t i = 0; i < s.n; i++) {
            num += s.vx[i] * vx0[i] + s.vy[i] * vy0[i];
            den += vx0[i] * vx0[i] + vy0[i] * vy0[i];
        }
        R[k] = num / den;
        free(tmp);
        free(vx0);
        free(vy0);
    }
    double mean = stats_mean(R, REPS), err = stats_block_error_level(R, REPS, 0);
    double want = theory_retention(n, angular);
    printf("retention %s n = %g: %.5f +- %.5f, theory %.5f (%+.2f sigma)\n", angular ? "AT+a" : "AT-a",
           n, mean, err, want, (mean - want) / err);
    ck_assert_msg(fabs(mean - want) < 4 * err + 1e-4, "retention %g +- %g, theory %g", mean, err, want);
    ck_assert(err < 0.01 * want); /* the check must be sharp enough to see a 1 % error */
    cell_scratch_destroy(&w);
    cells_destroy(&c);
    solvent_destroy(&s);
    gsl_rng_free(r);
}

START_TEST(retention_at_plus_a) { check_retention(10, 1); check_retention(3, 1); }
END_TEST
START_TEST(retention_at_minus_a) { check_retention(10, 0); check_retention(3, 0); }
END_TEST

START_TEST(self_diffusion_matches_molecular_chaos)
{
    enum { L = 64, K1 = 10, K2 = 40, REPS = 4 };
    const double n = 10, dt = 1;
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, 99);
    mpc_geometry geo = {.lx = L, .ly = L, .walls = 0};
    mpc_solvent s;
    solvent_init(&s, (size_t)(n * L * L) + 16);
    mpc_cells c;
    cells_init(&c, &geo, 0, L);
    mpc_collision rule = {.angular = 1, .kT = 1, .density = n};
    mpc_cell_scratch w = {0};
    double D[REPS];
    for (int k = 0; k < REPS; k++) {
        fill(&s, r, n, L, L);
        double *dx = calloc(s.n, sizeof *dx), *dy = calloc(s.n, sizeof *dy), msd1 = 0;
        double *tmp = malloc(s.n * sizeof *tmp);
        for (int step = 1; step <= K2; step++) {
            for (size_t i = 0; i < s.n; i++) {
                dx[i] += s.vx[i] * dt;
                dy[i] += s.vy[i] * dt;
            }
            stream_solvent(&s, &geo, dt, &(mpc_wall_momentum){{0, 0}, {0, 0}});
            cells_bin(&c, &s, &geo, gsl_rng_uniform(r) - 0.5, gsl_rng_uniform(r) - 0.5, NULL);
            follow_sort(&c, s.n, dx, tmp);
            follow_sort(&c, s.n, dy, tmp);
            collide_solvent(&s, &c, &geo, &rule, r, &w, &(mpc_wall_momentum){{0, 0}, {0, 0}}, NULL, NULL, NULL);
            if (step == K1) {
                for (size_t i = 0; i < s.n; i++)
                    msd1 += dx[i] * dx[i] + dy[i] * dy[i];
                msd1 /= (double)s.n;
            }
        }
        double msd2 = 0;
        for (size_t i = 0; i < s.n; i++)
            msd2 += dx[i] * dx[i] + dy[i] * dy[i];
        msd2 /= (double)s.n;
        D[k] = (msd2 - msd1) / (4.0 * (K2 - K1) * dt);
        free(tmp);
        free(dx);
        free(dy);
    }
    double mean = stats_mean(D, REPS), err = stats_block_error_level(D, REPS, 0);
    double want = theory_diffusion(n, dt, 1, 1);
    printf("self-diffusion AT+a n = 10 dt = 1: D = %.4f +- %.4f, theory %.4f (%+.2f%%)\n", mean, err,
           want, 100 * (mean / want - 1));
    ck_assert_msg(fabs(mean / want - 1) < 0.03, "D = %g, theory %g", mean, want);
    ck_assert(err < 0.01 * want);
    cell_scratch_destroy(&w);
    cells_destroy(&c);
    solvent_destroy(&s);
    gsl_rng_free(r);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("transport");
    TCase *tc = tcase_create("transport");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, retention_at_plus_a);
    tcase_add_test(tc, retention_at_minus_a);
    tcase_add_test(tc, self_diffusion_matches_molecular_chaos);
    suite_add_tcase(s, tc);
    return unittest_run(s);
}
