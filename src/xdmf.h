/* xdmf.h — the XDMF sidecar (OUTPUT.xdmf) that lets ParaView open the fields and the membrane.
 * Written by rank 0 after each field slice (whole file, small). The fields are stored [x][y] (x
 * slowest), which XDMF's 2DCoRectMesh reads as (y, x): ParaView therefore shows the channel with the
 * flow direction x vertical, and the membrane is given to it in the same swapped frame. */
#ifndef MPC_XDMF_H
#define MPC_XDMF_H

#include "scene.h"

void xdmf_write(const mpc_scene *sc, const char *fields_file, long slices, int names);

#endif
