/* domain.h — slab decomposition along x and migration of solvent particles (messages through comm.h).
 *
 * Rank r owns the shifted-grid columns [col_start[r], col_start[r+1]): an even split of cells_x, or,
 * with a vesicle, one that leaves rank 0 fewer columns for the membrane it integrates alone.
 * After streaming and the grid shift, every particle whose shifted column another rank owns is packed
 * (x, y, vx, vy, species as five doubles) into the buffer for the left or right neighbour; counts are
 * exchanged first, then data. With two ranks both neighbours are the same rank: the two directions
 * use different tags, so that case needs no special path. A particle whose column is owned by a rank
 * that is not a neighbour has crossed more than one slab: every rank learns of it and the run stops.
 */
#ifndef MPC_DOMAIN_H
#define MPC_DOMAIN_H

#include <stddef.h>

#include "comm.h"

#include "solvent.h"

typedef struct {
    const mpc_comm *comm;
    int rank, size, left, right;
    int cells_x;
    int *col_start; /* size + 1 */
    int col0, ncols;
    double *send[2], *recv[2]; /* 0: to/from the left, 1: to/from the right */
    size_t send_cap[2], recv_cap[2];
    long long sent_total; /* particles this rank has sent, for the log */
} mpc_domain;

/* Collective. Splits cells_x over the ranks of comm so that each carries the same work, rank 0
 * carrying owner_load columns' worth besides its own (the vesicle's serial membrane); 0 gives an
 * even split. Returns 0, or -1 with a message in err when a slab would be narrower than min_cols
 * columns. */
int domain_init(mpc_domain *d, const mpc_comm *comm, int cells_x, int min_cols, double owner_load, char *err,
                size_t errlen);
void domain_destroy(mpc_domain *d);
/* Local. The split domain_init makes, for planning: col_start[0..size] (size + 1 entries). */
int domain_split(int cells_x, int size, int min_cols, double owner_load, int *col_start, char *err,
                 size_t errlen);

/* Rank that owns shifted column col. */
int domain_owner(const mpc_domain *d, int col);

/* Collective. Sends every particle of s to the owner of its shifted column (shift sx). Stops the
 * run on every rank, with a message, if a particle would cross more than one slab. */
void domain_migrate(mpc_domain *d, mpc_solvent *s, double sx, double lx);

#endif
