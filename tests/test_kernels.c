/* Unit tests of the single-rank kernels on hand-built input: collision, streaming, binning,
 * statistics. Conservation is checked to round-off. */
#include <check.h>
#include <gsl/gsl_randist.h>
#include <math.h>
#include <stdlib.h>

#include "cells.h"
#include "collide.h"
#include "rng.h"
#include "mpitest.h"
#include "observables.h"
#include "scene.h"
#include "stats.h"
#include "stream.h"
#include "theory.h"

#define MAXN 16

typedef struct {
    int n;
    double rx[MAXN], ry[MAXN], vx[MAXN], vy[MAXN], m[MAXN], gx[MAXN], gy[MAXN];
    unsigned char sp[MAXN];
} cell;

/* Species table of the random cells: masses 2.5, 0.3 and (virtual) 1. */
static collide_species mixed_species(double kT)
{
    collide_species t;
    collide_species_init(&t, (const double[MPC_MAX_SPECIES]){2.5, 0.3}, kT);
    return t;
}

static void random_cell(cell *c, gsl_rng *r, int n, const collide_species *t)
{
    c->n = n;
    for (int i = 0; i < n; i++) {
        c->rx[i] = gsl_rng_uniform(r);
        c->ry[i] = gsl_rng_uniform(r);
        c->vx[i] = 0.7 + gsl_ran_gaussian(r, 1.3);
        c->vy[i] = -0.4 + gsl_ran_gaussian(r, 0.8);
        c->sp[i] = (unsigned char)gsl_rng_uniform_int(r, MPC_MAX_SPECIES + 1);
        c->m[i] = t->mass[c->sp[i]];
    }
}

static void collide(cell *c, const collide_species *t, const mpc_collision *rule, gsl_rng *r)
{
    rng_gaussians(r, c->gx, (size_t)c->n);
    rng_gaussians(r, c->gy, (size_t)c->n);
    collide_cell(c->n, c->rx, c->ry, c->vx, c->vy, c->sp, t, rule, r, c->gx, c->gy);
}

static void moments(const cell *c, double p[2], double *l)
{
    p[0] = p[1] = *l = 0;
    for (int i = 0; i < c->n; i++) {
        p[0] += c->m[i] * c->vx[i];
        p[1] += c->m[i] * c->vy[i];
        *l += c->m[i] * (c->rx[i] * c->vy[i] - c->ry[i] * c->vx[i]);
    }
}

START_TEST(collision_conserves_momentum_and_angular_momentum)
{
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    mpc_collision rule = {.angular = 1, .kT = 1.7, .density = 10};
    collide_species t = mixed_species(rule.kT);
    for (int trial = 0; trial < 2000; trial++) {
        cell c;
        random_cell(&c, r, 2 + trial % 12, &t);
        double p0[2], l0, p1[2], l1;
        moments(&c, p0, &l0);
        collide(&c, &t, &rule, r);
        moments(&c, p1, &l1);
        ck_assert_double_eq_tol(p1[0], p0[0], 1e-12 * (1 + fabs(p0[0])) * c.n);
        ck_assert_double_eq_tol(p1[1], p0[1], 1e-12 * (1 + fabs(p0[1])) * c.n);
        ck_assert_double_eq_tol(l1, l0, 1e-12 * (1 + fabs(l0)) * c.n);
    }
    gsl_rng_free(r);
}
END_TEST

START_TEST(at_minus_a_conserves_momentum_only)
{
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    mpc_collision rule = {.angular = 0, .kT = 1.0, .density = 10};
    collide_species t = mixed_species(rule.kT);
    int changed = 0;
    for (int trial = 0; trial < 500; trial++) {
        cell c;
        random_cell(&c, r, 3 + trial % 8, &t);
        double p0[2], l0, p1[2], l1;
        moments(&c, p0, &l0);
        collide(&c, &t, &rule, r);
        moments(&c, p1, &l1);
        ck_assert_double_eq_tol(p1[0], p0[0], 1e-12 * (1 + fabs(p0[0])) * c.n);
        ck_assert_double_eq_tol(p1[1], p0[1], 1e-12 * (1 + fabs(p0[1])) * c.n);
        changed += fabs(l1 - l0) > 1e-3;
    }
    ck_assert_int_gt(changed, 450); /* AT-a must not conserve angular momentum */
    gsl_rng_free(r);
}
END_TEST

START_TEST(single_particle_cell_is_unchanged)
{
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    mpc_collision rule = {.angular = 1, .kT = 1.0, .density = 10};
    collide_species t = mixed_species(rule.kT);
    double rx = 0.3, ry = 0.6, vx = 1.25, vy = -0.5, gx = 0.7, gy = -1.1;
    unsigned char sp = 1;
    collide_cell(1, &rx, &ry, &vx, &vy, &sp, &t, &rule, r, &gx, &gy);
    ck_assert(vx == 1.25 && vy == -0.5);
    gsl_rng_free(r);
}
END_TEST

/* Cells of N = 6 at rest, 3 particles of mass 1 and 3 of mass 4, kT = 2.
 * AT-a: <m_i |v_i'|^2> = 2 kT (1 - m_i / M) per species; <v'> = 0.
 * AT+a: <sum m |v'|^2> = kT (2N - 3) (one degree of freedom goes to the conserved L = 0). */
START_TEST(maxwell_boltzmann_draw_has_right_moments)
{
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, 7);
    const double kT = 2.0, M = 15.0;
    const int trials = 200000;
    for (int angular = 0; angular <= 1; angular++) {
        mpc_collision rule = {.angular = angular, .kT = kT, .density = 10};
        collide_species sp;
        collide_species_init(&sp, (const double[MPC_MAX_SPECIES]){1.0, 4.0}, kT);
        double e[2] = {0, 0}, e2[2] = {0, 0}, mean[2] = {0, 0}, tot = 0, tot2 = 0;
        for (int t = 0; t < trials; t++) {
            cell c;
            c.n = 6;
            for (int i = 0; i < 6; i++) {
                c.rx[i] = gsl_rng_uniform(r);
                c.ry[i] = gsl_rng_uniform(r);
                c.vx[i] = c.vy[i] = 0;
                c.sp[i] = i < 3 ? 0 : 1;
                c.m[i] = sp.mass[c.sp[i]];
            }
            collide(&c, &sp, &rule, r);
            double sum = 0;
            for (int i = 0; i < 6; i++) {
                int s = i < 3 ? 0 : 1;
                double k = c.m[i] * (c.vx[i] * c.vx[i] + c.vy[i] * c.vy[i]);
                e[s] += k;
                e2[s] += k * k;
                mean[s] += c.vx[i];
                sum += k;
            }
            tot += sum;
            tot2 += sum * sum;
        }
        double n = 3.0 * trials;
        if (!angular) {
            for (int s = 0; s < 2; s++) {
                double m = s ? 4.0 : 1.0, want = 2 * kT * (1 - m / M);
                double avg = e[s] / n, err = sqrt((e2[s] / n - avg * avg) / n);
                ck_assert_msg(fabs(avg - want) < 5 * err, "species %d: <m v^2> = %g, expected %g +- %g",
                              s, avg, want, err);
                ck_assert_msg(fabs(mean[s] / n) < 5 * sqrt(kT / m / n), "species %d: mean %g", s,
                              mean[s] / n);
            }
        } else {
            double avg = tot / trials, err = sqrt((tot2 / trials - avg * avg) / trials);
            double want = kT * (2 * 6 - 3);
            ck_assert_msg(fabs(avg - want) < 5 * err, "AT+a: <sum m v^2> = %g, expected %g +- %g", avg,
                          want, err);
        }
    }
    gsl_rng_free(r);
}
END_TEST

/* The kinetic energy counts each particle with its species' mass. */
START_TEST(kinetic_energy_weighs_the_species)
{
    mpc_solvent s;
    solvent_init(&s, 4);
    s.mass[1] = 3.0;
    solvent_append(&s, 1.0, 1.0, 0.5, -1.0, 0);
    solvent_append(&s, 2.0, 1.0, -2.0, 0.25, 1);
    ck_assert_double_eq_tol(solvent_kinetic_energy(&s), 0.5 * (1.25 + 3.0 * 4.0625), 1e-14);
    solvent_destroy(&s);
}
END_TEST

START_TEST(bounce_back_reverses_velocity_and_counts_momentum)
{
    mpc_solvent s;
    solvent_init(&s, 4);
    s.mass[1] = 2.0;
    mpc_geometry geo = {.lx = 10, .ly = 5, .walls = 1, .wall_speed = 0.2, .body_force = 0};
    solvent_append(&s, 1.0, 0.1, 0.5, -1.0, 1); /* hits the bottom wall at t = 0.1 */
    solvent_append(&s, 9.95, 4.9, 0.5, 1.0, 0); /* hits the top wall at t = 0.1, wraps in x */
    mpc_wall_momentum dp = {{0, 0}, {0, 0}};
    stream_solvent(&s, &geo, 0.3, &dp);
    /* bottom: v -> 2 (-0.2, 0) - (0.5, -1) = (-0.9, 1); x = 1 + 0.05 - 0.18 */
    ck_assert_double_eq_tol(s.x[0], 0.87, 1e-14);
    ck_assert_double_eq_tol(s.y[0], 0.2, 1e-14);
    ck_assert_double_eq_tol(s.vx[0], -0.9, 1e-14);
    ck_assert_double_eq_tol(s.vy[0], 1.0, 1e-14);
    ck_assert_double_eq_tol(dp.bottom[0], 2.0 * (-0.9 - 0.5), 1e-14);
    ck_assert_double_eq_tol(dp.bottom[1], 2.0 * 2.0, 1e-14);
    /* top: v -> 2 (0.2, 0) - (0.5, 1) = (-0.1, -1); x = 9.95 + 0.05 - 0.02 = 9.98 */
    ck_assert_double_eq_tol(s.x[1], 9.98, 1e-13);
    ck_assert_double_eq_tol(s.y[1], 4.8, 1e-14);
    ck_assert_double_eq_tol(dp.top[0], -0.6, 1e-14);
    ck_assert_double_eq_tol(dp.top[1], -2.0, 1e-14);

    /* With a body force g = 0.5 the x motion is parabolic on both legs. */
    s.n = 0;
    geo.body_force = 0.5;
    solvent_append(&s, 1.0, 0.1, 0.5, -1.0, 0);
    mpc_wall_momentum dq = {{0, 0}, {0, 0}};
    stream_solvent(&s, &geo, 0.3, &dq);
    ck_assert_double_eq_tol(s.x[0], 1.0 + 0.0525 - 0.18, 1e-14);
    ck_assert_double_eq_tol(s.vx[0], -0.85, 1e-14);
    ck_assert_double_eq_tol(dq.bottom[0], -0.95 - 0.55, 1e-14);
    solvent_destroy(&s);
}
END_TEST

START_TEST(streaming_without_walls_is_periodic)
{
    mpc_solvent s;
    solvent_init(&s, 2);
    mpc_geometry geo = {.lx = 4, .ly = 3, .walls = 0};
    solvent_append(&s, 3.9, 0.05, 0.5, -1.0, 0);
    mpc_wall_momentum dp = {{0, 0}, {0, 0}};
    stream_solvent(&s, &geo, 0.3, &dp);
    ck_assert_double_eq_tol(s.x[0], 0.05, 1e-14);
    ck_assert_double_eq_tol(s.y[0], 2.75, 1e-14);
    ck_assert(dp.bottom[0] == 0 && dp.top[1] == 0);
    solvent_destroy(&s);
}
END_TEST

START_TEST(binning_sorts_by_shifted_cell)
{
    mpc_solvent s;
    solvent_init(&s, 8);
    mpc_geometry geo = {.lx = 6, .ly = 4, .walls = 1};
    mpc_cells c;
    cells_init(&c, &geo, 2, 3); /* columns 2, 3, 4 */
    solvent_append(&s, 2.7, 0.1, 0, 0, 0);  /* x+sx = 3.0 -> col 3, y+sy = -0.2 -> row 0 */
    solvent_append(&s, 1.9, 3.95, 0, 0, 0); /* 2.2 -> col 2, 3.65 -> row 4 */
    solvent_append(&s, 4.5, 2.0, 0, 0, 0);  /* 4.8 -> col 4, row 2 */
    solvent_append(&s, 5.8, 1.0, 0, 0, 0);  /* 6.1 -> wraps to col 0: not ours */
    size_t outside = cells_bin(&c, &s, &geo, 0.3, -0.3, NULL);
    ck_assert_int_eq((int)outside, 1);
    ck_assert_int_eq(c.nrows, 6);
    /* Cells before the sort: 6, 4, 14, and the last one left out; after it, in cell order. */
    ck_assert_int_eq(c.cell[0], 1 * 6 + 0);
    ck_assert_int_eq(c.cell[1], 0 * 6 + 4);
    ck_assert_int_eq(c.cell[2], 2 * 6 + 2);
    const double want[] = {1.9, 2.7, 4.5, 5.8}; /* particles 1, 0, 2, 3 */
    for (int j = 0; j < 4; j++)
        ck_assert(s.x[j] == want[j]);
    ck_assert(s.y[3] == 1.0);
    double rx[2], ry[2];
    cells_offsets(&c, 4, 1, s.x, s.y, rx, ry);
    cells_offsets(&c, 6, 1, s.x + 1, s.y + 1, rx + 1, ry + 1);
    ck_assert_double_eq_tol(rx[0], 0.2, 1e-14);
    ck_assert_double_eq_tol(ry[0], 0.65, 1e-14);
    ck_assert_double_eq_tol(rx[1], 0.0, 1e-14);
    ck_assert_double_eq_tol(ry[1], 0.8, 1e-14);
    ck_assert_int_eq((int)c.start[4], 0);
    ck_assert_int_eq((int)(c.start[5] - c.start[4]), 1);
    ck_assert_int_eq((int)(c.start[7] - c.start[6]), 1);
    ck_assert(s.x[c.start[6]] == 2.7);
    ck_assert_int_eq((int)c.start[c.ncells], 3);     /* binned */
    ck_assert_int_eq((int)c.start[c.ncells + 1], 4); /* then the left-out one */
    int bottom, top;
    double f;
    cells_wall_rows(&c, &bottom, &top, &f);
    ck_assert_int_eq(bottom, 0);
    ck_assert_int_eq(top, 4);
    ck_assert_double_eq_tol(f, 0.7, 1e-14);
    cells_destroy(&c);
    solvent_destroy(&s);
}
END_TEST

/* Binning in two parts (the cells near a vesicle deferred, then the tail with particles appended,
 * some skipped) leaves every cell the particles, in the order, of one binning of them all; a tail
 * particle in a cell not deferred is counted as misplaced. */
START_TEST(deferred_binning_matches_one_pass)
{
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, 5);
    mpc_geometry geo = {.lx = 8, .ly = 5, .walls = 1};
    const double sx = 0.37, sy = -0.21;
    mpc_cells one, two;
    cells_init(&one, &geo, 2, 4);
    cells_init(&two, &geo, 2, 4);
    unsigned char *defer = calloc(one.ncells, 1);
    for (size_t k = 0; k < one.ncells; k++)
        defer[k] = gsl_rng_uniform(r) < 0.3;
    mpc_solvent all, part;
    solvent_init(&all, 400);
    solvent_init(&part, 400);
    const int n0 = 300, extra = 60;
    unsigned char skip_all[400] = {0}, skip_tail[400] = {0};
    for (int i = 0; i < n0 + extra; i++) {
        double x, y;
        for (;;) { /* in this rank's shifted columns 2..5; the extra ones in deferred cells */
            double X = 2 + 4 * gsl_rng_uniform(r);
            y = 5 * gsl_rng_uniform(r);
            int k = ((int)X - 2) * one.nrows + (int)(y + sy + 1.0);
            x = fmod(X - sx + 8, 8);
            if (i < n0 || defer[k])
                break;
        }
        double vx = gsl_rng_uniform(r);
        solvent_append(&all, x, y, vx, i, 0);
        if (i < n0)
            solvent_append(&part, x, y, vx, i, 0);
        if (i >= n0 && i % 5 == 0)
            skip_all[i] = 1;
    }
    ck_assert_int_eq((int)cells_bin(&one, &all, &geo, sx, sy, skip_all), 0);
    ck_assert_int_eq((int)cells_bin_deferred(&two, &part, &geo, sx, sy, defer), 0);
    size_t first = two.start[two.ncells];
    for (size_t k = 0; k < two.ncells; k++) {
        size_t n1 = one.start[k + 1] - one.start[k], n2 = two.start[k + 1] - two.start[k];
        if (defer[k])
            ck_assert_int_eq((int)n2, 0);
        else {
            ck_assert_int_eq((int)n2, (int)n1);
            for (size_t j = 0; j < n1; j++) {
                ck_assert(part.vy[two.start[k] + j] == all.vy[one.start[k] + j]);
                ck_assert(part.vx[two.start[k] + j] == all.vx[one.start[k] + j]);
            }
        }
    }
    size_t n0p = part.n;
    for (int i = n0; i < n0 + extra; i++) {
        size_t j = 0;
        while (all.vy[j] != i)
            j++;
        solvent_append(&part, all.x[j], all.y[j], all.vx[j], all.vy[j], 0);
    }
    for (size_t i = n0p; i < part.n; i++)
        skip_tail[i - first] = (int)part.vy[i] % 5 == 0;
    size_t misplaced = 7;
    ck_assert_int_eq((int)cells_bin_tail(&two, &part, &geo, first, skip_tail, defer, &misplaced), 0);
    ck_assert_int_eq((int)misplaced, 0);
    for (size_t k = 0; k < two.ncells; k++) {
        size_t n1 = one.start[k + 1] - one.start[k], n2 = two.start[k + 1] - two.start[k];
        if (!defer[k])
            ck_assert_int_eq((int)n2, 0);
        else {
            ck_assert_int_eq((int)n2, (int)n1);
            for (size_t j = 0; j < n1; j++) {
                ck_assert(part.vy[two.start[k] + j] == all.vy[one.start[k] + j]);
                ck_assert(part.x[two.start[k] + j] == all.x[one.start[k] + j]);
                ck_assert(part.vx[two.start[k] + j] == all.vx[one.start[k] + j]);
            }
        }
    }
    ck_assert_int_eq((int)(two.start[two.ncells + 1] - two.start[two.ncells]), extra / 5);
    /* a tail particle in a cell collided before */
    size_t far = 0;
    while (defer[far])
        far++;
    double X = 2 + far / (size_t)one.nrows + 0.5, y = (double)(far % (size_t)one.nrows) - 1 - sy + 0.5;
    solvent_append(&part, fmod(X - sx + 8, 8), y, 0, 0, 0);
    skip_tail[part.n - 1 - first] = 0;
    cells_bin_tail(&two, &part, &geo, first, skip_tail, defer, &misplaced);
    ck_assert_int_eq((int)misplaced, 1);
    free(defer);
    cells_destroy(&one);
    cells_destroy(&two);
    solvent_destroy(&all);
    solvent_destroy(&part);
    gsl_rng_free(r);
}
END_TEST

/* 480 particles of two species (masses 1 and 3, alternating) at random in an 8 x 6 channel, unit
 * thermal velocities: the walled scene of the collision tests below. */
static void walled_two_species(mpc_solvent *s, gsl_rng *r)
{
    for (int i = 0; i < 480; i++)
        solvent_append(s, 8 * gsl_rng_uniform(r), 6 * gsl_rng_uniform(r), gsl_ran_gaussian(r, 1),
                       gsl_ran_gaussian(r, 1), i % 2);
    s->mass[1] = 3.0;
}

/* Collision over binned cells with walls: momentum changes only in the cut cells, and exactly by
 * what is reported as the wall's share. */
START_TEST(wall_collision_momentum_is_accounted)
{
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    mpc_solvent s;
    solvent_init(&s, 4000);
    mpc_geometry geo = {.lx = 8, .ly = 6, .walls = 1, .wall_speed = 0.3};
    walled_two_species(&s, r);
    mpc_cells c;
    cells_init(&c, &geo, 0, 8);
    mpc_collision rule = {.angular = 1, .kT = 1, .density = 10};
    mpc_cell_scratch w = {0};
    int active = 0;
    for (int step = 0; step < 50; step++) {
        double p0[2] = {0, 0}, p1[2] = {0, 0};
        for (size_t i = 0; i < s.n; i++) {
            p0[0] += s.mass[s.species[i]] * s.vx[i];
            p0[1] += s.mass[s.species[i]] * s.vy[i];
        }
        cells_bin(&c, &s, &geo, gsl_rng_uniform(r) - 0.5, gsl_rng_uniform(r) - 0.5, NULL);
        mpc_wall_momentum dp = {{0, 0}, {0, 0}};
        collide_solvent(&s, &c, &geo, &rule, r, &w, &dp, NULL, NULL, NULL);
        for (size_t i = 0; i < s.n; i++) {
            p1[0] += s.mass[s.species[i]] * s.vx[i];
            p1[1] += s.mass[s.species[i]] * s.vy[i];
        }
        ck_assert_double_eq_tol(p1[0] - p0[0], dp.bottom[0] + dp.top[0], 1e-10);
        ck_assert_double_eq_tol(p1[1] - p0[1], dp.bottom[1] + dp.top[1], 1e-10);
        active += dp.bottom[0] != 0 && dp.top[0] != 0;
    }
    /* Both walls exchange momentum, except in steps whose shift leaves a cut cell nearly empty. */
    ck_assert_int_gt(active, 40);
    cell_scratch_destroy(&w);
    cells_destroy(&c);
    solvent_destroy(&s);
    gsl_rng_free(r);
}
END_TEST

/* The stress strip over the whole period is the channel's momentum balance, step by step: for a
 * stream and a collision with walls, sum m v_x y changes by -dt (kinetic + broken flights +
 * collision virials) plus the walls' impulse on the fluid times their height (L_y at the top, 0
 * at the bottom), to round-off. A wrong sign or a missing part (a bounce, a cut cell's wall line,
 * the inner species' mass) breaks it by the part's size. */
START_TEST(strip_is_the_momentum_balance)
{
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    mpc_solvent s;
    solvent_init(&s, 4000);
    const double dt = 0.4;
    mpc_geometry geo = {.lx = 8, .ly = 6, .walls = 1, .wall_speed = 0.3};
    walled_two_species(&s, r);
    mpc_cells c;
    cells_init(&c, &geo, 0, 8);
    /* kT = 0: the collisions draw nothing (AT+a, AT-a, and SRD whose thermostat then stops every
     * cell), so the strip's mean collision virial is the one they make and the balance holds step
     * by step (the mean against the draws: next test) */
    const mpc_collision rules[] = {{.angular = 1, .kT = 0, .density = 10},
                                   {.angular = 0, .kT = 0, .density = 10},
                                   {.srd = 1, .srd_thermostat = 1, .srd_cos = cos(2.0),
                                    .srd_sin = sin(2.0), .kT = 0, .density = 10}};
    mpc_cell_scratch w = {0};
    const double x = 4.0;
    mpc_stress_strip strip;
    stress_strip_around(&strip, 1, &x, &x, 100, 1, geo.lx, geo.ly, 0, dt); /* wider than the period: w = 1 */
    ck_assert(strip.full);
    double worst = 0, parts = 0;
    for (int step = 0; step < 30; step++) {
        double g0 = 0, g1 = 0, part[STRIP_PARTS] = {0};
        for (size_t i = 0; i < s.n; i++)
            g0 += s.mass[s.species[i]] * s.vx[i] * s.y[i];
        stress_strip_particles(&strip, &s, 0, 1, 10, part);
        mpc_wall_momentum dp = {{0, 0}, {0, 0}};
        ck_assert_int_eq(stream_solvent_checked(&s, &geo, dt, &dp, NULL, &strip,
                                                &part[STRIP_CORRECTIONS]), 0);
        cells_bin(&c, &s, &geo, gsl_rng_uniform(r) - 0.5, gsl_rng_uniform(r) - 0.5, NULL);
        collide_solvent(&s, &c, &geo, &rules[step % 3], r, &w, &dp, NULL, &strip, part);
        for (size_t i = 0; i < s.n; i++)
            g1 += s.mass[s.species[i]] * s.vx[i] * s.y[i];
        double inside = 0;
        for (int k = 0; k < STRIP_PARTS; k++)
            inside += part[k];
        double balance = g1 - g0 + dt * inside - geo.ly * dp.top[0];
        worst = fmax(worst, fabs(balance));
        parts = fmax(parts, fmin(fabs(part[STRIP_CORRECTIONS]), fabs(part[STRIP_COLLISION_ONE])));
        ck_assert(fabs(part[STRIP_COLLISION_BOTH]) > 0); /* both species share cells */
    }
    printf("strip momentum balance: worst residual %.2e, smallest part checked %.3g\n", worst, parts);
    ck_assert(parts > 1);         /* the bounces and the collisions both enter */
    ck_assert(worst < 1e-10);
    cell_scratch_destroy(&w);
    cells_destroy(&c);
    solvent_destroy(&s);
    gsl_rng_free(r);
}
END_TEST

/* A strip bounded in y (a box, with a band along each wall) takes the strain of its region from the
 * particles in its ramps and the walls: -eta int w 2 E_xy dA = eta int (u_x dw/dy + u_y dw/dx) dA
 * - eta W (u_x(L_y) - u_x(0)), W = int w dx. On a lattice of particles in a uniform shear
 * u_x = g (y - 10) and in u_y = h (x - 17), the particles' part gives eta (g W L_y - (g + h) A),
 * A = int w dA, and the kinetic part -sum w m v_x v_y = -m g h (int w_x (x - 17) dx)
 * (int w_y (y - 10) dy) = -m g h (3 W)(2 H) (the region is symmetric about (20, 12); H = int w_y dy),
 * both to round-off (the lattice's midpoints integrate the piecewise-linear weight exactly, and the
 * quadratic pieces' errors cancel between the two sides). A box whose ramps would meet the bands'
 * runs wall to wall. A wrong sign or a left-out ramp breaks the first by the region's area. */
START_TEST(strip_box_takes_the_strain_from_its_ramps)
{
    const double bx[] = {16, 24}, by[] = {10, 14}, eta = 3.0, g = 0.2, h = 0.05, a = 0.25;
    mpc_stress_strip b;
    stress_strip_around(&b, 2, bx, by, 1.5, 2, 40, 24, STRIP_REGION_BOX, 0);
    ck_assert(!b.full && !b.full_y);
    double area = stress_strip_width(&b) * stress_strip_height(&b, 24);
    ck_assert_double_eq_tol(area, (8 + 3 + 2) * (4 + 3 + 2 + 2 * (STRIP_WALL_BAND + 1)), 1e-12);
    mpc_solvent s;
    solvent_init(&s, 16000);
    for (double x = 0.5 * a; x < 40; x += a)
        for (double y = 0.5 * a; y < 24; y += a) {
            size_t i = s.n++;
            s.x[i] = x;
            s.y[i] = y;
            s.vx[i] = g * (y - 10);
            s.vy[i] = h * (x - 17);
            s.species[i] = 0;
        }
    double kin_want = -s.mass[0] * g * h * (3 * stress_strip_width(&b)) * (2 * stress_strip_height(&b, 24)) / (a * a);
    double part[STRIP_PARTS] = {0};
    stress_strip_particles(&b, &s, eta, 1, 1 / (a * a), part);
    double want = eta * (g * stress_strip_width(&b) * 24 - (g + h) * area);
    printf("strip box: strain part %.12f, want %.12f; kinetic %.12f, want %.12f\n", part[STRIP_VISCOUS],
           want, part[STRIP_KINETIC], kin_want);
    ck_assert_double_eq_tol(part[STRIP_VISCOUS], want, 1e-9);
    ck_assert_double_eq_tol(part[STRIP_KINETIC], kin_want, 1e-9);
    /* the bulk slope (vesicle.bulk_slope) divides the u_x dw/dy part alone, eta (g W L_y - g A) /
     * slope, and leaves the x-ramps' u_y dw/dx part, -eta h A */
    double part2[STRIP_PARTS] = {0}, slope = 0.5;
    stress_strip_particles(&b, &s, eta, slope, 1 / (a * a), part2);
    double want2 = eta / slope * g * (stress_strip_width(&b) * 24 - area) - eta * h * area;
    printf("strip box: with a bulk slope of 0.5 the strain part %.12f, want %.12f\n", part2[STRIP_VISCOUS], want2);
    ck_assert_double_eq_tol(part2[STRIP_VISCOUS], want2, 1e-9);
    stress_strip_around(&b, 2, bx, by, 1.5, 2, 40, 18, STRIP_REGION_BOX, 0); /* 6.5 ... 17.5 meets the top band */
    ck_assert(b.full_y);
    ck_assert_double_eq(stress_strip_height(&b, 18), 18);
    solvent_destroy(&s);
}
END_TEST

/* The contour region takes the strain from its ramps: on a fine lattice in a uniform shear
 * u = (g (y - 10), h (x - 17)) its velocity term equals eta (g W L_y - (g + h) int w dA), W the
 * bands' width at the walls, int w dA the lattice's own sum of w (the integration by parts that
 * makes the strip exact holds for its curved ramps too, to the lattice's resolution); and the
 * weight is continuous where the contour's zone meets the bands'. */
START_TEST(strip_contour_takes_the_strain_from_its_ramps)
{
    enum { N = 400 };
    double bx[N], by[N];
    for (int i = 0; i < N; i++) { /* an inclined ellipse, 5 x 2.5 cells */
        double t = 2 * M_PI * i / N, c = cos(0.4), sn = sin(0.4);
        bx[i] = 20 + 5 * cos(t) * c - 2.5 * sin(t) * sn;
        by[i] = 12 + 5 * cos(t) * sn + 2.5 * sin(t) * c;
    }
    const double eta = 3.0, g = 0.2, h = 0.05, a = 0.05, lx = 40, ly = 24;
    mpc_stress_strip b;
    stress_strip_around(&b, N, bx, by, 1.5, 2, lx, ly, STRIP_REGION_CONTOUR, 0);
    ck_assert(b.contour && !b.full && !b.full_y);
    mpc_solvent s;
    solvent_init(&s, 400000);
    double area = 0, gx, gy;
    for (double x = 0.5 * a; x < lx; x += a)
        for (double y = 0.5 * a; y < ly; y += a) {
            size_t i = s.n++;
            s.x[i] = x;
            s.y[i] = y;
            s.vx[i] = g * (y - 10);
            s.vy[i] = h * (x - 17);
            s.species[i] = 0;
            area += a * a * stress_strip_weight(&b, x, y, &gx, &gy);
        }
    double part[STRIP_PARTS] = {0};
    stress_strip_particles(&b, &s, eta, 1, 1 / (a * a), part);
    double want = eta * (g * stress_strip_width(&b) * ly - (g + h) * area);
    printf("strip contour: int w dA %.4f, strain part %.6f, want %.6f\n", area, part[STRIP_VISCOUS], want);
    ck_assert_double_eq_tol(part[STRIP_VISCOUS], want, 2e-3 * fabs(want));
    /* every bead lies where w = 1, the margin beyond it too */
    for (int i = 0; i < N; i++)
        ck_assert(stress_strip_weight(&b, bx[i] + 1.4 * cos(i), by[i] + 1.4 * sin(i), &gx, &gy) == 1);
    /* w is continuous: no jump along lines across the region, in x and in y (across the edges of
     * the contour's zone and the bands'); steps of 0.01 move a ramp of 2 by 0.005 */
    for (double c = 0.01; c < lx; c += 0.37) {
        double prev_x = stress_strip_weight(&b, 0.005, c < ly ? c : ly - 0.01, &gx, &gy);
        double prev_y = stress_strip_weight(&b, c, 0.005, &gx, &gy);
        for (double t = 0.01; t < lx; t += 0.01) {
            double w = stress_strip_weight(&b, t, c < ly ? c : ly - 0.01, &gx, &gy);
            ck_assert_msg(fabs(w - prev_x) < 0.01, "w jumps by %g at x = %g", w - prev_x, t);
            prev_x = w;
            if (t < ly) {
                w = stress_strip_weight(&b, c, t, &gx, &gy);
                ck_assert_msg(fabs(w - prev_y) < 0.01, "w jumps by %g at y = %g", w - prev_y, t);
                prev_y = w;
            }
        }
    }
    /* a contour as wide as the period would be cut at its seam, and a margin below the beads'
     * spacing leaves rays without reach: both are the box */
    stress_strip_around(&b, N, bx, by, 1.5, 2, 16, ly, STRIP_REGION_CONTOUR, 0);
    ck_assert(b.full && !b.full_y && !b.contour);
    stress_strip_around(&b, N, bx, by, 0, 2, lx, ly, STRIP_REGION_CONTOUR, 0);
    ck_assert(!b.full_y && !b.contour);
    solvent_destroy(&s);
}
END_TEST

/* The box's lever W_y is the integral of its w_y: a fine midpoint sum over the channel agrees with
 * it to 1e-9 at every height, across the bands, the ramps and their ends; in a strip it is y. */
START_TEST(box_lever_is_the_integral_of_its_weight)
{
    const double bx[] = {16, 24}, by[] = {10, 14}, ly = 24;
    mpc_stress_strip b;
    stress_strip_around(&b, 2, bx, by, 1.5, 2, 40, ly, STRIP_REGION_BOX, 0);
    ck_assert(!b.full_y);
    enum { STEPS = 240000 };
    const double h = ly / STEPS;
    double sum = 0, worst = 0, slope;
    for (int k = 0; k < STEPS; k++) {
        sum += h * stress_strip_weight_y(&b, (k + 0.5) * h, &slope);
        if ((k + 1) % 100 == 0) {
            double d = fabs(sum - stress_strip_weight_y_integral(&b, (k + 1) * h));
            worst = d > worst ? d : worst;
        }
    }
    printf("box lever: largest difference from the weight's integral %.3g; total %.12f, height %.12f\n",
           worst, sum, stress_strip_height(&b, ly));
    ck_assert(worst < 1e-9);
    ck_assert_double_eq_tol(stress_strip_weight_y_integral(&b, ly), stress_strip_height(&b, ly), 1e-12);
    stress_strip_around(&b, 2, bx, by, 1.5, 2, 40, ly, 0, 0);
    ck_assert_double_eq(stress_strip_weight_y_integral(&b, 7.25), 7.25);
}
END_TEST

/* The strip's collision virial is the mean over the rule's draws of the virial the collision makes:
 * for one cell (two species, sheared and turning), the average of 2e5 drawn virials agrees with it
 * within 4.5 of its standard errors, for every rule; leaving out AT+a's rotation fails it. So does
 * the box's, with a lever that is not linear in y (a ramp's end inside the cell); and with a linear
 * lever it is the plain virial to round-off. */
START_TEST(mean_collision_virial_is_the_draws_average)
{
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    const mpc_collision rules[] = {
        {.angular = 1, .kT = 1.3},
        {.angular = 0, .kT = 1.3},
        {.srd = 1, .srd_cos = cos(2.0), .srd_sin = sin(2.0), .kT = 1.3},
        {.srd = 1, .srd_thermostat = 1, .srd_cos = cos(2.0), .srd_sin = sin(2.0), .kT = 1.3},
    };
    cell c0;
    collide_species t = mixed_species(1.3);
    random_cell(&c0, r, 6, &t);
    for (int i = 0; i < c0.n; i++) { /* a shear and a rotation, so that every term counts */
        c0.vx[i] += 2.0 * c0.ry[i] - 1.5 * (c0.ry[i] - 0.5);
        c0.vy[i] += 1.5 * (c0.rx[i] - 0.5);
    }
    enum { DRAWS = 200000 };
    double kinked[MAXN], linear[MAXN];
    for (int i = 0; i < c0.n; i++) {
        double d = c0.ry[i] - 0.4; /* w_y = 1, then a ramp of 0.5 from y = 0.4 */
        kinked[i] = d <= 0 ? d : d < 0.5 ? d - d * d : 0.25;
        linear[i] = c0.ry[i] - 0.3;
    }
    for (size_t k = 0; k < sizeof rules / sizeof rules[0]; k++) {
        double want = collide_mean_virial(c0.n, c0.rx, c0.ry, c0.vx, c0.vy, c0.sp, &t, &rules[k], NULL);
        double want_kinked =
            collide_mean_virial(c0.n, c0.rx, c0.ry, c0.vx, c0.vy, c0.sp, &t, &rules[k], kinked);
        ck_assert_double_eq_tol(
            collide_mean_virial(c0.n, c0.rx, c0.ry, c0.vx, c0.vy, c0.sp, &t, &rules[k], linear), want,
            1e-12 * fabs(want));
        double sum = 0, sq = 0, sum_k = 0, sq_k = 0;
        for (int d = 0; d < DRAWS; d++) {
            cell c = c0;
            collide(&c, &t, &rules[k], r);
            double v = stress_strip_cell_virial(c.n, c.ry, 0, c0.vx, c.vx, c.sp, t.mass), vk = 0;
            for (int i = 0; i < c.n; i++)
                vk -= t.mass[c.sp[i]] * kinked[i] * (c.vx[i] - c0.vx[i]);
            sum += v;
            sq += v * v;
            sum_k += vk;
            sq_k += vk * vk;
        }
        double mean = sum / DRAWS, se = sqrt((sq / DRAWS - mean * mean) / DRAWS);
        double mean_k = sum_k / DRAWS, se_k = sqrt((sq_k / DRAWS - mean_k * mean_k) / DRAWS);
        printf("rule %zu: mean virial %.5f, average of the draws %.5f +- %.5f; with the kinked lever "
               "%.5f, %.5f +- %.5f\n", k, want, mean, se, want_kinked, mean_k, se_k);
        ck_assert_msg(fabs(mean - want) < 4.5 * se, "rule %zu: %g against the draws' %g +- %g", k,
                      want, mean, se);
        ck_assert_msg(fabs(mean_k - want_kinked) < 4.5 * se_k,
                      "rule %zu, kinked lever: %g against the draws' %g +- %g", k, want_kinked, mean_k, se_k);
        ck_assert(se < 0.02 * fabs(want)); /* a test that can tell */
        ck_assert(se_k < 0.02 * fabs(want_kinked));
        ck_assert(fabs(want_kinked - want) > 10 * se_k); /* the lever matters */
    }
    gsl_rng_free(r);
}
END_TEST

/* The wall-stress means' errors leave out the change of the momentum moment over each window: a
 * viscosity series of white noise plus that change (which alone makes the windows anticorrelate)
 * gets exactly the error of the white noise; the other sign, or a wrong scale, does not. */
START_TEST(wall_stress_error_leaves_out_the_moment)
{
    static const char text[] = "[box]\ncells_x = 30\ncells_y = 12\n[solvent]\ndt = 0.5\n"
                               "[walls]\nvelocity = 0.1\n[run]\nsteps = 3000\nsample_every = 10\n"
                               "discard = 0.1\n";
    mpc_scene sc;
    char err[MPC_SCENE_ERRLEN];
    ck_assert_int_eq(scene_parse("t.ini", text, 0, NULL, &sc, err, sizeof err), 0);
    mpc_observables o;
    obs_init(&o, &sc, 0);
    const double per_eta = 1 / (30.0 * 12 * 0.5 * 10 * (2 * 0.1 / 12));
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    enum { N = 300, K0 = 30 }; /* samples, and those discarded (discard 0.1) */
    double noise[N], M = 0, raw[N];
    for (int k = 0; k < N; k++) {
        double M_new = 40 * gsl_ran_gaussian(r, 1);
        noise[k] = 4 + 0.3 * gsl_ran_gaussian(r, 1);
        raw[k] = noise[k] + per_eta * (M_new - M);
        M = M_new;
        obs_set1(&o, OBS_VISCOSITY, raw[k]);
        obs_set1(&o, OBS_MOMENTUM_MOMENT, M);
        obs_commit(&o, NULL, 10L * (k + 1), 5.0 * (k + 1));
    }
    obs_summarize(&o);
    mpc_obs_stat st = obs_stat(&o, OBS_VISCOSITY, 0);
    double want = stats_mean_error(noise + K0, N - K0).err;
    double naive = stats_mean_error(raw + K0, N - K0).err;
    printf("wall-stress error without the moment %.4g (white noise %.4g, with it %.4g)\n", st.err,
           want, naive);
    ck_assert_double_eq_tol(st.err, want, 1e-12 * want);
    ck_assert_double_eq_tol(st.mean, stats_mean(raw + K0, N - K0), 1e-12); /* the mean keeps it */
    ck_assert(fabs(naive / want - 1) > 0.5);
    obs_destroy(&o);
    gsl_rng_free(r);
}
END_TEST

START_TEST(profile_fit_recovers_a_parabola)
{
    double u[20];
    for (int j = 0; j < 20; j++) {
        double y = j + 0.5;
        u[j] = 0.003 * y * (20 - y) + 0.01 * (y - 10) - 0.2;
    }
    double A, C, B;
    ck_assert_int_eq(stats_fit_profile(u, 20, 2, 1, &A, &C, &B), 0);
    ck_assert_double_eq_tol(A, 0.003, 1e-12);
    ck_assert_double_eq_tol(C, 0.01, 1e-12);
    ck_assert_double_eq_tol(B, -0.2, 1e-12);
    ck_assert_int_eq(stats_fit_profile(u, 4, 2, 1, &A, &C, &B), -1);
}
END_TEST

/* The error model (stats.h) on AR(1) series x_i = phi x_{i-1} + sqrt(1 - phi^2) e_i of known
 * tau_int = (1 + phi) / (2 (1 - phi)), at the sample counts of a sweep point (100-300): over 2000
 * replicas the rms of the quoted error is within 20 % of the exact error of the mean wherever the
 * series holds at least 10 independent samples (measured: within 6 %), and a series with fewer is
 * flagged too short in most replicas. */
START_TEST(mean_error_of_ar1_series)
{
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    enum { REPS = 2000, NMAX = 300, BURN = 200 };
    static double v[NMAX + BURN];
    const double taus[] = {0.5, 1, 2, 5, 10};
    const size_t ns[] = {100, 200, 300};
    for (size_t a = 0; a < sizeof taus / sizeof taus[0]; a++)
        for (size_t b = 0; b < sizeof ns / sizeof ns[0]; b++) {
            double tau = taus[a], phi = (2 * tau - 1) / (2 * tau + 1), sum = 0;
            size_t n = ns[b];
            for (size_t k = 1; k < n; k++)
                sum += (1 - (double)k / n) * pow(phi, (double)k);
            double exact = sqrt((1 + 2 * sum) / n), q2 = 0, taus_sum = 0;
            int flagged = 0;
            for (int rep = 0; rep < REPS; rep++) {
                v[0] = gsl_ran_gaussian(r, 1);
                for (size_t i = 1; i < n + BURN; i++)
                    v[i] = phi * v[i - 1] + sqrt(1 - phi * phi) * gsl_ran_gaussian(r, 1);
                mpc_mean_error e = stats_mean_error(v + BURN, n);
                q2 += e.err * e.err;
                taus_sum += e.tau;
                flagged += e.too_short;
            }
            double ratio = sqrt(q2 / REPS) / exact, independent = n / (2 * tau);
            printf("AR(1) tau %4.1f n %3zu (%3.0f independent): quoted/exact %.3f, tau est %.2f, "
                   "flagged %4.1f%%\n", tau, n, independent, ratio, taus_sum / REPS,
                   100.0 * flagged / REPS);
            if (independent >= STATS_MIN_INDEPENDENT)
                ck_assert(fabs(ratio - 1) < 0.2);
            if (independent >= 2 * STATS_MIN_INDEPENDENT)
                ck_assert(flagged < REPS / 10);
            if (independent < STATS_MIN_INDEPENDENT)
                ck_assert(flagged > REPS / 2);
        }
    /* a random walk never decorrelates: too short, however many samples */
    v[0] = 0;
    for (int i = 1; i < NMAX; i++)
        v[i] = v[i - 1] + gsl_ran_gaussian(r, 1);
    ck_assert(stats_mean_error(v, NMAX).too_short);
    gsl_rng_free(r);
}
END_TEST

/* White noise hiding a weak slow part (an AR(1) of tau 15 samples with 6 % of the variance, as a
 * vesicle's orientation modulates its eta_I): at the 160 samples of a paper-case point the
 * automatic window stops within a few samples and quotes 23 % too little (the paper case's seeds:
 * 0.29 against 0.38 with the window below); a window of at least 20 samples (1 tau_c there) is
 * within 20 % of the exact error (0.90 of it). */
START_TEST(mean_error_sees_a_slow_part_with_a_minimum_window)
{
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    enum { REPS = 2000, N = 160, BURN = 200 };
    static double v[N + BURN];
    const double tau = 15, phi = (2 * tau - 1) / (2 * tau + 1), slow = 0.06;
    double sum = 0;
    for (size_t k = 1; k < N; k++)
        sum += (1 - (double)k / N) * pow(phi, (double)k);
    double exact = sqrt((1 + slow * (1 + 2 * sum)) / N), q0 = 0, q20 = 0;
    for (int rep = 0; rep < REPS; rep++) {
        double s = gsl_ran_gaussian(r, 1);
        for (size_t i = 0; i < N + BURN; i++) {
            s = phi * s + sqrt(1 - phi * phi) * gsl_ran_gaussian(r, 1);
            v[i] = gsl_ran_gaussian(r, 1) + sqrt(slow) * s;
        }
        double e0 = stats_mean_error(v + BURN, N).err, e20 = stats_mean_error_window(v + BURN, N, 20).err;
        q0 += e0 * e0;
        q20 += e20 * e20;
    }
    double r0 = sqrt(q0 / REPS) / exact, r20 = sqrt(q20 / REPS) / exact;
    printf("white + slow part: quoted/exact %.3f (automatic window), %.3f (at least 20 samples)\n", r0, r20);
    ck_assert(r0 < 0.8);
    ck_assert(fabs(r20 - 1) < 0.2);
    gsl_rng_free(r);
}
END_TEST

START_TEST(theory_values)
{
    /* paper eq. (3) at n = 10, dt = 0.1: 0.01 (100/9 - 5)/0.1 + 8.6/2.4 */
    ck_assert_double_eq_tol(theory_viscosity_at_plus_a(10, 0.1, 1, 1), 0.1 * (100.0 / 9 - 5) + 8.6 / 2.4,
                            1e-12);
    /* AT-a at n = 10, dt = 0.1 (w = 9 + e^-10): (10/w - 1/2) + w/1.2 = 8.1111 */
    double w = 9 + exp(-10);
    ck_assert_double_eq_tol(theory_viscosity_at_minus_a(10, 0.1, 1, 1), 10 / w - 0.5 + w / 1.2, 1e-12);
    /* SRD at 90 degrees: (1/2)(10/w - 1) + w/1.2 */
    ck_assert_double_eq_tol(theory_viscosity_srd(10, 0.1, 1, 1, M_PI / 2), 0.5 * (10 / w - 1) + w / 1.2,
                            1e-12);
    ck_assert_double_eq_tol(theory_retention(10, 1), 0.15 * (1 - exp(-10)) - 0.5 * exp(-10), 1e-15);
    ck_assert_double_eq_tol(theory_diffusion(10, 1, 1, 1), 20 / (17 + 13 * exp(-10)) - 0.5, 1e-12);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("kernels");
    TCase *tc = tcase_create("kernels");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, collision_conserves_momentum_and_angular_momentum);
    tcase_add_test(tc, kinetic_energy_weighs_the_species);
    tcase_add_test(tc, at_minus_a_conserves_momentum_only);
    tcase_add_test(tc, single_particle_cell_is_unchanged);
    tcase_add_test(tc, maxwell_boltzmann_draw_has_right_moments);
    tcase_add_test(tc, bounce_back_reverses_velocity_and_counts_momentum);
    tcase_add_test(tc, streaming_without_walls_is_periodic);
    tcase_add_test(tc, binning_sorts_by_shifted_cell);
    tcase_add_test(tc, deferred_binning_matches_one_pass);
    tcase_add_test(tc, wall_collision_momentum_is_accounted);
    tcase_add_test(tc, strip_is_the_momentum_balance);
    tcase_add_test(tc, strip_box_takes_the_strain_from_its_ramps);
    tcase_add_test(tc, box_lever_is_the_integral_of_its_weight);
    tcase_add_test(tc, strip_contour_takes_the_strain_from_its_ramps);
    tcase_add_test(tc, mean_collision_virial_is_the_draws_average);
    tcase_add_test(tc, profile_fit_recovers_a_parabola);
    tcase_add_test(tc, mean_error_of_ar1_series);
    tcase_add_test(tc, mean_error_sees_a_slow_part_with_a_minimum_window);
    tcase_add_test(tc, wall_stress_error_leaves_out_the_moment);
    tcase_add_test(tc, theory_values);
    suite_add_tcase(s, tc);
    return unittest_run(s);
}
