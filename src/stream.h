/* stream.h — ballistic streaming of the solvent with bounce-back walls and a body force.
 *
 * The body force acts along x only, so the motion across the channel stays ballistic and the time a
 * particle meets a wall is exact: the particle moves to the wall, its velocity becomes
 * 2 u_wall - v, and it flies on for the rest of the step (several bounces are followed if needed).
 * The momentum each wall hands to the fluid is summed, for the wall stress and the momentum balance.
 */
#ifndef MPC_STREAM_H
#define MPC_STREAM_H

#include "solvent.h"

typedef struct {
    double lx, ly;     /* box, in cells */
    int walls;         /* 1: walls at y = 0 and y = ly; 0: y periodic */
    double wall_speed; /* top wall +wall_speed, bottom wall -wall_speed */
    double body_force; /* acceleration along x */
} mpc_geometry;

/* Momentum (x, y) handed to the fluid by the bottom and top walls. */
typedef struct {
    double bottom[2], top[2];
} mpc_wall_momentum;

/* Streams every particle of s for a time dt; adds the wall momentum to *dp. */
void stream_solvent(mpc_solvent *s, const mpc_geometry *geo, double dt, mpc_wall_momentum *dp);

/* Wraps x into [0, l). */
static inline double wrap_periodic(double x, double l)
{
    if (x >= 0.0 && x < l)
        return x;
    x -= l * __builtin_floor(x / l);
    return x >= l ? x - l : x;
}

#endif
