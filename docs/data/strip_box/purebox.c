/* The strip estimator's region in a pure sheared channel (30 x 18 cells, the rigid ring's solvent):
 * Delta S must vanish in mean, for the strip and for the box (docs/stresslet.md).
 * usage: purebox BOX STEPS [MARGIN [XLO XHI YLO YHI [RAMP]]] (the beads' ranges, default 10 20 6 12,
 * ramp 2); prints per window of 2000 steps: step, eta from the wall
 * stress, the parts but the viscous one, the viscous part for eta = 1 (without the wall term where
 * the region is bounded in y: add -2 v_wall W for the box with bands).
 * build: mpicc -O2 -std=c11 -Isrc docs/data/strip_box/purebox.c build/libmpccore.a -lhdf5_openmpi \
 *        -lgsl -lgslcblas -lm -o purebox */
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include "cells.h"
#include "collide.h"
#include "solvent.h"
#include "stream.h"
#include "stressstrip.h"
int main(int argc, char **argv)
{
    int box = atoi(argv[1]);
    long steps = atol(argv[2]);
    double margin = argc > 3 ? atof(argv[3]) : 1.5;
    const double LX = 30, LY = 18, dt = 0.0069, vw = 0.339401, n = 10;
    gsl_rng *r = gsl_rng_alloc(gsl_rng_taus2);
    gsl_rng_set(r, 7);
    mpc_solvent s;
    solvent_init(&s, 8000);
    for (int i = 0; i < (int)(LX * LY * n); i++) {
        double y = LY * gsl_rng_uniform(r);
        solvent_append(&s, LX * gsl_rng_uniform(r), y, vw * (2 * y / LY - 1) + gsl_ran_gaussian(r, 1),
                       gsl_ran_gaussian(r, 1), 0);
    }
    mpc_geometry geo = {.lx = LX, .ly = LY, .walls = 1, .wall_speed = vw};
    mpc_cells c;
    cells_init(&c, &geo, 0, (int)LX);
    mpc_collision rule = {.angular = 1, .kT = 1, .density = n};
    mpc_cell_scratch w = {0};
    const int ranges = argc > 7;
    const double bx[] = {ranges ? atof(argv[4]) : 10, ranges ? atof(argv[5]) : 20};
    const double by[] = {ranges ? atof(argv[6]) : 6, ranges ? atof(argv[7]) : 12};
    const double ramp = argc > 8 ? atof(argv[8]) : 2;
    mpc_stress_strip b;
    stress_strip_around(&b, 2, bx, by, margin, ramp, LX, LY, box, dt);
    fprintf(stderr, "box %d full_y %d width %g height %g\n", box, b.full_y, stress_strip_width(&b),
            stress_strip_height(&b, LY));
    long equil = steps / 5, win = 2000;
    double acc[STRIP_PARTS] = {0}, top = 0, wacc = 0;
    for (long step = 0; step < steps; step++) {
        double part[STRIP_PARTS] = {0};
        stress_strip_particles(&b, &s, 1.0, 1.0, n, part); /* viscous with eta = 1, slope 1 */
        mpc_wall_momentum dp = {{0, 0}, {0, 0}};
        stream_solvent_checked(&s, &geo, dt, &dp, NULL, &b, &part[STRIP_CORRECTIONS]);
        cells_bin(&c, &s, &geo, gsl_rng_uniform(r) - 0.5, gsl_rng_uniform(r) - 0.5, NULL);
        collide_solvent(&s, &c, &geo, &rule, r, &w, &dp, NULL, &b, part);
        if (b.full_y)
            part[STRIP_VISCOUS] -= 2 * vw * stress_strip_width(&b);
        if (step < equil)
            continue;
        for (int k = 0; k < STRIP_PARTS; k++)
            acc[k] += part[k];
        top += (dp.top[0] - dp.bottom[0]) / 2;
        wacc += 1;
        if ((long)wacc % win == 0) {
            double sig = top / (wacc * dt * LX); /* wall stress */
            double eta = sig / (2 * vw / LY);
            double visc = acc[STRIP_VISCOUS] / wacc, rest = 0;
            for (int k = 0; k < STRIP_PARTS; k++)
                if (k != STRIP_VISCOUS)
                    rest += acc[k] / wacc;
            printf("%ld %.6f %.6f %.6f\n", step, eta, rest, visc);
            for (int k = 0; k < STRIP_PARTS; k++)
                acc[k] = 0;
            top = 0;
            wacc = 0;
        }
    }
    return 0;
}
