/* stats.h — time series kept in memory for the end-of-run statistics, and block averaging.
 *
 * The error bar of a mean of correlated samples is taken from blocking (Flyvbjerg & Petersen): the
 * series is halved into blocks of 2^k samples, the standard error of the block means is computed at
 * each level, and the largest value among the levels that still have at least 8 blocks is reported.
 * That is a conservative reading of the plateau; with fewer than 16 samples the naive standard error
 * is returned and flagged by stats_block_levels() < 1.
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
/* Block-averaged standard error of the mean of v[0..n). */
double stats_block_error(const double *v, size_t n);
/* Number of blocking levels with at least 8 blocks. */
int stats_block_levels(size_t n);
/* Standard error at blocking level k (blocks of 2^k samples); returns 0 if fewer than 2 blocks. */
double stats_block_error_level(const double *v, size_t n, int k);


/* Least-squares fit of a channel profile u_j (rows j, centres y_j = j + 1/2) over the rows
 * skip <= j < ly - skip:  u = A y (ly - y) + C (y - ly/2) + B, with A = 0 unless curved.
 * Writes A, C, B; returns -1 if there are too few rows. */
int stats_fit_profile(const double *u, int ly, int skip, int curved, double *A, double *C, double *B);

#endif
