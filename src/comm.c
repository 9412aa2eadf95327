/* comm.c — see comm.h. The only physics-side file that calls MPI. */
#include "comm.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "error.h"

/* Tags: one pair per kind of neighbour exchange (leftward, rightward), and one for the bead
 * hand-off. Counts and data of a kind use different pairs, so a data message can never be taken
 * for a count. */
enum {
    TAG_COUNTS = 0,                        /* + 2 kind + direction */
    TAG_DATA = TAG_COUNTS + 2 * COMM_KIND_COUNT,
    TAG_BEADS = TAG_DATA + 2 * COMM_KIND_COUNT,
    TAG_HANDOFF,
};

mpc_comm comm_world(void) { return comm_of(MPI_COMM_WORLD); }

mpc_comm comm_self(void) { return comm_of(MPI_COMM_SELF); }

static int job_rank(void);
static void abort_job(const char *msg) __attribute__((noreturn));

mpc_comm comm_of(MPI_Comm comm)
{
    mpc_error_hooks(job_rank, abort_job); /* MPI runs: MPC_DIE ends the whole job */
    mpc_comm c = {.comm = comm};
    MPI_Comm_rank(c.comm, &c.rank);
    MPI_Comm_size(c.comm, &c.size);
    return c;
}

void comm_split(const mpc_comm *c, int color, mpc_comm *out)
{
    MPI_Comm part;
    MPI_Comm_split(c->comm, color, c->rank, &part);
    *out = comm_of(part);
}

double comm_time(void) { return MPI_Wtime(); }

void comm_sum_double(const mpc_comm *c, double *values, int n)
{
    MPI_Allreduce(MPI_IN_PLACE, values, n, MPI_DOUBLE, MPI_SUM, c->comm);
}

void comm_sum_double_root(const mpc_comm *c, const double *in, double *out, int n)
{
    MPI_Reduce(in, out, n, MPI_DOUBLE, MPI_SUM, 0, c->comm);
}

long long comm_sum_ll(const mpc_comm *c, long long v)
{
    long long all = 0;
    MPI_Allreduce(&v, &all, 1, MPI_LONG_LONG, MPI_SUM, c->comm);
    return all;
}

long long comm_sum_ll_root(const mpc_comm *c, long long v)
{
    long long all = 0;
    MPI_Reduce(&v, &all, 1, MPI_LONG_LONG, MPI_SUM, 0, c->comm);
    return all;
}

void comm_max_int(const mpc_comm *c, int *values, int n)
{
    MPI_Allreduce(MPI_IN_PLACE, values, n, MPI_INT, MPI_MAX, c->comm);
}

void comm_max_double(const mpc_comm *c, double *values, int n)
{
    MPI_Allreduce(MPI_IN_PLACE, values, n, MPI_DOUBLE, MPI_MAX, c->comm);
}

int comm_any(const mpc_comm *c, int flag)
{
    int mine = flag != 0, any = 0;
    MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_LOR, c->comm);
    return any;
}

void comm_min_max_sum_root(const mpc_comm *c, const double *values, int n, double *mn, double *mx,
                           double *sum)
{
    MPI_Reduce(values, mn, n, MPI_DOUBLE, MPI_MIN, 0, c->comm);
    MPI_Reduce(values, mx, n, MPI_DOUBLE, MPI_MAX, 0, c->comm);
    MPI_Reduce(values, sum, n, MPI_DOUBLE, MPI_SUM, 0, c->comm);
}

void comm_bcast(const mpc_comm *c, void *buf, size_t bytes, int root)
{
    /* in pieces below 2^31 bytes, MPI's count limit */
    const size_t piece = (size_t)1 << 30;
    for (size_t at = 0; at < bytes; at += piece) {
        size_t n = bytes - at < piece ? bytes - at : piece;
        MPI_Bcast((char *)buf + at, (int)n, MPI_BYTE, root, c->comm);
    }
}

void comm_allgather_int(const mpc_comm *c, int mine, int *all)
{
    MPI_Allgather(&mine, 1, MPI_INT, all, 1, MPI_INT, c->comm);
}

void comm_allgather_ll(const mpc_comm *c, long long mine, long long *all)
{
    MPI_Allgather(&mine, 1, MPI_LONG_LONG, all, 1, MPI_LONG_LONG, c->comm);
}

void comm_barrier(const mpc_comm *c) { MPI_Barrier(c->comm); }

int comm_ranks_on_node(const mpc_comm *c)
{
    MPI_Comm node;
    int n = 1;
    if (MPI_Comm_split_type(c->comm, MPI_COMM_TYPE_SHARED, c->rank, MPI_INFO_NULL, &node) !=
        MPI_SUCCESS)
        return 1;
    MPI_Comm_size(node, &n);
    MPI_Comm_free(&node);
    return n;
}

void comm_send_doubles(const mpc_comm *c, const double *buf, int n, int to)
{
    MPI_Send(buf, n, MPI_DOUBLE, to, TAG_BEADS, c->comm);
}

void comm_recv_doubles(const mpc_comm *c, double *buf, int n, int from)
{
    MPI_Recv(buf, n, MPI_DOUBLE, from, TAG_BEADS, c->comm, MPI_STATUS_IGNORE);
}

/* Counts and displacements of a variable-length collective as MPI's ints. */
static void piece_layout(const mpc_comm *c, const long long *n, int *counts, int *displs)
{
    long long at = 0;
    for (int r = 0; r < c->size; r++) {
        if (n[r] > 0x7fffffff || at + n[r] > 0x7fffffff)
            MPC_DIE("a gather or scatter of more than 2^31 doubles (a bug)");
        counts[r] = (int)n[r];
        displs[r] = (int)at;
        at += n[r];
    }
}

static void grow_doubles(double **buf, size_t *cap, size_t need)
{
    if (need <= *cap && *buf)
        return;
    *cap = need + need / 2 + 64;
    *buf = mpc_realloc(*buf, *cap * sizeof **buf);
}

size_t comm_gather_doubles(const mpc_comm *c, const double *send, size_t n, int root, double **recv,
                           size_t *cap)
{
    const int size = c->size, at_root = c->rank == root;
    long long mine = (long long)n, *all = at_root ? mpc_malloc((size_t)size * sizeof *all) : NULL;
    MPI_Gather(&mine, 1, MPI_LONG_LONG, all, 1, MPI_LONG_LONG, root, c->comm);
    int *counts = NULL, *displs = NULL;
    size_t total = 0;
    if (at_root) {
        counts = mpc_malloc((size_t)size * sizeof *counts);
        displs = mpc_malloc((size_t)size * sizeof *displs);
        piece_layout(c, all, counts, displs);
        total = (size_t)displs[size - 1] + (size_t)counts[size - 1];
        grow_doubles(recv, cap, total);
    }
    MPI_Gatherv(send, (int)n, MPI_DOUBLE, at_root ? *recv : NULL, counts, displs, MPI_DOUBLE, root,
                c->comm);
    free(all);
    free(counts);
    free(displs);
    return total;
}

size_t comm_scatter_doubles(const mpc_comm *c, const double *send, const size_t *counts, int root,
                            double **recv, size_t *cap)
{
    const int size = c->size, at_root = c->rank == root;
    long long *all = NULL, mine = 0;
    int *cnt = NULL, *displs = NULL;
    if (at_root) {
        all = mpc_malloc((size_t)size * sizeof *all);
        cnt = mpc_malloc((size_t)size * sizeof *cnt);
        displs = mpc_malloc((size_t)size * sizeof *displs);
        for (int r = 0; r < size; r++)
            all[r] = (long long)counts[r];
        piece_layout(c, all, cnt, displs);
    }
    MPI_Scatter(all, 1, MPI_LONG_LONG, &mine, 1, MPI_LONG_LONG, root, c->comm);
    grow_doubles(recv, cap, (size_t)mine);
    MPI_Scatterv(send, cnt, displs, MPI_DOUBLE, *recv, (int)mine, MPI_DOUBLE, root, c->comm);
    free(all);
    free(cnt);
    free(displs);
    return (size_t)mine;
}

void comm_handoff_post(const mpc_comm *c, mpc_handoff *h, const double *send, const size_t *counts)
{
    comm_handoff_complete(h);
    if (c->size - 1 > h->cap) {
        h->cap = c->size - 1;
        h->req = mpc_realloc(h->req, (size_t)h->cap * sizeof *h->req);
    }
    size_t at = 0;
    for (int r = 0; r < c->size; r++) {
        if (r != c->rank) {
            if (counts[r] > 0x7fffffff)
                MPC_DIE("a hand-off message of more than 2^31 doubles");
            MPI_Isend(send + at, (int)counts[r], MPI_DOUBLE, r, TAG_HANDOFF, c->comm, &h->req[h->n++]);
        }
        at += counts[r];
    }
}

void comm_handoff_complete(mpc_handoff *h)
{
    if (h->n)
        MPI_Waitall(h->n, h->req, MPI_STATUSES_IGNORE);
    h->n = 0;
}

size_t comm_handoff_recv(const mpc_comm *c, int root, double **recv, size_t *cap)
{
    MPI_Status st;
    int n = 0;
    MPI_Probe(root, TAG_HANDOFF, c->comm, &st);
    MPI_Get_count(&st, MPI_DOUBLE, &n);
    grow_doubles(recv, cap, (size_t)n);
    MPI_Recv(*recv, n, MPI_DOUBLE, root, TAG_HANDOFF, c->comm, MPI_STATUS_IGNORE);
    return (size_t)n;
}

void comm_handoff_destroy(mpc_handoff *h)
{
    comm_handoff_complete(h);
    free(h->req);
    h->req = NULL;
    h->cap = 0;
}

void comm_neighbour_counts(const mpc_comm *c, mpc_exchange_kind kind, int left, int right,
                           const long long out[2], long long in[2])
{
    const int tag = TAG_COUNTS + 2 * kind;
    MPI_Sendrecv(&out[0], 1, MPI_LONG_LONG, left, tag, &in[0], 1, MPI_LONG_LONG, right, tag,
                 c->comm, MPI_STATUS_IGNORE);
    MPI_Sendrecv(&out[1], 1, MPI_LONG_LONG, right, tag + 1, &in[1], 1, MPI_LONG_LONG, left, tag + 1,
                 c->comm, MPI_STATUS_IGNORE);
}

void comm_neighbour_data(const mpc_comm *c, mpc_exchange_kind kind, int left, int right,
                         double *const send[2], const long long out[2], double *const recv[2],
                         const long long in[2])
{
    const int tag = TAG_DATA + 2 * kind;
    if (out[0] > 0x7fffffff || out[1] > 0x7fffffff || in[0] > 0x7fffffff || in[1] > 0x7fffffff)
        MPC_DIE("a neighbour message of more than 2^31 doubles; use more ranks");
    MPI_Request req[4];
    MPI_Irecv(recv[0], (int)in[0], MPI_DOUBLE, right, tag, c->comm, &req[0]);
    MPI_Irecv(recv[1], (int)in[1], MPI_DOUBLE, left, tag + 1, c->comm, &req[1]);
    MPI_Isend(send[0], (int)out[0], MPI_DOUBLE, left, tag, c->comm, &req[2]);
    MPI_Isend(send[1], (int)out[1], MPI_DOUBLE, right, tag + 1, c->comm, &req[3]);
    MPI_Waitall(4, req, MPI_STATUSES_IGNORE);
}

/* The ensemble's hook (comm_on_fail), NULL outside an ensemble's run. */
static comm_fail_hook fail_hook;

void comm_on_fail(comm_fail_hook hook) { fail_hook = hook; }

void comm_exit_failure(const mpc_comm *c, const char *msg)
{
    if (fail_hook) {
        /* an ensemble member: MPI_Finalize would wait for the other members forever */
        if (msg)
            fail_hook(msg);
        MPI_Barrier(c->comm);
        MPI_Abort(MPI_COMM_WORLD, EXIT_FAILURE);
    }
    MPI_Barrier(c->comm);
    MPI_Finalize();
    exit(EXIT_FAILURE);
}

void comm_exit_now(const mpc_comm *c, const char *msg)
{
    (void)c;
    fflush(NULL);
    if (fail_hook) {
        if (msg)
            fail_hook(msg);
        MPI_Abort(MPI_COMM_WORLD, EXIT_FAILURE);
    }
    _exit(EXIT_FAILURE);
}

void comm_fail_all(const mpc_comm *c, const char *fmt, ...)
{
    char msg[4096];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (c->rank == 0 && !fail_hook) { /* the hook prints its own line, naming its point */
        fprintf(stderr, "mpcves: error: %s\n", msg);
        fflush(stderr);
    }
    comm_exit_failure(c, c->rank == 0 ? msg : NULL);
}

void comm_check_all(const mpc_comm *c, int local_failed, const char *msg)
{
    if (!comm_any(c, local_failed))
        return;
    if (local_failed) {
        fprintf(stderr, "mpcves: error (rank %d): %s\n", c->rank, msg);
        fflush(stderr);
    }
    int first = local_failed ? c->rank : c->size; /* the lowest failing rank speaks for all */
    MPI_Allreduce(MPI_IN_PLACE, &first, 1, MPI_INT, MPI_MIN, c->comm);
    comm_exit_failure(c, c->rank == first ? msg : NULL);
}

/* error.h's MPC_DIE ends here: a local failure must still bring down every rank of the job. */
static void abort_job(const char *msg)
{
    int up = 0, down = 0;
    MPI_Initialized(&up);
    MPI_Finalized(&down);
    if (fail_hook && up && !down)
        fail_hook(msg);
    if (up && !down)
        MPI_Abort(MPI_COMM_WORLD, EXIT_FAILURE);
    exit(EXIT_FAILURE);
}

static int job_rank(void)
{
    int up = 0, rank = -1;
    MPI_Initialized(&up);
    if (up)
        MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    return rank;
}
