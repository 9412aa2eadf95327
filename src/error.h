/* error.h — fatal errors that bring every rank down together.
 *
 * Three kinds of failure:
 *  - mpc_fail_all: a condition every rank sees identically (a bad scene key: every rank parses the
 *    same broadcast text). Collective. Rank 0 prints the one-line message, all ranks exit(1).
 *  - mpc_check_all: a condition that may hold on some ranks only (a particle that jumped too far).
 *    Collective. The failure flags are OR-reduced, every failing rank prints its line, all exit(1).
 *  - MPC_DIE: a local, unrecoverable condition (out of memory, HDF5 library failure). Not collective:
 *    prints rank, file and line, then MPI_Abort brings the job down.
 */
#ifndef MPC_ERROR_H
#define MPC_ERROR_H

#include <mpi.h>
#include <stddef.h>

/* Collective: every rank of comm must call it with the same message. Never returns. */
void mpc_fail_all(MPI_Comm comm, const char *fmt, ...) __attribute__((noreturn, format(printf, 2, 3)));

/* Collective: returns if no rank has local_failed set; otherwise each failing rank prints msg and
 * all ranks exit(1). */
void mpc_check_all(MPI_Comm comm, int local_failed, const char *msg);

void mpc_die_at(const char *file, int line, const char *fmt, ...)
    __attribute__((noreturn, format(printf, 3, 4)));
#define MPC_DIE(...) mpc_die_at(__FILE__, __LINE__, __VA_ARGS__)

/* malloc/realloc that die with a message instead of returning NULL. */
void *mpc_malloc(size_t bytes);
void *mpc_realloc(void *p, size_t bytes);
void *mpc_calloc(size_t n, size_t size);

#endif
