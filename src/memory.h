/* memory.h — what a scene needs in memory, per rank (its widest slab's particles and cells, the
 * membrane, a fixed overhead) and on rank 0 (every kept sample of the observable registry's
 * series), against this machine's. Local (no MPI). */
#ifndef MPC_MEMORY_H
#define MPC_MEMORY_H

#include <stddef.h>

#include "scene.h"

/* MPI, HDF5 and the program itself, per rank (resident size of a tiny run, rounded up). */
#define MPC_RANK_OVERHEAD (96.0 * 1048576.0)

/* Estimated bytes one rank needs for the scene on ranks ranks (its widest slab's particles and
 * cells, rank 0's sample series, the membrane, a fixed overhead). */
double memory_estimate(const mpc_scene *scene, int ranks);
/* This machine's physical memory in bytes (sysconf), 0 if unknown. */
double memory_physical(void);
/* 0 if rank 0's kept samples, and ranks_here ranks of the scene (of ranks in all), fit in phys
 * bytes; otherwise writes one line with the figures into err (no file name: the caller prefixes
 * it) and returns -1. The driver calls it before allocating, with MPI_Comm_size and the ranks
 * sharing this node (MPI_Comm_split_type MPI_COMM_TYPE_SHARED), and refuses on every rank; a
 * sweep checks its points with it. */
int memory_check(const mpc_scene *scene, int ranks, int ranks_here, double phys, char *err,
                 size_t len);

#endif
