/* xdmf.h — the XDMF sidecar (OUTPUT.xdmf) that lets ParaView open the fields and the membrane.
 * Written by rank 0 after each field slice (whole file, small). One time per slice: a structured
 * grid of the cells (X = x along the flow, Y = y across, z = 0) with every field as a cell array,
 * and with a vesicle the ring at that step as one closed polygon in the same plane. It names only
 * plain datasets of the fields file (xdmf/, see fields.h), by the file's name without a directory:
 * keep the two files side by side. */
#ifndef MPC_XDMF_H
#define MPC_XDMF_H

#include "scene.h"

void xdmf_write(const mpc_scene *sc, const char *fields_file, long slices, int names);

#endif
