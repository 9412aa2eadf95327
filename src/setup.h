/* setup.h — what a scene implies before anything is allocated: the steady flow it starts from,
 * how far a particle can move per step, and the vesicle owner's extra load (setup.c). Local. */
#ifndef MPC_SETUP_H
#define MPC_SETUP_H

#include "scene.h"

double setup_steady_flow(const mpc_scene *sc, double y);
int setup_max_columns_per_step(const mpc_scene *sc);
double setup_owner_load(const mpc_scene *sc);

#endif
