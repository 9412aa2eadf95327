/* skipcells.c — the collision's skip flags and deferred cells (see skipcells.h). */
#include "skipcells.h"

#include <stdlib.h>
#include <string.h>

#include "error.h"

void skipcells_init(mpc_skipcells *k, int deferring, size_t ncells)
{
    memset(k, 0, sizeof *k);
    k->deferring = deferring;
    if (deferring)
        k->deferred = mpc_malloc(ncells);
}

void skipcells_destroy(mpc_skipcells *k)
{
    free(k->skip);
    free(k->deferred);
    memset(k, 0, sizeof *k);
}

unsigned char *skipcells_clear(mpc_skipcells *k, size_t n)
{
    if (n > k->capacity) {
        k->capacity = n + n / 4 + 64;
        k->skip = mpc_realloc(k->skip, k->capacity);
    }
    memset(k->skip, 0, n);
    return k->skip;
}

size_t skipcells_bin(mpc_skipcells *k, const mpc_vesicle *v, mpc_cells *c, mpc_solvent *s,
                     const mpc_geometry *geo, double sx, double sy, double wall_velocity)
{
    if (!k->deferring)
        return cells_bin(c, s, geo, sx, sy, k->now);
    vesicle_defer_mask(v, c, sx, sy, wall_velocity, k->deferred);
    size_t outside = cells_bin_deferred(c, s, geo, sx, sy, k->deferred);
    k->first = c->start[c->ncells];
    return outside;
}

size_t skipcells_bin_rest(mpc_skipcells *k, mpc_cells *c, mpc_solvent *s, const mpc_geometry *geo,
                          size_t *misplaced)
{
    *misplaced = 0;
    return cells_bin_tail(c, s, geo, k->first, k->skip + k->first, k->deferred, misplaced);
}
