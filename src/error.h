/* error.h — local fatal errors and allocation that cannot fail silently. No MPI here, so that the
 * kernels which allocate stay free of it.
 *
 * MPC_DIE is for a local, unrecoverable condition (out of memory, an HDF5 library failure): it
 * prints rank, file and line, then brings the whole job down through the hooks that comm.c
 * installs when MPI runs (it needs MPI; before that, the process exits). Conditions every rank
 * can see, or that must be reported by each failing rank, go through comm_fail_all /
 * comm_check_all (comm.h) instead, so that all ranks exit together.
 */
#ifndef MPC_ERROR_H
#define MPC_ERROR_H

#include <stdarg.h>
#include <stddef.h>

void mpc_die_at(const char *file, int line, const char *fmt, ...)
    __attribute__((noreturn, format(printf, 3, 4)));
#define MPC_DIE(...) mpc_die_at(__FILE__, __LINE__, __VA_ARGS__)

/* Local. What MPC_DIE uses once MPI runs (comm.c installs them with its first communicator): the
 * rank of this process in the job, and the abort of every rank after the failure msg (already
 * printed). */
void mpc_error_hooks(int (*job_rank)(void), void (*abort_job)(const char *msg));

/* malloc/realloc that die with a message instead of returning NULL. */
void *mpc_malloc(size_t bytes);
void *mpc_realloc(void *p, size_t bytes);
void *mpc_calloc(size_t n, size_t size);
/* A copy of the string s in memory from mpc_malloc. */
char *mpc_strdup(const char *s);

/* For the parsers (scene, sweep) that read on after an error so as to report the first one: writes
 * the message into buf (len bytes) and sets *failed, unless *failed is already set. */
void mpc_keep_first_error(int *failed, char *buf, size_t len, const char *fmt, va_list ap)
    __attribute__((format(printf, 4, 0)));

#endif
