/* The collision's counter-based Gaussians (rng_gaussian_pairs): their moments, their tails to 5
 * sigma, their independence within a pair, along the counter and across keys, and the property the
 * deferred collision relies on (pair k depends on the key and k only). Tolerances are 5 standard
 * errors of each estimate for N = 2^24 pairs. */
#include <check.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_sf_erf.h>
#include <math.h>
#include <stdlib.h>

#include "mpitest.h"
#include "rng.h"

#define NPAIRS (1u << 24)

static double *gx, *gy;

static void draw(uint64_t key)
{
    rng_gaussian_pairs(key, 0, NPAIRS, gx, gy);
}

static double correlation(const double *a, const double *b, size_t n)
{
    double s = 0;
    for (size_t i = 0; i < n; i++)
        s += a[i] * b[i];
    return s / (double)n;
}

START_TEST(pairs_have_normal_moments_and_tails)
{
    draw(0x243f6a8885a308d3ULL);
    const double N = 2.0 * NPAIRS;
    double m1 = 0, m2 = 0, m3 = 0, m4 = 0, largest = 0;
    long beyond[6] = {0}; /* |g| > 1..5 */
    for (size_t i = 0; i < 2 * (size_t)NPAIRS; i++) {
        double g = i < NPAIRS ? gx[i] : gy[i - NPAIRS], a = fabs(g), g2 = g * g;
        m1 += g;
        m2 += g2;
        m3 += g2 * g;
        m4 += g2 * g2;
        largest = a > largest ? a : largest;
        for (int k = 1; k <= 5; k++)
            beyond[k] += a > k;
    }
    m1 /= N, m2 /= N, m3 /= N, m4 /= N;
    /* standard errors: var(g) = 1, var(g^2) = 2, var(g^3) = 15, var(g^4) = 96 */
    ck_assert_double_eq_tol(m1, 0, 5 * sqrt(1 / N));
    ck_assert_double_eq_tol(m2, 1, 5 * sqrt(2 / N));
    ck_assert_double_eq_tol(m3, 0, 5 * sqrt(15 / N));
    ck_assert_double_eq_tol(m4, 3, 5 * sqrt(96 / N));
    for (int k = 1; k <= 5; k++) { /* Poisson counts: about 19 expected beyond 5 sigma */
        double want = N * gsl_sf_erfc(k / M_SQRT2);
        ck_assert_msg(fabs(beyond[k] - want) < 5 * sqrt(want) + 1,
                      "%ld draws beyond %d sigma, expected %.1f", beyond[k], k, want);
    }
    ck_assert_double_lt(largest, 6.77); /* 32-bit uniforms: u >= 2^-33, sqrt(2 ln 2^33) = 6.764 */
}
END_TEST

START_TEST(pairs_are_independent)
{
    const double tol = 5 / sqrt((double)NPAIRS);
    double *hx = malloc((NPAIRS + RNG_PAIR_BLOCK) * sizeof *hx),
           *hy = malloc((NPAIRS + RNG_PAIR_BLOCK) * sizeof *hy);
    ck_assert(hx && hy);
    uint64_t key = 0x13198a2e03707344ULL;
    draw(key);
    /* within a pair: g_x and g_y, and their squares (the shared radius) */
    ck_assert_double_eq_tol(correlation(gx, gy, NPAIRS), 0, tol);
    double s = 0;
    for (size_t i = 0; i < NPAIRS; i++)
        s += (gx[i] * gx[i] - 1) * (gy[i] * gy[i] - 1);
    ck_assert_double_eq_tol(s / NPAIRS / 2, 0, tol); /* var(g^2 - 1) = 2 */
    /* along the counter: neighbouring pairs */
    ck_assert_double_eq_tol(correlation(gx, gx + 1, NPAIRS - 1), 0, tol);
    ck_assert_double_eq_tol(correlation(gy, gx + 1, NPAIRS - 1), 0, tol);
    /* across keys: the next key, and a key one counter step on (the same stream shifted) */
    rng_gaussian_pairs(key + 1, 0, NPAIRS, hx, hy);
    ck_assert_double_eq_tol(correlation(gx, hx, NPAIRS), 0, tol);
    ck_assert_double_eq_tol(correlation(gy, hy, NPAIRS), 0, tol);
    /* pair k of (key, first) is pair first + k of (key, 0), bit for bit, at any offset and length */
    rng_gaussian_pairs(key, 1000, 4096, hx, hy);
    for (size_t i = 0; i < 4096; i++)
        ck_assert(hx[i] == gx[1000 + i] && hy[i] == gy[1000 + i]);
    rng_gaussian_pairs(key, 1001, 4095, hx, hy);
    for (size_t i = 0; i < 4095; i++)
        ck_assert(hx[i] == gx[1001 + i] && hy[i] == gy[1001 + i]);
    rng_gaussian_pairs(key, 7, 3, hx, hy);
    for (size_t i = 0; i < 3; i++)
        ck_assert(hx[i] == gx[7 + i] && hy[i] == gy[7 + i]);
    free(hx);
    free(hy);
}
END_TEST

START_TEST(key_comes_from_the_gsl_stream)
{
    gsl_rng *a = gsl_rng_alloc(gsl_rng_taus2), *b = gsl_rng_alloc(gsl_rng_taus2);
    gsl_rng_set(a, 7);
    gsl_rng_set(b, 7);
    uint64_t k1 = rng_key(a), k2 = rng_key(a);
    ck_assert(k1 != k2);
    ck_assert(rng_key(b) == k1); /* the same seed gives the same keys: restarts are bitwise */
    gsl_rng_free(a);
    gsl_rng_free(b);
}
END_TEST

int main(void)
{
    gx = malloc(NPAIRS * sizeof *gx);
    gy = malloc(NPAIRS * sizeof *gy);
    if (!gx || !gy)
        return 1;
    Suite *s = suite_create("rng");
    TCase *tc = tcase_create("gaussian pairs");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, pairs_have_normal_moments_and_tails);
    tcase_add_test(tc, pairs_are_independent);
    tcase_add_test(tc, key_comes_from_the_gsl_stream);
    suite_add_tcase(s, tc);
    int rc = unittest_run(s);
    free(gx);
    free(gy);
    return rc;
}
