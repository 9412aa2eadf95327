/* floor: the two numbers of docs/speed.md's floor analysis on this machine. The memory bandwidth
 * (memcpy, read + write) of a working set that fits the L3 (4 MB, about one paper-channel rank)
 * and of one that does not (256 MB), and the time of the collision's generator per particle
 * (rng_gaussian_pairs: one pair, i.e. two Gaussians). Best of 3 (bandwidth) and 5 (generator).
 * Built as build/floor; run with tools/bench --floor. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "rng.h"

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void bandwidth(size_t bytes, int reps)
{
    char *a = malloc(bytes), *b = malloc(bytes);
    if (!a || !b) {
        fprintf(stderr, "floor: out of memory\n");
        exit(1);
    }
    memset(a, 1, bytes);
    memset(b, 2, bytes);
    double best = 1e30;
    for (int r = 0; r < 3; r++) {
        double t = now();
        for (int i = 0; i < reps; i++) {
            memcpy(b, a, bytes);
            a[((size_t)i * 4096) % bytes] += b[((size_t)i * 64) % bytes]; /* keeps the copies */
        }
        double dt = (now() - t) / reps;
        best = dt < best ? dt : best;
    }
    printf("memcpy of %zu MB: %.1f GB/s (read + write; check byte %d)\n", bytes >> 20,
           2.0 * (double)bytes / best / 1e9, b[7]);
    free(a);
    free(b);
}

int main(void)
{
    bandwidth((size_t)4 << 20, 400);
    bandwidth((size_t)256 << 20, 10);
    const size_t n = (size_t)1 << 16;
    double *gx = malloc(n * sizeof *gx), *gy = malloc(n * sizeof *gy), best = 1e30, sum = 0;
    if (!gx || !gy)
        return 1;
    for (int r = 0; r < 5; r++) {
        double t = now();
        for (int i = 0; i < 200; i++) {
            rng_gaussian_pairs(12345u + (uint64_t)i, 0, n, gx, gy);
            sum += gx[i];
        }
        double dt = (now() - t) / 200 / (double)n;
        best = dt < best ? dt : best;
    }
    printf("rng_gaussian_pairs: %.2f ns per pair (one particle's two Gaussians; check %.3g)\n",
           best * 1e9, sum);
    free(gx);
    free(gy);
    return 0;
}
