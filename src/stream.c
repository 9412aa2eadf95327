#include "stream.h"

void stream_solvent(mpc_solvent *s, const mpc_geometry *geo, double dt, mpc_wall_momentum *dp)
{
    const double lx = geo->lx, ly = geo->ly, g = geo->body_force, uw = geo->wall_speed;
    double *restrict x = s->x, *restrict y = s->y, *restrict vx = s->vx, *restrict vy = s->vy;
    double bx = 0, by = 0, tx = 0, ty = 0;

    for (size_t i = 0; i < s->n; i++) {
        double yn = y[i] + vy[i] * dt;
        if (!geo->walls || (yn >= 0.0 && yn <= ly)) {
            x[i] = wrap_periodic(x[i] + vx[i] * dt + 0.5 * g * dt * dt, lx);
            vx[i] += g * dt;
            y[i] = geo->walls ? yn : wrap_periodic(yn, ly);
            continue;
        }
        /* Rare path: one or more wall hits within this step. */
        const double m = s->mass[s->species[i]];
        double t = dt, px = x[i], py = y[i], ux = vx[i], uy = vy[i];
        for (;;) {
            yn = py + uy * t;
            if (yn >= 0.0 && yn <= ly) {
                px += ux * t + 0.5 * g * t * t;
                ux += g * t;
                py = yn;
                break;
            }
            int top = yn > ly;
            double yw = top ? ly : 0.0, wall_u = top ? uw : -uw;
            double tc = (yw - py) / uy;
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
        x[i] = wrap_periodic(px, lx);
        y[i] = py;
        vx[i] = ux;
        vy[i] = uy;
    }
    dp->bottom[0] += bx;
    dp->bottom[1] += by;
    dp->top[0] += tx;
    dp->top[1] += ty;
}
