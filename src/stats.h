/* stats.h — time series kept in memory for the end-of-run statistics, and the error bar of a mean.
 *
 * The error bar of a mean of n correlated samples is sqrt(var 2 tau / n), tau the integrated
 * autocorrelation time (in samples) from Sokal's automatic window: tau(W) = 1/2 + sum_{t<=W} rho(t)
 * at the smallest W >= STATS_WINDOW_C tau(W) (and W >= a minimum window, where one is given), corrected by (1 + (2W + 1)/n) for the bias of
 * subtracting the sample mean (Madras & Sokal, J. Stat. Phys. 50, 109, 1988). On AR(1) series of
 * 100-300 samples its rms is within 7 % of the exact error wherever n / (2 tau) >= 10
 * (tests/test_kernels.c). A series with fewer independent samples than STATS_MIN_INDEPENDENT (or
 * fewer than twice that many samples), or whose correlations outlast half of it (no window found),
 * is too short for an error bar: the estimate is then flagged. The standard error of block means (Flyvbjerg & Petersen) remains for
 * the tests, which average independent replicas.
 */
#ifndef MPC_STATS_H
#define MPC_STATS_H

#include <stddef.h>

typedef struct {
    size_t n, capacity;
    double *v;
} mpc_series;

void series_push(mpc_series *s, double v);
void series_destroy(mpc_series *s);

double stats_mean(const double *v, size_t n);

#define STATS_WINDOW_C 6.0
#define STATS_MIN_INDEPENDENT 10.0

/* The error of the mean of v[0..n), with tau (samples) and the independent samples n / (2 tau). */
typedef struct {
    double err, tau, independent;
    int too_short; /* fewer than STATS_MIN_INDEPENDENT independent samples, or no window */
} mpc_mean_error;
mpc_mean_error stats_mean_error(const double *v, size_t n);
/* The same with a window of at least min_window samples: for a series whose white noise hides a
 * weak slow part (the automatic window then stops within a few samples and misses it). */
mpc_mean_error stats_mean_error_window(const double *v, size_t n, size_t min_window);
/* Standard error at blocking level k (blocks of 2^k samples); returns 0 if fewer than 2 blocks. */
double stats_block_error_level(const double *v, size_t n, int k);


/* Least-squares fit of a channel profile u_j (rows j, centres y_j = j + 1/2) over the rows
 * skip <= j < ly - skip:  u = A y (ly - y) + C (y - ly/2) + B, with A = 0 unless curved.
 * Writes A, C, B; returns -1 if there are too few rows. */
int stats_fit_profile(const double *u, int ly, int skip, int curved, double *A, double *C, double *B);

#endif
