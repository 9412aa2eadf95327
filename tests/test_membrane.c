/* Membrane kernels on hand-built rings: forces against central differences of the energies,
 * energy conservation of Verlet, exact conservation in the rough-disk scattering, the mode
 * decomposition on a known shape, and shape observables. */
#include <check.h>
#include <gsl/gsl_randist.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "couple.h"
#include "membrane.h"
#include "modes.h"
#include "mpitest.h"
#include "vesicle.h"

static void irregular_ring(mpc_membrane *m, gsl_rng *r, int n)
{
    membrane_init(m, n);
    membrane_ellipse(m, 2.0, 0.8, 5.0, 3.0);
    for (int i = 0; i < n; i++) {
        m->x[i] += 0.2 * m->r0 * (gsl_rng_uniform(r) - 0.5);
        m->y[i] += 0.2 * m->r0 * (gsl_rng_uniform(r) - 0.5);
    }
    m->mass = 3;
}

static void check_forces(double kappa_h, double kappa, double kappa_s)
{
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    mpc_membrane m;
    irregular_ring(&m, r, 40);
    m.kappa_h = kappa_h;
    m.kappa = kappa;
    m.kappa_s = kappa_s;
    m.s0 = 0.9 * polygon_area(m.n, m.x, m.y);
    membrane_forces(&m);
    double fmax = 0;
    for (int i = 0; i < m.n; i++)
        fmax = fmax > hypot(m.fx[i], m.fy[i]) ? fmax : hypot(m.fx[i], m.fy[i]);
    ck_assert(fmax > 0);
    const double h = 1e-6 * m.r0;
    double fx[40], fy[40];
    for (int i = 0; i < m.n; i++) {
        fx[i] = m.fx[i];
        fy[i] = m.fy[i];
    }
    for (int i = 0; i < m.n; i++)
        for (int c = 0; c < 2; c++) {
            double *q = c ? &m.y[i] : &m.x[i], q0 = *q;
            *q = q0 + h;
            double ep = membrane_energy(&m);
            *q = q0 - h;
            double em = membrane_energy(&m);
            *q = q0;
            double fd = -(ep - em) / (2 * h), f = c ? fy[i] : fx[i];
            ck_assert_msg(fabs(fd - f) < 1e-6 * fmax, "bead %d comp %d: force %.10g, -dU/dr %.10g", i,
                          c, f, fd);
        }
    membrane_destroy(&m);
    gsl_rng_free(r);
}

START_TEST(bond_force_is_minus_gradient) { check_forces(300, 0, 0); }
END_TEST
START_TEST(bending_force_is_minus_gradient) { check_forces(0, 13.2, 0); }
END_TEST
START_TEST(area_force_is_minus_gradient) { check_forces(0, 0, 4e-4); }
END_TEST
START_TEST(all_forces_are_minus_gradient) { check_forces(300, 50, 4e-4); }
END_TEST

/* The isolated ring of the Verlet tests: 96 beads on an S* = 0.9 ellipse of R0 = 3, kappa/(kT R0) =
 * 6.58, kappa_h = 300, velocities at kT (a fixed seed). Returns the fastest mode's frequency,
 * bending's 4 sqrt(kappa / (m r0^3)). */
static double isolated_ring(mpc_membrane *m)
{
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    membrane_init(m, 96);
    membrane_ellipse(m, 3.0, 0.9, 10, 10);
    m->mass = 3;
    m->kappa_h = 300;
    m->kappa = 6.58 * 3.0;
    m->kappa_s = 4e-4;
    m->s0 = 0.9 * M_PI * 9;
    for (int i = 0; i < m->n; i++) {
        m->vx[i] = gsl_ran_gaussian(r, sqrt(1 / m->mass));
        m->vy[i] = gsl_ran_gaussian(r, sqrt(1 / m->mass));
    }
    gsl_rng_free(r);
    membrane_forces(m);
    return 4 * sqrt(m->kappa / (m->mass * pow(m->r0, 3)));
}

/* What n_sub buys (docs/accuracy.md, c): the isolated ring of verlet_conserves_energy at several
 * omega dt_p (omega the fastest mode; the paper case runs 0.130 at n_sub = 64, and n_sub scales as
 * 1/(omega dt_p)). Verlet's energy error is bounded and second order: the rms of E - E0 over
 * 20000 substeps falls by 4 when the step halves, with no drift below omega dt_p = 1. */
START_TEST(verlet_energy_error_against_step)
{
    static const double steps[] = {0.05, 0.1, 0.2, 0.5, 1.0};
    double rms[5];
    printf("verlet energy error of an isolated ring (96 beads, kT): omega dt_p, rms |E - E0| / K0, "
           "drift / K0 over 20000 substeps\n");
    for (int k = 0; k < 5; k++) {
        mpc_membrane m;
        double omega = isolated_ring(&m);
        mpc_geometry geo = {.lx = 100, .ly = 100, .walls = 0};
        mpc_wall_momentum dp = {{0, 0}, {0, 0}};
        double dtp = steps[k] / omega;
        double e0 = membrane_energy(&m) + membrane_kinetic(&m), k0 = membrane_kinetic(&m);
        double sum2 = 0, first = 0, last = 0;
        const int blocks = 200, per = 100;
        for (int b = 0; b < blocks; b++) {
            membrane_verlet(&m, dtp, per, &geo, &dp);
            double e = membrane_energy(&m) + membrane_kinetic(&m);
            sum2 += (e - e0) * (e - e0);
            if (b < 20)
                first += e / 20;
            if (b >= blocks - 20)
                last += e / 20;
        }
        rms[k] = sqrt(sum2 / blocks) / k0;
        printf("  %.2f  %.3e  %.3e\n", steps[k], rms[k], fabs(last - first) / k0);
        if (steps[k] < 1)
            ck_assert(fabs(last - first) / k0 < 0.2 * rms[k]); /* measured: at most 0.05 */
        membrane_destroy(&m);
    }
    /* second order: halving the step divides the error by about 4 */
    ck_assert(rms[1] / rms[0] > 3 && rms[1] / rms[0] < 5.3);
    ck_assert(rms[2] / rms[1] > 3 && rms[2] / rms[1] < 5.3);
}
END_TEST

/* Isolated ring with thermal velocities: total energy under Verlet stays bounded, no drift, over
 * hundreds of periods of the fastest mode. */
START_TEST(verlet_conserves_energy)
{
    mpc_membrane m;
    double omega = isolated_ring(&m);
    mpc_geometry geo = {.lx = 100, .ly = 100, .walls = 0};
    mpc_wall_momentum dp = {{0, 0}, {0, 0}};
    double dtp = 0.2 / omega; /* omega dtp = 0.2 */
    double e0 = membrane_energy(&m) + membrane_kinetic(&m), k0 = membrane_kinetic(&m);
    double first = 0, last = 0, dev = 0;
    const int blocks = 200, per = 100;
    for (int b = 0; b < blocks; b++) {
        membrane_verlet(&m, dtp, per, &geo, &dp);
        double e = membrane_energy(&m) + membrane_kinetic(&m);
        dev = fmax(dev, fabs(e - e0));
        if (b < 20)
            first += e / 20;
        if (b >= blocks - 20)
            last += e / 20;
    }
    printf("verlet: %d substeps (%.0f periods of the fastest mode), max |E - E0| = %.2e of K0, "
           "drift %.2e of K0\n",
           blocks * per, blocks * per * dtp * omega / (2 * M_PI), dev / k0, fabs(last - first) / k0);
    ck_assert(dev < 5e-3 * k0);
    ck_assert(fabs(last - first) < 1e-3 * k0);
    membrane_destroy(&m);
}
END_TEST

/* The ring's Hamiltonian sampled canonically (velocity Verlet with an Andersen thermostat on the
 * beads, no solvent): the shape spectrum follows <(a_n^2 + b_n^2)/2> = kT R / (pi kappa (n^2-1)^2)
 * (the paper's soft area term leaves the tension ~0), bond extensions have variance kT / k_s and
 * beads kinetic energy kT. kappa/(kT R0) = 65.8 keeps the amplitudes in the linear regime. */
START_TEST(canonical_ring_spectrum_follows_theory)
{
    const int n = 96;
    const double R0 = 3.0, kT = 1.0;
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, 3);
    mpc_membrane m;
    membrane_init(&m, n);
    membrane_ellipse(&m, R0, 0.996, 50, 50);
    m.mass = 3;
    m.kappa_h = 300 * kT;
    m.kappa = 65.8 * kT * R0;
    m.kappa_s = 4e-4 * kT;
    m.s0 = 0.996 * M_PI * R0 * R0;
    mpc_geometry geo = {.lx = 1000, .ly = 1000, .walls = 0};
    mpc_wall_momentum dp = {{0, 0}, {0, 0}};
    double omega = 4 * sqrt(m.kappa / (m.mass * pow(m.r0, 3))), dtp = 0.2 / omega;
    membrane_forces(&m);
    mpc_modes *md = modes_create(n, 12);
    enum { BLOCKS = 40 };
    double a[13], b[13], block[BLOCKS][11] = {{0}}, kin = 0, bond = 0, radius = 0;
    long samples = 0;
    const long equil = 100000, per_block = 110000, every = 100;
    for (long step = 0; step < equil + BLOCKS * per_block; step++) {
        membrane_verlet(&m, dtp, 1, &geo, &dp);
        for (int i = 0; i < n; i++)
            if (gsl_rng_uniform(r) < 0.001) {
                m.vx[i] = gsl_ran_gaussian(r, sqrt(kT / m.mass));
                m.vy[i] = gsl_ran_gaussian(r, sqrt(kT / m.mass));
            }
        if (step < equil || step % every)
            continue;
        int k = (int)((step - equil) / per_block);
        radius += modes_compute(md, &m, a, b);
        for (int q = 2; q <= 10; q++)
            block[k][q] += 0.5 * (a[q] * a[q] + b[q] * b[q]) / (per_block / every);
        kin += membrane_kinetic(&m) / n;
        for (int i = 0; i < n; i++) {
            int im = i ? i - 1 : n - 1;
            double e = hypot(m.x[i] - m.x[im], m.y[i] - m.y[im]) - m.r0;
            bond += e * e / n;
        }
        samples++;
    }
    radius /= samples;
    double c = kT * radius / (M_PI * m.kappa);
    for (int q = 2; q <= 10; q++) {
        double mean = 0, sq = 0;
        for (int k = 0; k < BLOCKS; k++) {
            mean += block[k][q] / BLOCKS;
            sq += block[k][q] * block[k][q] / BLOCKS;
        }
        double err = sqrt((sq - mean * mean) / (BLOCKS - 1)), th = c / ((q * q - 1.0) * (q * q - 1.0));
        printf("canonical ring n = %2d: %.4e +- %.1e, theory %.4e (%+.1f%%)\n", q, mean, err, th,
               100 * (mean / th - 1));
        ck_assert(err < 0.1 / 3 * th);
        ck_assert_msg(fabs(mean / th - 1) < 0.10, "mode %d off by %.1f%%", q, 100 * (mean / th - 1));
    }
    double ks = m.kappa_h / (m.r0 * m.r0);
    printf("canonical ring: bead kinetic energy %.4f kT, bond variance %.4f kT/k_s\n", kin / samples,
           bond / samples * ks / kT);
    ck_assert(fabs(kin / samples / kT - 1) < 0.02);
    ck_assert(fabs(bond / samples * ks / kT - 1) < 0.05);
    modes_destroy(&md);
    membrane_destroy(&m);
    gsl_rng_free(r);
}
END_TEST

START_TEST(three_body_scattering_conserves_exactly)
{
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    for (int t = 0; t < 1000; t++) {
        double m[3] = {0.1 + 10 * gsl_rng_uniform(r), 3, 3}, x[3], y[3], vx[3], vy[3];
        for (int l = 0; l < 3; l++) {
            x[l] = 5 + 0.1 * gsl_rng_uniform(r);
            y[l] = 3 + 0.1 * gsl_rng_uniform(r);
            vx[l] = gsl_ran_gaussian(r, 1);
            vy[l] = gsl_ran_gaussian(r, 1);
        }
        double p0[2] = {0, 0}, l0 = 0, e0 = 0, p1[2] = {0, 0}, l1 = 0, e1 = 0;
        for (int l = 0; l < 3; l++) {
            p0[0] += m[l] * vx[l];
            p0[1] += m[l] * vy[l];
            l0 += m[l] * (x[l] * vy[l] - y[l] * vx[l]);
            e0 += 0.5 * m[l] * (vx[l] * vx[l] + vy[l] * vy[l]);
        }
        double vx0 = vx[0];
        couple_three_body(m, x, y, vx, vy);
        for (int l = 0; l < 3; l++) {
            p1[0] += m[l] * vx[l];
            p1[1] += m[l] * vy[l];
            l1 += m[l] * (x[l] * vy[l] - y[l] * vx[l]);
            e1 += 0.5 * m[l] * (vx[l] * vx[l] + vy[l] * vy[l]);
        }
        ck_assert_double_eq_tol(p1[0], p0[0], 1e-12);
        ck_assert_double_eq_tol(p1[1], p0[1], 1e-12);
        ck_assert_double_eq_tol(l1, l0, 1e-11);
        ck_assert_double_eq_tol(e1, e0, 1e-12 * (1 + e0));
        ck_assert(vx[0] != vx0);
    }
    gsl_rng_free(r);
}
END_TEST

/* A particle flying into a bead scatters once, is flagged, and the total momentum (solvent plus
 * beads, the beads' change also reported in dp) is kept; one flying away is left alone. */
START_TEST(scatter_finds_approaching_particles)
{
    mpc_membrane m;
    membrane_init(&m, 64);
    membrane_ellipse(&m, 1.0, 0.95, 0.5, 5.0); /* straddles x = 0 of a periodic box of 20 */
    m.mass = 3;
    mpc_bead_grid g = {0};
    double rv = m.r0;
    bead_grid_build(&g, &m, rv, 20.0);
    mpc_solvent s;
    solvent_init(&s, 4);
    /* just inside bead 0's disk, moving towards it; and one moving away; and one far away */
    solvent_append(&s, m.x[0] - 0.5 * rv, m.y[0], 1.0, 0.0, 0);
    solvent_append(&s, m.x[0] - 0.5 * rv, m.y[0], -1.0, 0.0, 0);
    solvent_append(&s, 10.0, 5.0, 1.0, 0.0, 0);
    /* a bead at x < 0 is found from a particle wrapped to x near 20 */
    int jn = 0;
    for (int i = 0; i < m.n; i++)
        if (m.x[i] < m.x[jn])
            jn = i;
    ck_assert(m.x[jn] < 0);
    solvent_append(&s, m.x[jn] + 20 + 0.5 * rv, m.y[jn], -1.0, 0.0, 0);
    /* the same from a ring three periods away (its unwrapped x after drifting) */
    mpc_bead_grid far = {0};
    for (int i = 0; i < m.n; i++)
        m.x[i] += 60;
    bead_grid_build(&far, &m, rv, 20.0);
    ck_assert_int_eq(bead_grid_nearest(&far, &m, bead_grid_image(&far, s.x[3]), s.y[3], NULL), jn);
    for (int i = 0; i < m.n; i++)
        m.x[i] -= 60;
    bead_grid_destroy(&far);
    double dpx[64] = {0}, dpy[64] = {0};
    unsigned char skip[4] = {0};
    double p0 = s.vx[0] + s.vx[1] + s.vx[2] + s.vx[3];
    size_t events = couple_scatter(&s, &m, &g, dpx, dpy, skip, &(double){0});
    ck_assert_int_eq((int)events, 2);
    ck_assert(skip[0] && !skip[1] && !skip[2] && skip[3]);
    double p1 = s.vx[0] + s.vx[1] + s.vx[2] + s.vx[3], pb = 0;
    for (int i = 0; i < 64; i++)
        pb += dpx[i];
    ck_assert_double_eq_tol(p1 + pb, p0, 1e-12);
    ck_assert(s.vx[0] < 1.0);
    solvent_destroy(&s);
    bead_grid_destroy(&g);
    membrane_destroy(&m);
}
END_TEST

/* The map reverses the particle's velocity normal to the line j-k relative to the segment velocity
 * interpolated at the particle's projection (the property the normal coupling rests on). */
START_TEST(three_body_map_reverses_normal_velocity)
{
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    double worst = 0;
    for (int t = 0; t < 10000; t++) {
        double m[3] = {0.1 + 15 * gsl_rng_uniform(r), 3, 3}, x[3], y[3], vx[3], vy[3];
        double l = 0.05 + 0.3 * gsl_rng_uniform(r), phi = 2 * M_PI * gsl_rng_uniform(r);
        x[1] = 5 + gsl_rng_uniform(r);
        y[1] = 3 + gsl_rng_uniform(r);
        x[2] = x[1] + l * cos(phi);
        y[2] = y[1] + l * sin(phi);
        double tp = -0.5 + 2 * gsl_rng_uniform(r), dn = l * (gsl_rng_uniform(r) - 0.5);
        double ex = cos(phi), ey = sin(phi), nx = ey, ny = -ex;
        x[0] = x[1] + tp * l * ex + dn * nx;
        y[0] = y[1] + tp * l * ey + dn * ny;
        for (int q = 0; q < 3; q++) {
            vx[q] = gsl_ran_gaussian(r, q ? 0.6 : 2);
            vy[q] = gsl_ran_gaussian(r, q ? 0.6 : 2);
        }
        double t_ = ((x[0] - x[1]) * ex + (y[0] - y[1]) * ey) / l;
        double u0 = (vx[0] - (1 - t_) * vx[1] - t_ * vx[2]) * nx +
                    (vy[0] - (1 - t_) * vy[1] - t_ * vy[2]) * ny;
        couple_three_body(m, x, y, vx, vy);
        double u1 = (vx[0] - (1 - t_) * vx[1] - t_ * vx[2]) * nx +
                    (vy[0] - (1 - t_) * vy[1] - t_ * vy[2]) * ny;
        double dev = fabs(u1 + u0) / (1 + fabs(u0));
        worst = dev > worst ? dev : worst;
        ck_assert_msg(dev < 1e-12, "case %d: normal velocity %.17g -> %.17g", t, u0, u1);
    }
    printf("three-body map: normal relative velocity reversed to %.1e\n", worst);
    gsl_rng_free(r);
}
END_TEST

static void totals(const mpc_solvent *s, const mpc_membrane *m, const double *sx, double out[4])
{
    out[0] = out[1] = out[2] = out[3] = 0;
    for (size_t i = 0; i < s->n; i++) {
        double mi = s->mass[s->species[i]], x = sx ? sx[i] : s->x[i];
        out[0] += mi * s->vx[i];
        out[1] += mi * s->vy[i];
        out[2] += mi * (x * s->vy[i] - s->y[i] * s->vx[i]);
        out[3] += 0.5 * mi * (s->vx[i] * s->vx[i] + s->vy[i] * s->vy[i]);
    }
    for (int j = 0; j < m->n; j++) {
        out[0] += m->mass * m->vx[j];
        out[1] += m->mass * m->vy[j];
        out[2] += m->mass * (m->x[j] * m->vy[j] - m->y[j] * m->vx[j]);
        out[3] += 0.5 * m->mass * (m->vx[j] * m->vx[j] + m->vy[j] * m->vy[j]);
    }
}

/* sum m v_x y over solvent and beads: its change in a coupling step is minus the events' virial
 * (the stress strip's events part, stressstrip.h) */
static double moment_xy(const mpc_solvent *s, const mpc_membrane *m)
{
    double g = 0;
    for (size_t i = 0; i < s->n; i++)
        g += s->mass[s->species[i]] * s->vx[i] * s->y[i];
    for (int j = 0; j < m->n; j++)
        g += m->mass * m->vx[j] * m->y[j];
    return g;
}

/* The normal coupling on a rough, hot ring with a crowd of particles of both species on both sides
 * of the membrane (some on the wrong side): momentum, angular momentum and energy of solvent plus
 * beads are kept to round-off, the beads' change is reported in dp, every particle that was
 * approaching its bond within r_v is left receding, and wrong-side particles are sent back. */
START_TEST(normal_coupling_conserves_and_sends_back)
{
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    mpc_membrane m;
    irregular_ring(&m, r, 48);
    for (int j = 0; j < m.n; j++) {
        m.vx[j] = gsl_ran_gaussian(r, 0.6);
        m.vy[j] = gsl_ran_gaussian(r, 0.6);
    }
    double rv = m.r0, lx = 40;
    mpc_bead_grid g = {0};
    bead_grid_build_margin(&g, &m, rv, COUPLE_RETURN_REACH * rv, lx);
    mpc_solvent s;
    solvent_init(&s, 4000);
    s.mass[0] = 1;
    s.mass[1] = 0.1;
    for (int q = 0; q < 4000; q++) {
        int j = (int)gsl_rng_uniform_int(r, (unsigned long)m.n);
        double ang = 2 * M_PI * gsl_rng_uniform(r), d = 1.6 * rv * gsl_rng_uniform(r);
        double x = m.x[j] + d * cos(ang), y = m.y[j] + d * sin(ang);
        int in = polygon_contains(m.n, m.x, m.y, x, y);
        int species = gsl_rng_uniform(r) < 0.1 ? !in : in; /* a tenth on the wrong side */
        double sd = species ? sqrt(10.0) : 1.0;
        solvent_append(&s, x, y, gsl_ran_gaussian(r, sd), gsl_ran_gaussian(r, sd), species);
    }
    double before[4], after[4], dp[2] = {0, 0};
    totals(&s, &m, NULL, before);
    double *bvx = malloc(m.n * sizeof *bvx), *bvy = malloc(m.n * sizeof *bvy);
    for (int j = 0; j < m.n; j++) {
        bvx[j] = m.vx[j];
        bvy[j] = m.vy[j];
    }
    double dpx[48] = {0}, dpy[48] = {0};
    unsigned char *skip = calloc(s.n, 1);
    mpc_couple_bounds bd = {.dt = 1.0, .lx = lx, .ly = 0, .sx = 0, .col0 = 0, .ncols = 0};
    mpc_couple_counts counts = {0};
    double g0 = moment_xy(&s, &m);
    /* scattered particles join the collision (the default), those sent back skip it */
    size_t events = couple_scatter_normal(&s, &m, &g, &bd, dpx, dpy, skip, 0, NULL, &counts);
    totals(&s, &m, NULL, after);
    /* the virial of the events and hops is the moment's change, to round-off */
    double dg = moment_xy(&s, &m) - g0;
    printf("normal coupling: events' virial %.6g, change of sum m v_x y %.6g\n", counts.virial, dg);
    ck_assert(fabs(counts.virial) > 1);
    ck_assert_double_eq_tol(counts.virial, -dg, 1e-10 * fabs(g0));
    for (int j = 0; j < m.n; j++) {
        dp[0] += dpx[j];
        dp[1] += dpy[j];
        ck_assert_double_eq_tol(dpx[j], m.mass * (m.vx[j] - bvx[j]), 1e-12);
        ck_assert_double_eq_tol(dpy[j], m.mass * (m.vy[j] - bvy[j]), 1e-12);
    }
    printf("normal coupling: %zu events, %lld wrong side, %lld returned; dP (%.1e, %.1e), dL %.1e, "
           "dE %.1e\n",
           events, counts.wrong_side, counts.returned, after[0] - before[0], after[1] - before[1],
           after[2] - before[2], after[3] - before[3]);
    fflush(stdout);
    ck_assert(events > 500);
    ck_assert(counts.wrong_side > 100 && counts.returned > counts.wrong_side / 2);
    long flagged = 0;
    for (size_t i = 0; i < s.n; i++)
        flagged += skip[i];
    ck_assert_int_eq(flagged, counts.wrong_side);
    ck_assert_double_eq_tol(after[0], before[0], 1e-11);
    ck_assert_double_eq_tol(after[1], before[1], 1e-11);
    ck_assert_double_eq_tol(after[2], before[2], 1e-10);
    ck_assert_double_eq_tol(after[3], before[3], 1e-11 * before[3]);
    /* a second pass over the same state finds no particle heading through its bond within r_v,
     * except the few that later events on their bond's beads turned round again */
    long heading = 0, near = 0, wrong = 0;
    for (size_t i = 0; i < s.n; i++) {
        mpc_bond_hit h;
        if (bead_grid_nearest_bond(&g, &m, bead_grid_image(&g, s.x[i]), s.y[i], 1.5 * rv, &h) < 0)
            continue;
        double sigma = s.species[i] ? -1 : 1;
        wrong += sigma * h.d < 0;
        if (h.dist2 >= rv * rv)
            continue;
        near++;
        double vsx = (1 - h.t) * m.vx[h.j] + h.t * m.vx[h.k], vsy = (1 - h.t) * m.vy[h.j] + h.t * m.vy[h.k];
        heading += sigma * ((s.vx[i] - vsx) * h.nx + (s.vy[i] - vsy) * h.ny) < 0;
    }
    printf("  after: %ld of %ld within r_v heading in, %ld on the wrong side\n", heading, near, wrong);
    fflush(stdout);
    ck_assert(heading < near / 5);
    ck_assert(wrong <= counts.wrong_side - counts.returned + counts.wrong_side / 20);
    free(skip);
    free(bvx);
    free(bvy);
    solvent_destroy(&s);
    bead_grid_destroy(&g);
    membrane_destroy(&m);
    gsl_rng_free(r);
}
END_TEST

/* The paper's leak, by hand: bond 0-1 stretched to 1.6 r0 and stretching (its beads moving apart
 * along it), a particle near the chord's middle heading slowly in. It is within r_v of both beads
 * but recedes from both centres, so the paper's trigger passes it (and a streaming step later it
 * is inside); the normal trigger scatters it and leaves it heading out relative to the bond. */
START_TEST(normal_trigger_catches_the_chord_leak)
{
    mpc_membrane m;
    membrane_init(&m, 32);
    membrane_ellipse(&m, 1.0, 0.99, 5.0, 5.0);
    m.mass = 3;
    double rv = m.r0;
    double ex = m.x[1] - m.x[0], ey = m.y[1] - m.y[0], l = hypot(ex, ey);
    ex /= l;
    ey /= l;
    double cx = 0.5 * (m.x[0] + m.x[1]), cy = 0.5 * (m.y[0] + m.y[1]), L = 1.6 * rv;
    m.x[0] = cx - 0.5 * L * ex;
    m.y[0] = cy - 0.5 * L * ey;
    m.x[1] = cx + 0.5 * L * ex;
    m.y[1] = cy + 0.5 * L * ey;
    m.vx[0] = -2 * ex;
    m.vy[0] = -2 * ey;
    m.vx[1] = 2 * ex;
    m.vy[1] = 2 * ey;
    double nx = ey, ny = -ex; /* outward */
    double px = cx + 0.3 * rv * nx, py = cy + 0.3 * rv * ny, vin = 0.5;
    for (int mode = 0; mode < 2; mode++) {
        mpc_membrane mm;
        membrane_init(&mm, m.n);
        for (int j = 0; j < m.n; j++) {
            mm.x[j] = m.x[j];
            mm.y[j] = m.y[j];
            mm.vx[j] = m.vx[j];
            mm.vy[j] = m.vy[j];
        }
        mm.mass = m.mass;
        mm.r0 = m.r0;
        mpc_bead_grid g = {0};
        bead_grid_build_margin(&g, &mm, rv, COUPLE_RETURN_REACH * rv, 20.0);
        mpc_solvent s;
        solvent_init(&s, 1);
        solvent_append(&s, px, py, -vin * nx, -vin * ny, 0);
        ck_assert(hypot(px - mm.x[0], py - mm.y[0]) < rv && hypot(px - mm.x[1], py - mm.y[1]) < rv);
        double dpx[32] = {0}, dpy[32] = {0};
        unsigned char skip[1] = {0};
        mpc_couple_bounds bd = {.dt = 0.05, .lx = 20.0};
        size_t ev = mode ? couple_scatter_normal(&s, &mm, &g, &bd, dpx, dpy, skip, 1, NULL, NULL)
                         : couple_scatter(&s, &mm, &g, dpx, dpy, skip, &(double){0});
        double un = s.vx[0] * nx + s.vy[0] * ny - 0.5 * ((mm.vx[0] + mm.vx[1]) * nx + (mm.vy[0] + mm.vy[1]) * ny);
        if (mode == 0) {
            ck_assert_int_eq((int)ev, 0);
            /* streamed on for 0.6 r_v / vin it is inside the ring: the leak */
            double tt = 0.6 * rv / vin;
            ck_assert(polygon_contains(mm.n, mm.x, mm.y, s.x[0] + tt * s.vx[0], s.y[0] + tt * s.vy[0]));
        } else {
            ck_assert_int_eq((int)ev, 1);
            ck_assert(skip[0]);
            ck_assert_double_eq_tol(un, vin, 1e-12);
        }
        solvent_destroy(&s);
        bead_grid_destroy(&g);
        membrane_destroy(&mm);
    }
    membrane_destroy(&m);
}
END_TEST

/* The cells a returned particle may reach: every point within pick_base + (v_max + s + 2 |u_wall|) dt
 * of a bead (the ring unwrapped two periods away and across the periodic seam) lies in a marked
 * cell of this rank's columns under the grid shift, and most cells are not marked. s, the particle's
 * speed during the step, is v_max where scattered particles skip the collision; where they join it,
 * K = 16 events of m_p = 3 beads at 3 times the fastest bead's speed (0.5) may have added
 * 2 K m_p / m (m = 0.1, the light inner fluid) times that speed squared to v_max^2. */
static void check_defer_mask(int skip_scattered)
{
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, 3);
    const double lx = 30, ly = 12, uw = 0.2;
    mpc_geometry geo = {.lx = lx, .ly = ly, .walls = 1};
    mpc_vesicle v = {0};
    membrane_init(&v.mem, 120);
    membrane_ellipse(&v.mem, 3.0, 0.8, 0.5 + 2 * lx, 6.0);
    v.pick_base = 0.25;
    v.vmax_all = 3.0;
    v.dt = 0.05;
    v.skip_scattered = skip_scattered;
    v.pick_vbead = 0.5;
    v.event_gain = 2 * 16 * 3 / 0.1;
    double vb = 3 * v.pick_vbead, s = skip_scattered ? v.vmax_all : sqrt(9 + 960 * vb * vb);
    const double reach = v.pick_base + (v.vmax_all + s + 2 * uw) * v.dt;
    for (int col0 = 0; col0 < 30; col0 += 25) { /* all columns; then 25..29 only */
        mpc_cells c;
        cells_init(&c, &geo, col0, col0 ? 5 : 30);
        unsigned char *mask = malloc(c.ncells);
        const double sx = 0.43, sy = -0.31;
        vesicle_defer_mask(&v, &c, sx, sy, uw, mask);
        long marked = 0, tried = 0;
        for (size_t k = 0; k < c.ncells; k++)
            marked += mask[k];
        /* not every cell: at most half of the whole box; of the 5 columns beside the ring, some */
        ck_assert(marked > 0 && marked < (long)c.ncells / (col0 ? 1 : 2));
        for (int t = 0; t < 100000; t++) {
            int j = (int)gsl_rng_uniform_int(r, (unsigned long)v.mem.n);
            double a = 2 * M_PI * gsl_rng_uniform(r), rho = reach * sqrt(gsl_rng_uniform(r));
            if (t % 10 == 0)
                rho = reach * (1 - 1e-9); /* at the edge */
            double x = fmod(v.mem.x[j] + rho * cos(a), lx), y = v.mem.y[j] + rho * sin(a);
            double X = wrap_periodic(x + sx, lx);
            int col = (int)X - col0, row = (int)(y + sy + 1.0);
            if (col < 0 || col >= c.ncols)
                continue;
            tried++;
            ck_assert_msg(mask[(size_t)col * c.nrows + row], "point %g %g (bead %d) not marked", x, y, j);
        }
        ck_assert(tried > 1000);
        free(mask);
        cells_destroy(&c);
    }
    membrane_destroy(&v.mem);
    gsl_rng_free(r);
}

START_TEST(defer_mask_covers_the_reach)
{
    check_defer_mask(1);
    check_defer_mask(0);
}
END_TEST

/* A followed grid (bins kept while the beads move a little) finds the same nearest bond within the
 * normal coupling's reach as a fresh build, for points all around a ring whose beads take random
 * steps: small ones (the bins kept) and, every fifth, one past the slack (rebuilt). Fails if the
 * follow's coverage condition is loosened (e.g. the slack doubled). */
START_TEST(followed_grid_matches_a_fresh_build)
{
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, 5);
    mpc_membrane m;
    irregular_ring(&m, r, 60);
    const double lx = 40, rv = m.r0, reach = COUPLE_RETURN_REACH * rv;
    mpc_bead_grid followed = {0}, fresh = {0};
    long compared = 0, found = 0;
    for (int round = 0; round < 40; round++) {
        double step = round % 5 == 4 ? 0.4 * rv : 0.05 * rv;
        for (int i = 0; i < m.n; i++) {
            m.x[i] += step * (2 * gsl_rng_uniform(r) - 1);
            m.y[i] += step * (2 * gsl_rng_uniform(r) - 1);
        }
        bead_grid_follow(&followed, &m, rv, reach, lx);
        bead_grid_build_margin(&fresh, &m, rv, reach, lx);
        for (int t = 0; t < 2000; t++) {
            int j = (int)gsl_rng_uniform_int(r, (unsigned long)m.n);
            double a = 2 * M_PI * gsl_rng_uniform(r), d = 2 * rv * gsl_rng_uniform(r);
            double x = m.x[j] + d * cos(a), y = m.y[j] + d * sin(a);
            mpc_bond_hit h1, h2;
            int b1 = bead_grid_nearest_bond(&followed, &m, bead_grid_image(&followed, x), y, reach, &h1);
            int b2 = bead_grid_nearest_bond(&fresh, &m, bead_grid_image(&fresh, x), y, reach, &h2);
            ck_assert_int_eq(b1, b2);
            if (b1 >= 0)
                ck_assert(h1.dist2 == h2.dist2 && h1.d == h2.d);
            compared++;
            found += b1 >= 0;
        }
    }
    ck_assert(found > compared / 4 && found < compared);
    bead_grid_destroy(&followed);
    bead_grid_destroy(&fresh);
    membrane_destroy(&m);
    gsl_rng_free(r);
}
END_TEST

/* The checks' look-ahead (mpc_couple_ahead) skips only particles that could not have been found: 16
 * checks on a ring whose beads are kicked and drift and particles that fly in between, with and
 * without it, give the same events and the same final state, bit for bit, while many particles
 * further out are not searched. Fails if a particle's room is overstated (e.g. ahead.moved = 0). */
START_TEST(look_ahead_changes_nothing)
{
    enum { NP = 3000, NB = 48 };
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, 9);
    mpc_membrane m[2];
    irregular_ring(&m[0], r, NB);
    irregular_ring(&m[1], r, NB);
    const double rv = m[0].r0, lx = 40, dtk = 0.02;
    mpc_solvent s[2];
    for (int k = 0; k < 2; k++) {
        solvent_init(&s[k], NP);
        s[k].mass[0] = s[k].mass[1] = 1;
    }
    for (int j = 0; j < NB; j++) {
        m[0].vx[j] = gsl_ran_gaussian(r, 0.6);
        m[0].vy[j] = gsl_ran_gaussian(r, 0.6);
    }
    for (int q = 0; q < NP; q++) {
        int j = (int)gsl_rng_uniform_int(r, NB);
        double ang = 2 * M_PI * gsl_rng_uniform(r), d = 4 * rv * gsl_rng_uniform(r);
        double x = m[0].x[j] + d * cos(ang), y = m[0].y[j] + d * sin(ang);
        int in = polygon_contains(NB, m[0].x, m[0].y, x, y);
        double vx = gsl_ran_gaussian(r, 0.3), vy = gsl_ran_gaussian(r, 0.3);
        for (int k = 0; k < 2; k++)
            solvent_append(&s[k], x, y, vx, vy, in);
    }
    for (int j = 0; j < NB; j++) {
        m[1].x[j] = m[0].x[j];
        m[1].y[j] = m[0].y[j];
        m[1].vx[j] = m[0].vx[j];
        m[1].vy[j] = m[0].vy[j];
    }
    static double room[NP];
    double dpx[2][NB] = {{0}}, dpy[2][NB] = {{0}};
    static unsigned char skip[2][NP];
    mpc_bead_grid g[2] = {{0}};
    mpc_couple_bounds bd = {.dt = 16 * dtk, .lx = lx};
    mpc_couple_ahead ahead = {.room = room, .since = dtk};
    long events[2] = {0, 0}, waiting = 0;
    for (int q = 0; q < 16; q++) {
        ahead.moved = 0;
        for (int j = 0; j < NB; j++) {
            double ax = 4 * gsl_rng_uniform(r) - 2, ay = 4 * gsl_rng_uniform(r) - 2, x0 = m[0].x[j],
                   y0 = m[0].y[j]; /* kicks that make the beads faster than the particles */
            for (int k = 0; k < 2; k++) {
                m[k].vx[j] += ax;
                m[k].vy[j] += ay;
                m[k].x[j] += m[k].vx[j] * dtk;
                m[k].y[j] += m[k].vy[j] * dtk;
            }
            ahead.moved = fmax(ahead.moved, hypot(m[0].x[j] - x0, m[0].y[j] - y0));
        }
        for (int k = 0; k < 2; k++) {
            for (size_t i = 0; i < s[k].n; i++) {
                s[k].x[i] += s[k].vx[i] * dtk;
                s[k].y[i] += s[k].vy[i] * dtk;
            }
            bead_grid_follow(&g[k], &m[k], rv, COUPLE_RETURN_REACH * rv, lx);
            events[k] += (long)couple_scatter_normal(&s[k], &m[k], &g[k], &bd, dpx[k], dpy[k], skip[k],
                                                     0, k ? NULL : &ahead, NULL);
        }
        for (size_t i = 0; i < NP; i++)
            waiting += room[i] > 0;
    }
    printf("look-ahead: %ld events in 16 checks, %.0f of %d particles not searched per check\n",
           events[0], waiting / 16.0, NP);
    ck_assert(events[0] > 100);
    ck_assert(waiting > 16 * NP / 10);
    ck_assert_int_eq(events[0], events[1]);
    for (size_t i = 0; i < NP; i++)
        ck_assert(s[0].x[i] == s[1].x[i] && s[0].vx[i] == s[1].vx[i] && s[0].vy[i] == s[1].vy[i]);
    for (int j = 0; j < NB; j++)
        ck_assert(m[0].vx[j] == m[1].vx[j] && m[0].vy[j] == m[1].vy[j]);
    for (int k = 0; k < 2; k++) {
        bead_grid_destroy(&g[k]);
        solvent_destroy(&s[k]);
        membrane_destroy(&m[k]);
    }
    gsl_rng_free(r);
}
END_TEST

/* The pick's radius search against brute force over the beads and their periodic images, for
 * radii from well inside one bin to several bins (beyond the grid's margin), points inside,
 * beside and far from the box, and a ring unwrapped two periods away; and its mask of bins. */
START_TEST(radius_search_matches_brute_force)
{
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, 11);
    mpc_membrane m;
    irregular_ring(&m, r, 60);
    const double lx = 16, rv = m.r0;
    for (int i = 0; i < m.n; i++)
        m.x[i] += 2 * lx; /* unwrapped far from the lab frame */
    mpc_bead_grid g = {0};
    bead_grid_build_margin(&g, &m, rv, COUPLE_RETURN_REACH * rv, lx);
    long hits = 0, misses = 0;
    for (int t = 0; t < 20000; t++) {
        double x = lx * gsl_rng_uniform(r), y = 7 * gsl_rng_uniform(r) - 0.5;
        double rad = rv * (0.2 + 6 * gsl_rng_uniform(r));
        int brute = 0;
        for (int i = 0; i < m.n && !brute; i++)
            for (int k = -3; k <= 3; k++) {
                double dx = m.x[i] - (x + k * lx), dy = m.y[i] - y;
                if (dx * dx + dy * dy < rad * rad)
                    brute = 1;
            }
        int got = bead_grid_any_within(&g, &m, x, y, rad);
        ck_assert_msg(got == brute, "(%.4f, %.4f), r = %.4f: grid %d, brute force %d", x, y, rad, got,
                      brute);
        hits += got;
        misses += !got;
    }
    ck_assert(hits > 1000 && misses > 1000); /* both answers exercised */
    /* The pick's mask: a point within r of a bead lies in the box, in a marked bin. */
    const double rm = 2.5 * rv;
    bead_grid_build_margin(&g, &m, rv, rm, lx);
    size_t nb = (size_t)g.nx * (size_t)g.ny, marked = 0;
    unsigned char *mask = malloc(nb);
    bead_grid_mark(&g, &m, rm, mask);
    for (size_t b = 0; b < nb; b++)
        marked += mask[b];
    ck_assert(marked > nb / 10 && marked < nb - nb / 10); /* a band, not the whole box */
    long inside = 0, skipped = 0;
    for (int t = 0; t < 20000; t++) {
        double x = lx * gsl_rng_uniform(r), y = 7 * gsl_rng_uniform(r) - 0.5;
        long b = bead_grid_bin(&g, x, y);
        int near = bead_grid_any_within(&g, &m, x, y, rm);
        ck_assert_msg(!near || (b >= 0 && mask[b]), "(%.4f, %.4f) within %.3f of a bead, bin %ld "
                      "not marked", x, y, rm, b);
        inside += near;
        skipped += b >= 0 && !mask[b];
    }
    ck_assert_msg(inside > 1000 && skipped > 300, "%ld near, %ld skipped", inside, skipped);
    free(mask);
    bead_grid_destroy(&g);
    membrane_destroy(&m);
    gsl_rng_free(r);
}
END_TEST

START_TEST(modes_recover_a_known_shape)
{
    const int n = 128;
    mpc_membrane m;
    membrane_init(&m, n);
    for (int i = 0; i < n; i++) {
        double phi = 2 * M_PI * (i + 0.3 * sin(3.0 * i)) / n;
        double rad = 2.0 * (1 + 0.05 * cos(3 * phi) + 0.02 * sin(5 * phi));
        m.x[i] = 7 + rad * cos(phi);
        m.y[i] = 4 + rad * sin(phi);
    }
    mpc_modes *md = modes_create(n, 10);
    double a[11], b[11];
    double R = modes_compute(md, &m, a, b);
    ck_assert_double_eq_tol(R, 2.0, 2e-3);
    ck_assert_double_eq_tol(a[3], 0.05, 2e-3);
    ck_assert_double_eq_tol(b[5], 0.02, 2e-3);
    ck_assert_double_eq_tol(a[2], 0, 2e-3);
    ck_assert_double_eq_tol(b[3], 0, 2e-3);
    modes_destroy(&md);
    membrane_destroy(&m);
}
END_TEST

START_TEST(ellipse_and_shape_observables)
{
    mpc_membrane m;
    membrane_init(&m, 480);
    membrane_ellipse(&m, 7.6, 0.8, 20, 10);
    mpc_shape s;
    membrane_shape(&m, &s);
    ck_assert_double_eq_tol(s.length / (2 * M_PI * 7.6), 1, 1e-4);
    ck_assert_double_eq_tol(s.area / (0.8 * M_PI * 7.6 * 7.6), 1, 1e-3);
    ck_assert_double_eq_tol(s.cx, 20, 1e-9);
    ck_assert_double_eq_tol(s.theta, 0, 1e-9);
    ck_assert(s.big > s.small);
    /* rotate by 30 degrees: the inclination follows */
    for (int i = 0; i < m.n; i++) {
        double dx = m.x[i] - 20, dy = m.y[i] - 10, c = cos(M_PI / 6), sn = sin(M_PI / 6);
        m.x[i] = 20 + c * dx - sn * dy;
        m.y[i] = 10 + sn * dx + c * dy;
    }
    membrane_shape(&m, &s);
    ck_assert_double_eq_tol(s.theta, M_PI / 6, 1e-9);
    ck_assert(polygon_contains(m.n, m.x, m.y, 20, 10));
    ck_assert(!polygon_contains(m.n, m.x, m.y, 20, 25));
    membrane_destroy(&m);
}
END_TEST

/* The rotation of a rigid ring: omega exactly, whatever its shape and drift. */
START_TEST(rotation_of_a_rigid_ring)
{
    mpc_membrane m;
    membrane_init(&m, 96);
    membrane_ellipse(&m, 5, 0.7, 12, 8);
    const double omega = -0.37, drift[2] = {0.8, -0.2};
    double cx, cy;
    membrane_center(&m, &cx, &cy);
    for (int i = 0; i < m.n; i++) {
        m.vx[i] = drift[0] - omega * (m.y[i] - cy);
        m.vy[i] = drift[1] + omega * (m.x[i] - cx);
    }
    ck_assert_double_eq_tol(membrane_rotation(&m), omega, 1e-14);
    for (int i = 0; i < m.n; i++) { /* a pure drift does not turn */
        m.vx[i] = drift[0];
        m.vy[i] = drift[1];
    }
    ck_assert_double_eq_tol(membrane_rotation(&m), 0, 1e-14);
    membrane_destroy(&m);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("membrane");
    TCase *tc = tcase_create("membrane");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, bond_force_is_minus_gradient);
    tcase_add_test(tc, bending_force_is_minus_gradient);
    tcase_add_test(tc, area_force_is_minus_gradient);
    tcase_add_test(tc, all_forces_are_minus_gradient);
    tcase_add_test(tc, verlet_conserves_energy);
    tcase_add_test(tc, verlet_energy_error_against_step);
    tcase_add_test(tc, canonical_ring_spectrum_follows_theory);
    tcase_add_test(tc, three_body_scattering_conserves_exactly);
    tcase_add_test(tc, scatter_finds_approaching_particles);
    tcase_add_test(tc, three_body_map_reverses_normal_velocity);
    tcase_add_test(tc, normal_coupling_conserves_and_sends_back);
    tcase_add_test(tc, normal_trigger_catches_the_chord_leak);
    tcase_add_test(tc, radius_search_matches_brute_force);
    tcase_add_test(tc, followed_grid_matches_a_fresh_build);
    tcase_add_test(tc, look_ahead_changes_nothing);
    tcase_add_test(tc, modes_recover_a_known_shape);
    tcase_add_test(tc, ellipse_and_shape_observables);
    tcase_add_test(tc, rotation_of_a_rigid_ring);
    tcase_add_test(tc, defer_mask_covers_the_reach);
    suite_add_tcase(s, tc);
    return unittest_run(s);
}
