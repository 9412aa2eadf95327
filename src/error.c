/* error.c — see error.h. Messages go to stderr with an "mpcves: error:" prefix so that a user
 * grepping a scheduler log finds them. */
#include "error.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

void mpc_fail_all(MPI_Comm comm, const char *fmt, ...)
{
    int rank = 0;
    MPI_Comm_rank(comm, &rank);
    if (rank == 0) {
        va_list ap;
        va_start(ap, fmt);
        fputs("mpcves: error: ", stderr);
        vfprintf(stderr, fmt, ap);
        fputc('\n', stderr);
        va_end(ap);
        fflush(stderr);
    }
    MPI_Barrier(comm);
    MPI_Finalize();
    exit(EXIT_FAILURE);
}

void mpc_check_all(MPI_Comm comm, int local_failed, const char *msg)
{
    int any = 0;
    local_failed = local_failed != 0;
    MPI_Allreduce(&local_failed, &any, 1, MPI_INT, MPI_LOR, comm);
    if (!any)
        return;
    if (local_failed) {
        int rank = 0;
        MPI_Comm_rank(comm, &rank);
        fprintf(stderr, "mpcves: error (rank %d): %s\n", rank, msg);
        fflush(stderr);
    }
    MPI_Barrier(comm);
    MPI_Finalize();
    exit(EXIT_FAILURE);
}

void mpc_die_at(const char *file, int line, const char *fmt, ...)
{
    int rank = -1, up = 0;
    MPI_Initialized(&up);
    if (up)
        MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "mpcves: fatal (rank %d, %s:%d): ", rank, file, line);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
    fflush(stderr);
    if (up)
        MPI_Abort(MPI_COMM_WORLD, EXIT_FAILURE);
    exit(EXIT_FAILURE);
}

void *mpc_malloc(size_t bytes)
{
    void *p = malloc(bytes ? bytes : 1);
    if (!p)
        MPC_DIE("out of memory allocating %zu bytes", bytes);
    return p;
}

void *mpc_realloc(void *p, size_t bytes)
{
    void *q = realloc(p, bytes ? bytes : 1);
    if (!q)
        MPC_DIE("out of memory growing a buffer to %zu bytes", bytes);
    return q;
}

void *mpc_calloc(size_t n, size_t size)
{
    void *p = calloc(n ? n : 1, size ? size : 1);
    if (!p)
        MPC_DIE("out of memory allocating %zu x %zu bytes", n, size);
    return p;
}
