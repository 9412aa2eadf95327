#include "stream.h"

#include <math.h>
#include <stdio.h>

static void record(mpc_stream_fault *f, long *count, size_t i, int kind, const mpc_solvent *s)
{
    if ((*count)++ || !f)
        return;
    f->index = i;
    f->kind = kind;
    f->species = s->species[i];
    f->x = s->x[i];
    f->y = s->y[i];
    f->vx = s->vx[i];
    f->vy = s->vy[i];
}

long stream_solvent_checked(mpc_solvent *s, const mpc_geometry *geo, double dt,
                            mpc_wall_momentum *dp, mpc_stream_fault *fault,
                            const mpc_stress_strip *strip, double *kinetic)
{
    const double lx = geo->lx, ly = geo->ly, g = geo->body_force, uw = geo->wall_speed;
    double *restrict x = s->x, *restrict y = s->y, *restrict vx = s->vx, *restrict vy = s->vy;
    const unsigned char *restrict species = s->species;
    double bx = 0, by = 0, tx = 0, ty = 0, flights = 0;
    /* NaN fails every comparison below, so one test catches it with the absurd values. */
    const double vxmax = MPC_STREAM_MAX_CROSSINGS * lx / dt, vymax = MPC_STREAM_MAX_CROSSINGS * ly / dt;
    long bad = 0;
    if (fault)
        *fault = (mpc_stream_fault){0};

    for (size_t i = 0; i < s->n; i++) {
        const double xi = x[i], yi = y[i], ux0 = vx[i], uy0 = vy[i];
        if (!(fabs(ux0) <= vxmax && fabs(uy0) <= vymax && xi >= 0.0 && xi < lx && yi >= 0.0 &&
              yi <= ly) ||
            species[i] >= MPC_MAX_SPECIES) {
            int kind = !isfinite(xi) || !isfinite(yi) || !isfinite(ux0) || !isfinite(uy0)
                           ? MPC_STREAM_NONFINITE
                       : species[i] >= MPC_MAX_SPECIES ? MPC_STREAM_SPECIES
                       : (fabs(ux0) > vxmax || fabs(uy0) > vymax) ? MPC_STREAM_TOO_FAST
                                                                  : MPC_STREAM_OUTSIDE;
            record(fault, &bad, i, kind, s);
            continue;
        }
        double yn = yi + uy0 * dt;
        if (!geo->walls || (yn >= 0.0 && yn <= ly)) {
            double xn = wrap_periodic(xi + ux0 * dt + 0.5 * g * dt * dt, lx), un = ux0 + g * dt;
            if (!isfinite(xn) || !(fabs(un) <= vxmax)) {
                record(fault, &bad, i, MPC_STREAM_BLOWUP, s);
                continue;
            }
            x[i] = xn;
            vx[i] = un;
            y[i] = geo->walls ? yn : wrap_periodic(yn, ly);
            continue;
        }
        /* Rare path: one or more wall hits within this step. |uy| is kept by every bounce, so the
         * particle meets at most |uy| dt / L_y + 2 walls; the bound also stops rounding loops. */
        const double m = s->mass[species[i]];
        double t = dt, px = xi, py = yi, ux = ux0, uy = uy0;
        const long max_hits = (long)(fabs(uy) * dt / ly) + 3;
        long hits = 0;
        double flux = 0; /* sum over the legs of m v_x v_y t */
        for (; hits <= max_hits; hits++) {
            yn = py + uy * t;
            if (yn >= 0.0 && yn <= ly) {
                flux += m * ux * uy * t;
                px += ux * t + 0.5 * g * t * t;
                ux += g * t;
                py = yn;
                break;
            }
            int top = yn > ly;
            double yw = top ? ly : 0.0, wall_u = top ? uw : -uw;
            double tc = (yw - py) / uy;
            flux += m * ux * uy * tc;
            px += ux * tc + 0.5 * g * tc * tc;
            ux += g * tc;
            py = yw;
            double nux = 2.0 * wall_u - ux, nuy = -uy;
            if (top) {
                tx += m * (nux - ux);
                ty += m * (nuy - uy);
            } else {
                bx += m * (nux - ux);
                by += m * (nuy - uy);
            }
            ux = nux;
            uy = nuy;
            t -= tc;
        }
        double xn = wrap_periodic(px, lx);
        if (hits > max_hits || !isfinite(xn) || !(fabs(ux) <= vxmax) || !(py >= 0.0 && py <= ly)) {
            record(fault, &bad, i, MPC_STREAM_BLOWUP, s);
            continue;
        }
        if (strip) {
            double dwdx, dwdy;
            double w = stress_strip_weight(strip, xi + 0.5 * dt * ux0, yi + 0.5 * dt * uy0, &dwdx, &dwdy);
            flights -= w * (flux - m * ux0 * uy0 * dt) / strip->dt;
        }
        x[i] = xn;
        y[i] = py;
        vx[i] = ux;
        vy[i] = uy;
    }
    if (strip)
        *kinetic += flights;
    dp->bottom[0] += bx;
    dp->bottom[1] += by;
    dp->top[0] += tx;
    dp->top[1] += ty;
    if (fault)
        fault->count = bad;
    return bad;
}

long stream_solvent(mpc_solvent *s, const mpc_geometry *geo, double dt, mpc_wall_momentum *dp)
{
    return stream_solvent_checked(s, geo, dt, dp, NULL, NULL, NULL);
}

void stream_fault_describe(const mpc_stream_fault *f, long step, char *buf, size_t len)
{
    static const char *const what[] = {
        [MPC_STREAM_OK] = "is fine",
        [MPC_STREAM_NONFINITE] = "has a non-finite position or velocity",
        [MPC_STREAM_TOO_FAST] = "moves more than 1000 box lengths in one step",
        [MPC_STREAM_OUTSIDE] = "lies outside the box",
        [MPC_STREAM_SPECIES] = "has an unknown species",
        [MPC_STREAM_BLOWUP] = "reached a non-finite or absurd velocity while streaming",
    };
    static const char *const fix[] = {
        [MPC_STREAM_OK] = "",
        [MPC_STREAM_NONFINITE] = "the run blew up or the checkpoint is corrupt; check solvent.dt, "
                                 "walls.velocity and solvent.body_force, or restart from an earlier "
                                 "checkpoint",
        [MPC_STREAM_TOO_FAST] = "the run blew up or the checkpoint is corrupt; reduce solvent.dt, "
                                "walls.velocity or solvent.body_force",
        [MPC_STREAM_OUTSIDE] = "the checkpoint is corrupt (or a bug moved it); restart from another "
                               "checkpoint",
        [MPC_STREAM_SPECIES] = "the checkpoint is corrupt (species must be 0, the outer fluid, or 1, the inner one)",
        [MPC_STREAM_BLOWUP] = "reduce solvent.body_force, walls.velocity or solvent.dt",
    };
    int k = f->kind >= 0 && f->kind <= MPC_STREAM_BLOWUP ? f->kind : MPC_STREAM_OK;
    snprintf(buf, len,
             "at step %ld solvent particle %zu (species %d) at (x, y) = (%.6g, %.6g) with velocity "
             "(vx, vy) = (%.6g, %.6g) %s%s; %s",
             step, f->index, f->species, f->x, f->y, f->vx, f->vy, what[k],
             f->count > 1 ? " (and other particles on this rank)" : "", fix[k]);
}
