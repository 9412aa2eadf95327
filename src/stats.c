#include "stats.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"

void series_push(mpc_series *s, double v)
{
    if (s->n == s->capacity) {
        s->capacity = s->capacity ? 2 * s->capacity : 256;
        s->v = mpc_realloc(s->v, s->capacity * sizeof *s->v);
    }
    s->v[s->n++] = v;
}

void series_destroy(mpc_series *s)
{
    free(s->v);
    memset(s, 0, sizeof *s);
}

double stats_mean(const double *v, size_t n)
{
    double sum = 0;
    for (size_t i = 0; i < n; i++)
        sum += v[i];
    return n ? sum / (double)n : NAN;
}

mpc_mean_error stats_mean_error(const double *v, size_t n) { return stats_mean_error_window(v, n, 0); }

mpc_mean_error stats_mean_error_window(const double *v, size_t n, size_t min_window)
{
    mpc_mean_error e = {NAN, NAN, NAN, 1};
    if (n < 2)
        return e;
    double mean = stats_mean(v, n), var = 0;
    for (size_t i = 0; i < n; i++)
        var += (v[i] - mean) * (v[i] - mean);
    var /= (double)n;
    if (!isfinite(var)) /* NaN samples (a series newer than the checkpoint it restarted from) */
        return e;
    if (!(var > 0)) {
        e = (mpc_mean_error){0, 0.5, (double)n, n < 2 * STATS_MIN_INDEPENDENT};
        return e;
    }
    double tau = 0.5;
    size_t w = 0;
    for (size_t t = 1; t < n / 2 && !w; t++) {
        double c = 0;
        for (size_t i = 0; i + t < n; i++)
            c += (v[i] - mean) * (v[i + t] - mean);
        tau += c / ((double)n * var);
        if ((double)t >= STATS_WINDOW_C * tau && t >= min_window)
            w = t;
    }
    int found = w > 0;
    if (!found)
        w = n / 2;
    tau *= 1 + (2.0 * (double)w + 1) / (double)n;
    tau = tau > 0.5 / (double)n ? tau : 0.5 / (double)n; /* anticorrelated: still an error */
    e.tau = tau;
    e.independent = (double)n / (2 * tau);
    e.err = sqrt(var * 2 * tau / (double)(n - 1));
    e.too_short = !found || e.independent < STATS_MIN_INDEPENDENT ||
                  (double)n < 2 * STATS_MIN_INDEPENDENT;
    return e;
}

double stats_block_error_level(const double *v, size_t n, int k)
{
    size_t b = (size_t)1 << k, nb = n / b;
    if (nb < 2)
        return 0;
    double mean = 0, sq = 0;
    for (size_t j = 0; j < nb; j++) {
        double m = stats_mean(v + j * b, b);
        mean += m;
        sq += m * m;
    }
    mean /= (double)nb;
    double var = sq / (double)nb - mean * mean;
    return var > 0 ? sqrt(var / (double)(nb - 1)) : 0;
}

int stats_fit_profile(const double *u, int ly, int skip, int curved, double *A, double *C, double *B)
{
    int np = curved ? 3 : 2;
    double ata[3][3] = {{0}}, atb[3] = {0};
    int rows = 0;
    for (int j = skip; j < ly - skip; j++, rows++) {
        double y = j + 0.5;
        double f[3] = {y - 0.5 * ly, 1.0, y * (ly - y)};
        for (int a = 0; a < np; a++) {
            atb[a] += f[a] * u[j];
            for (int b = 0; b < np; b++)
                ata[a][b] += f[a] * f[b];
        }
    }
    if (rows < np + 1)
        return -1;
    /* Gaussian elimination with partial pivoting on the small normal equations. */
    for (int c = 0; c < np; c++) {
        int piv = c;
        for (int r = c + 1; r < np; r++)
            if (fabs(ata[r][c]) > fabs(ata[piv][c]))
                piv = r;
        for (int k = 0; k < np; k++) {
            double t = ata[c][k];
            ata[c][k] = ata[piv][k];
            ata[piv][k] = t;
        }
        double t = atb[c];
        atb[c] = atb[piv];
        atb[piv] = t;
        for (int r = c + 1; r < np; r++) {
            double q = ata[r][c] / ata[c][c];
            for (int k = c; k < np; k++)
                ata[r][k] -= q * ata[c][k];
            atb[r] -= q * atb[c];
        }
    }
    double x[3] = {0, 0, 0};
    for (int r = np - 1; r >= 0; r--) {
        double s = atb[r];
        for (int k = r + 1; k < np; k++)
            s -= ata[r][k] * x[k];
        x[r] = s / ata[r][r];
    }
    *C = x[0];
    *B = x[1];
    *A = curved ? x[2] : 0.0;
    return 0;
}
