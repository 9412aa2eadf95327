#include "modes.h"

#include <fftw3.h>
#include <math.h>
#include <stdlib.h>

#include "error.h"

struct mpc_modes {
    int n, nmax;
    double *phi, *rad, *grid;
    int *order;
    fftw_complex *out;
    fftw_plan plan;
};

mpc_modes *modes_create(int nbeads, int nmax)
{
    mpc_modes *md = mpc_calloc(1, sizeof *md);
    md->n = nbeads;
    md->nmax = nmax < nbeads / 2 ? nmax : nbeads / 2;
    md->phi = mpc_malloc((size_t)nbeads * sizeof(double));
    md->rad = mpc_malloc((size_t)nbeads * sizeof(double));
    md->order = mpc_malloc((size_t)nbeads * sizeof(int));
    md->grid = fftw_malloc((size_t)nbeads * sizeof(double));
    md->out = fftw_malloc((size_t)(nbeads / 2 + 1) * sizeof(fftw_complex));
    md->plan = fftw_plan_dft_r2c_1d(nbeads, md->grid, md->out, FFTW_ESTIMATE);
    return md;
}

void modes_destroy(mpc_modes **mp)
{
    mpc_modes *md = *mp;
    if (!md)
        return;
    fftw_destroy_plan(md->plan);
    fftw_free(md->grid);
    fftw_free(md->out);
    free(md->phi);
    free(md->rad);
    free(md->order);
    free(md);
    *mp = NULL;
}

static const double *sort_key;
static int by_angle(const void *a, const void *b)
{
    double x = sort_key[*(const int *)a], y = sort_key[*(const int *)b];
    return (x > y) - (x < y);
}

double modes_compute(mpc_modes *md, const mpc_membrane *m, double *a, double *b)
{
    const int n = md->n;
    double cx, cy;
    membrane_center(m, &cx, &cy);
    for (int i = 0; i < n; i++) {
        md->phi[i] = atan2(m->y[i] - cy, m->x[i] - cx);
        md->rad[i] = hypot(m->x[i] - cx, m->y[i] - cy);
        md->order[i] = i;
    }
    sort_key = md->phi;
    qsort(md->order, (size_t)n, sizeof *md->order, by_angle);
    /* Linear interpolation on the sorted angles, periodic in 2 pi. */
    int k = 0;
    for (int g = 0; g < n; g++) {
        double t = -M_PI + 2 * M_PI * g / n;
        while (k < n && md->phi[md->order[k]] <= t)
            k++;
        int lo = md->order[(k - 1 + n) % n], hi = md->order[k % n];
        double plo = md->phi[lo] - (k == 0 ? 2 * M_PI : 0), phi_hi = md->phi[hi] + (k == n ? 2 * M_PI : 0);
        double w = phi_hi > plo ? (t - plo) / (phi_hi - plo) : 0.0;
        md->grid[g] = md->rad[lo] + w * (md->rad[hi] - md->rad[lo]);
    }
    fftw_execute(md->plan);
    double R = md->out[0][0] / n;
    /* Phase: grid angle starts at -pi, so c_n carries (-1)^n; undo it. */
    a[0] = b[0] = 0;
    for (int q = 1; q <= md->nmax; q++) {
        double sign = (q % 2) ? -1.0 : 1.0;
        double f = 2 * q == n ? 1.0 : 2.0; /* the Nyquist term appears once in a real series */
        a[q] = sign * f * md->out[q][0] / (n * R);
        b[q] = -sign * f * md->out[q][1] / (n * R);
    }
    return R;
}
