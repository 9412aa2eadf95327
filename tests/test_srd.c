/* The SRD rule: exact conservation of momentum and kinetic energy on hand-built cells (and that
 * angular momentum is not conserved), the rotation itself on a two-particle cell, the Maxwell-
 * Boltzmann scaling thermostat's temperature; and each rule's viscosity formula (SRD, AT-a, AT+a)
 * against eta measured in a small sheared channel built from the kernels alone (so it does not
 * depend on the driver). */
#include <check.h>
#include <gsl/gsl_randist.h>
#include <math.h>
#include <stdio.h>

#include "cells.h"
#include "collide.h"
#include "mpitest.h"
#include "stats.h"
#include "stream.h"
#include "theory.h"

#define MAXN 24

static mpc_collision srd_rule(double degrees, int thermostat, double kT)
{
    double a = degrees * M_PI / 180;
    return (mpc_collision){.srd = 1, .srd_thermostat = thermostat, .srd_cos = cos(a),
                           .srd_sin = sin(a), .kT = kT, .density = 10};
}

typedef struct {
    int n;
    double rx[MAXN], ry[MAXN], vx[MAXN], vy[MAXN];
    unsigned char sp[MAXN];
} cell;

static void random_cell(cell *c, gsl_rng *r, int n)
{
    c->n = n;
    for (int i = 0; i < n; i++) {
        c->rx[i] = gsl_rng_uniform(r);
        c->ry[i] = gsl_rng_uniform(r);
        c->vx[i] = 0.7 + gsl_ran_gaussian(r, 1.3);
        c->vy[i] = -0.4 + gsl_ran_gaussian(r, 0.8);
        c->sp[i] = (unsigned char)gsl_rng_uniform_int(r, MPC_MAX_SPECIES + 1);
    }
}

/* Momentum, kinetic energy sum m v^2 / 2 and angular momentum about the origin. */
static void moments(const cell *c, const collide_species *t, double p[2], double *e, double *l)
{
    p[0] = p[1] = *e = *l = 0;
    for (int i = 0; i < c->n; i++) {
        double m = t->mass[c->sp[i]];
        p[0] += m * c->vx[i];
        p[1] += m * c->vy[i];
        *e += 0.5 * m * (c->vx[i] * c->vx[i] + c->vy[i] * c->vy[i]);
        *l += m * (c->rx[i] * c->vy[i] - c->ry[i] * c->vx[i]);
    }
}

START_TEST(srd_conserves_momentum_and_energy_exactly)
{
    gsl_rng *r = gsl_rng_alloc(gsl_rng_taus2);
    collide_species t;
    collide_species_init(&t, (const double[MPC_MAX_SPECIES]){2.5, 0.3}, 1.3);
    const double angles[] = {130, 90, 45, 170};
    int changed = 0;
    for (int trial = 0; trial < 4000; trial++) {
        mpc_collision rule = srd_rule(angles[trial % 4], 0, 1.3);
        cell c;
        random_cell(&c, r, 2 + trial % 20);
        double p0[2], e0, l0, p1[2], e1, l1;
        moments(&c, &t, p0, &e0, &l0);
        collide_cell(c.n, c.rx, c.ry, c.vx, c.vy, c.sp, &t, &rule, r, NULL, NULL);
        moments(&c, &t, p1, &e1, &l1);
        /* round-off: a few ulps per particle of the largest term */
        ck_assert_double_eq_tol(p1[0], p0[0], 1e-13 * c.n * (1 + fabs(p0[0])));
        ck_assert_double_eq_tol(p1[1], p0[1], 1e-13 * c.n * (1 + fabs(p0[1])));
        ck_assert_double_eq_tol(e1, e0, 1e-13 * c.n * e0);
        changed += fabs(l1 - l0) > 1e-3;
    }
    ck_assert_int_gt(changed, 3600); /* SRD does not conserve angular momentum */
    gsl_rng_free(r);
}
END_TEST

/* Two equal masses: the relative velocity turns by exactly +alpha or -alpha, both signs occur. */
START_TEST(srd_rotates_relative_velocity_by_plus_or_minus_alpha)
{
    gsl_rng *r = gsl_rng_alloc(gsl_rng_taus2);
    collide_species t;
    collide_species_init(&t, (const double[MPC_MAX_SPECIES]){1, 1}, 1);
    mpc_collision rule = srd_rule(130, 0, 1);
    int plus = 0;
    for (int trial = 0; trial < 200; trial++) {
        cell c = {.n = 2, .vx = {1.5, -0.5}, .vy = {0.25, 0.75}, .sp = {0, 1}};
        collide_cell(2, c.rx, c.ry, c.vx, c.vy, c.sp, &t, &rule, r, NULL, NULL);
        ck_assert_double_eq_tol(c.vx[0] + c.vx[1], 1.0, 1e-15);
        ck_assert_double_eq_tol(c.vy[0] + c.vy[1], 1.0, 1e-15);
        /* relative velocity (2, -0.5) before */
        double turn = atan2(c.vy[0] - c.vy[1], c.vx[0] - c.vx[1]) - atan2(-0.5, 2.0);
        turn = remainder(turn, 2 * M_PI);
        ck_assert_msg(fabs(fabs(turn) - 130 * M_PI / 180) < 1e-13, "turned by %g rad", turn);
        plus += turn > 0;
    }
    ck_assert(plus > 70 && plus < 130);
    gsl_rng_free(r);
}
END_TEST

/* The scaling thermostat: cells of N particles at any energy are brought to <sum m |v-u|^2> =
 * 2 (N - 1) kT, with momentum conserved. */
START_TEST(srd_thermostat_sets_temperature)
{
    gsl_rng *r = gsl_rng_alloc(gsl_rng_taus2);
    collide_species t;
    collide_species_init(&t, (const double[MPC_MAX_SPECIES]){2.5, 0.3}, 0.6);
    mpc_collision rule = srd_rule(130, 1, 0.6);
    const int trials = 100000, n = 7;
    double sum = 0, sum2 = 0;
    for (int trial = 0; trial < trials; trial++) {
        cell c;
        random_cell(&c, r, n);
        double p0[2], e0, l0, p1[2], e1, l1;
        moments(&c, &t, p0, &e0, &l0);
        collide_cell(n, c.rx, c.ry, c.vx, c.vy, c.sp, &t, &rule, r, NULL, NULL);
        moments(&c, &t, p1, &e1, &l1);
        ck_assert_double_eq_tol(p1[0], p0[0], 1e-13 * n * (1 + fabs(p0[0])));
        ck_assert_double_eq_tol(p1[1], p0[1], 1e-13 * n * (1 + fabs(p0[1])));
        double M = 0;
        for (int i = 0; i < n; i++)
            M += t.mass[c.sp[i]];
        double q = 2 * e1 - (p1[0] * p1[0] + p1[1] * p1[1]) / M; /* sum m |v - u|^2 */
        sum += q;
        sum2 += q * q;
    }
    double mean = sum / trials, err = sqrt((sum2 / trials - mean * mean) / trials);
    double want = 2 * (n - 1) * 0.6;
    printf("SRD thermostat: <sum m |v-u|^2> = %.4f +- %.4f, expected %.4f\n", mean, err, want);
    ck_assert_msg(fabs(mean - want) < 4 * err, "%g +- %g, expected %g", mean, err, want);
    gsl_rng_free(r);
}
END_TEST

/* eta measured in a Couette channel of L_x x L_y cells (walls at +-v_wall) run from the kernels:
 * the wall stress (momentum the walls give per unit time and length, from streaming and the virtual
 * particles) over the bulk shear rate of the profile, in blocks; mean and standard error over blocks
 * (each block is many momentum-diffusion times L_y^2 n/eta long, so they are independent). */
static void measure_viscosity(const mpc_collision *rule, double dt, double *eta, double *err)
{
    enum { LX = 40, LY = 10, BLOCKS = 16, WARM = 2000, STEPS = 5000 };
    const double n = 10, vw = 0.2;
    gsl_rng *r = gsl_rng_alloc(gsl_rng_taus2);
    gsl_rng_set(r, 2024);
    mpc_geometry geo = {.lx = LX, .ly = LY, .walls = 1, .wall_speed = vw};
    mpc_solvent s;
    solvent_init(&s, (size_t)(n * LX * LY) + 16);
    for (int i = 0; i < n * LX * LY; i++) {
        double y = LY * gsl_rng_uniform(r);
        solvent_append(&s, LX * gsl_rng_uniform(r), y,
                       vw * (2 * y / LY - 1) + gsl_ran_gaussian(r, sqrt(rule->kT)),
                       gsl_ran_gaussian(r, sqrt(rule->kT)), 0);
    }
    mpc_cells c;
    cells_init(&c, &geo, 0, LX);
    mpc_cell_scratch w = {0};
    double e[BLOCKS];
    for (int b = -1; b < BLOCKS; b++) {
        int steps = b < 0 ? WARM : STEPS;
        mpc_wall_momentum dp = {{0, 0}, {0, 0}};
        double u[LY] = {0}, mass[LY] = {0};
        for (int k = 0; k < steps; k++) {
            stream_solvent(&s, &geo, dt, &dp);
            cells_bin(&c, &s, &geo, gsl_rng_uniform(r) - 0.5, gsl_rng_uniform(r) - 0.5, NULL);
            collide_solvent(&s, &c, &geo, rule, r, &w, &dp, NULL, NULL, NULL);
            for (size_t i = 0; i < s.n; i++) {
                int row = (int)s.y[i];
                row = row < LY ? row : LY - 1;
                u[row] += s.vx[i];
                mass[row] += 1;
            }
        }
        if (b < 0)
            continue;
        for (int j = 0; j < LY; j++)
            u[j] /= mass[j];
        double A, C, B;
        stats_fit_profile(u, LY, 2, 0, &A, &C, &B); /* bulk rows only: the walls slip a little */
        double stress = 0.5 * (dp.top[0] - dp.bottom[0]) / (LX * steps * dt);
        e[b] = stress / C;
    }
    *eta = stats_mean(e, BLOCKS);
    *err = stats_block_error_level(e, BLOCKS, 0);
    cell_scratch_destroy(&w);
    cells_destroy(&c);
    solvent_destroy(&s);
    gsl_rng_free(r);
}

/* The formulas hold under molecular chaos; at n = 10 the neglected correlations are a few per cent
 * (measured here: at most 3.5 %), hence a 5 % tolerance; AT+a's is the paper's large-n form, checked
 * to 8 % as in test_flow. Each run must be sharp enough that its error bar is at most a third of the
 * tolerance. Not tested, as it fails: SRD at alpha = 90 degrees beyond small dt (measured 18 % above
 * the formula at dt = 0.5, 30 % at dt = 1: the kinetic stress changes sign at every collision and
 * molecular chaos does not hold). */
static void check_formula(const char *name, const mpc_collision *rule, double dt, double want,
                          double tol)
{
    double eta, err;
    measure_viscosity(rule, dt, &eta, &err);
    double dev = eta / want - 1, rel = err / want;
    printf("viscosity %s dt=%g: measured %.4f +- %.4f, formula %.4f, deviation %+.2f%% +- %.2f%%\n",
           name, dt, eta, err, want, 100 * dev, 100 * rel);
    fflush(stdout);
    ck_assert_msg(rel < tol / 3, "error bar %.2f%% too large for the %g%% check", 100 * rel, 100 * tol);
    ck_assert_msg(fabs(dev) < tol, "eta %.4f deviates %.2f%% from the formula %.4f", eta, 100 * dev,
                  want);
}

START_TEST(srd_viscosity_matches_formula)
{
    mpc_collision rule = srd_rule(130, 1, 1);
    const double a = 130 * M_PI / 180;
    check_formula("SRD 130deg", &rule, 0.1, theory_viscosity_srd(10, 0.1, 1, 1, a), 0.05);
    check_formula("SRD 130deg", &rule, 1.0, theory_viscosity_srd(10, 1.0, 1, 1, a), 0.05);
    rule = srd_rule(90, 1, 1);
    check_formula("SRD 90deg", &rule, 0.1, theory_viscosity_srd(10, 0.1, 1, 1, M_PI / 2), 0.05);

}
END_TEST

START_TEST(at_minus_a_viscosity_matches_formula)
{
    mpc_collision rule = {.angular = 0, .kT = 1, .density = 10};
    check_formula("AT-a", &rule, 0.1, theory_viscosity_at_minus_a(10, 0.1, 1, 1), 0.05);
}
END_TEST

START_TEST(at_plus_a_viscosity_matches_formula)
{
    mpc_collision rule = {.angular = 1, .kT = 1, .density = 10};
    check_formula("AT+a", &rule, 0.1, theory_viscosity_at_plus_a(10, 0.1, 1, 1), 0.08);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("srd");
    TCase *tc = tcase_create("srd");
    tcase_set_timeout(tc, 600);
    tcase_add_test(tc, srd_conserves_momentum_and_energy_exactly);
    tcase_add_test(tc, srd_rotates_relative_velocity_by_plus_or_minus_alpha);
    tcase_add_test(tc, srd_thermostat_sets_temperature);
    tcase_add_test(tc, srd_viscosity_matches_formula);
    tcase_add_test(tc, at_minus_a_viscosity_matches_formula);
    tcase_add_test(tc, at_plus_a_viscosity_matches_formula);
    suite_add_tcase(s, tc);
    return unittest_run(s);
}
