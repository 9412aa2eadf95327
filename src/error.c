/* error.c — see error.h. Messages go to stderr with an "mpcves: error:" prefix so that a user
 * grepping a scheduler log finds them. */
#include "error.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int (*job_rank)(void);
static void (*abort_job)(const char *msg);

void mpc_error_hooks(int (*rank)(void), void (*abort_all)(const char *msg))
{
    job_rank = rank;
    abort_job = abort_all;
}

void mpc_die_at(const char *file, int line, const char *fmt, ...)
{
    char msg[2048];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    fprintf(stderr, "mpcves: fatal (rank %d, %s:%d): %s\n", job_rank ? job_rank() : -1, file, line, msg);
    fflush(stderr);
    if (abort_job)
        abort_job(msg);
    exit(EXIT_FAILURE);
}

void *mpc_malloc(size_t bytes)
{
    void *p = malloc(bytes ? bytes : 1);
    if (!p)
        MPC_DIE("out of memory allocating %zu bytes", bytes);
    return p;
}

char *mpc_strdup(const char *s)
{
    size_t n = strlen(s) + 1;
    return memcpy(mpc_malloc(n), s, n);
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

void mpc_keep_first_error(int *failed, char *buf, size_t len, const char *fmt, va_list ap)
{
    if (*failed)
        return;
    vsnprintf(buf, len, fmt, ap);
    *failed = 1;
}
