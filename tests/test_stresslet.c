/* test_stresslet.c — the membrane stresslet on hand-built rings with closed-form answers. */
#include <check.h>
#include <math.h>

#include "membrane.h"
#include "mpitest.h"
#include "stresslet.h"

enum { N = 96 };
static const double A = 2.0, B = 1.0, PHI = M_PI / 4, C0X = 10.0, C0Y = 5.0;

/* An ellipse of semi-axes A > B tilted by PHI about (C0X, C0Y), beads equally spaced in t; order
 * +1 counter-clockwise, -1 clockwise. */
static void ring(mpc_membrane *m, int order)
{
    membrane_init(m, N);
    m->mass = 3;
    for (int i = 0; i < N; i++) {
        double t = order * 2 * M_PI * i / N, x = A * cos(t), y = B * sin(t);
        m->x[i] = C0X + x * cos(PHI) - y * sin(PHI);
        m->y[i] = C0Y + x * sin(PHI) + y * cos(PHI);
        m->fx[i] = m->fy[i] = m->vx[i] = m->vy[i] = 0;
    }
}

/* sum over beads of (x - X)(y - Y) on this ring: N/4 (A^2 - B^2) sin(2 PHI) */
static const double SUM_XY = N / 4.0 * (A * A - B * B);

START_TEST(virial_of_a_central_pull)
{
    /* Forces pulling every bead towards the centre (a stretched membrane pulling back): the
     * membrane resists the elongation along 45 degrees, so it adds to the shear stress. */
    mpc_membrane m;
    ring(&m, 1);
    const double k = 0.7;
    for (int i = 0; i < N; i++) {
        m.fx[i] = -k * (m.x[i] - C0X);
        m.fy[i] = -k * (m.y[i] - C0Y);
    }
    mpc_stresslet p = stresslet_parts(&m);
    ck_assert_double_eq_tol(p.virial, k * SUM_XY, 1e-10);
    ck_assert(p.virial > 0);
    ck_assert_double_eq_tol(p.kinetic, 0, 1e-14);
    membrane_destroy(&m);
}
END_TEST

START_TEST(kinetic_term_of_a_pure_strain)
{
    mpc_membrane m;
    ring(&m, 1);
    const double c = 0.3, drift = 4.0; /* a uniform drift must not matter */
    for (int i = 0; i < N; i++) {
        m.vx[i] = drift + c * (m.y[i] - C0Y);
        m.vy[i] = -drift + c * (m.x[i] - C0X);
    }
    mpc_stresslet p = stresslet_parts(&m);
    ck_assert_double_eq_tol(p.kinetic, -m.mass * c * c * SUM_XY, 1e-10);
    membrane_destroy(&m);
}
END_TEST

START_TEST(strip_part_keeps_the_drift)
{
    /* The strip sums lab-frame momentum fluxes: a ring drifting at U with a strain on top adds
     * -N m U_x U_y to the stresslet's kinetic term, which is relative to the drift. */
    mpc_membrane m;
    ring(&m, 1);
    const double c = 0.3, ux = 4.0, uy = -1.5, k = 0.7;
    for (int i = 0; i < N; i++) {
        m.vx[i] = ux + c * (m.y[i] - C0Y);
        m.vy[i] = uy + c * (m.x[i] - C0X);
        m.fx[i] = -k * (m.x[i] - C0X);
        m.fy[i] = -k * (m.y[i] - C0Y);
    }
    mpc_stresslet p = stresslet_parts(&m);
    double lab = 0;
    for (int i = 0; i < N; i++)
        lab -= m.mass * m.vx[i] * m.vy[i];
    ck_assert_double_eq_tol(stresslet_strip_part(&p), p.virial + lab, 1e-10);
    ck_assert_double_eq_tol(stresslet_strip_part(&p) - p.virial - p.kinetic, -N * m.mass * ux * uy, 1e-10);
    membrane_destroy(&m);
}
END_TEST

START_TEST(contour_term_is_twice_the_area_for_a_pure_strain)
{
    /* u = (y, x): oint (u_x n_y + u_y n_x) dl = oint r.n dl = 2 S, on either orientation */
    for (int order = -1; order <= 1; order += 2) {
        mpc_membrane m;
        ring(&m, order);
        for (int i = 0; i < N; i++) {
            m.vx[i] = m.y[i] - C0Y;
            m.vy[i] = m.x[i] - C0X;
        }
        mpc_stresslet p = stresslet_parts(&m);
        double area = fabs(polygon_area(N, m.x, m.y));
        ck_assert_double_eq_tol(p.contour, 2 * area, 1e-12 * area);
        ck_assert_double_eq_tol(stresslet_xy(&p, 2.0), p.virial + p.kinetic + 4 * area, 1e-12);
        membrane_destroy(&m);
    }
}
END_TEST

START_TEST(rigid_rotation_has_no_contour_term)
{
    mpc_membrane m;
    ring(&m, 1);
    const double omega = 0.9;
    for (int i = 0; i < N; i++) {
        m.vx[i] = 1.5 - omega * (m.y[i] - C0Y);
        m.vy[i] = omega * (m.x[i] - C0X);
    }
    mpc_stresslet p = stresslet_parts(&m);
    ck_assert_double_eq_tol(p.contour, 0, 1e-12);
    membrane_destroy(&m);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("stresslet");
    TCase *t = tcase_create("closed forms");
    tcase_add_test(t, virial_of_a_central_pull);
    tcase_add_test(t, kinetic_term_of_a_pure_strain);
    tcase_add_test(t, strip_part_keeps_the_drift);
    tcase_add_test(t, contour_term_is_twice_the_area_for_a_pure_strain);
    tcase_add_test(t, rigid_rotation_has_no_contour_term);
    suite_add_tcase(s, t);
    return unittest_run(s);
}
