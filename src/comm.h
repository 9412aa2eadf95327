/* comm.h — the one door to MPI for the physics and the driver.
 *
 * Everything a run communicates goes through here: reductions of observables and counts, the
 * exchange with the left and right slab neighbours (particle migration, halo sums of the flow
 * fields), the bead hand-off from the vesicle's owner, and the errors that bring every rank down
 * together. Kernels never include this header; the parallel HDF5 modules (checkpoint.c, fields.c)
 * use `mpc_comm.comm` for their collective file calls.
 *
 * Every function is collective over the communicator unless its comment says otherwise. Message
 * tags are named in comm.c, one pair per kind of neighbour exchange, so that two kinds can never
 * be confused; with two ranks the left and right neighbour are the same rank and the two
 * directions are told apart by the tags of the pair.
 */
#ifndef MPC_COMM_H
#define MPC_COMM_H

#include <mpi.h>
#include <stddef.h>

typedef struct {
    MPI_Comm comm;
    int rank, size;
} mpc_comm;

/* Kinds of neighbour exchange (each gets its own tags). */
typedef enum { COMM_MIGRATE, COMM_HALO, COMM_KIND_COUNT } mpc_exchange_kind;

/* Local. The world communicator of this process, or any other (tests run on MPI_COMM_SELF). */
mpc_comm comm_world(void);
mpc_comm comm_of(MPI_Comm comm);
/* Local. This process alone (a calibration without communication). */
mpc_comm comm_self(void);
/* Collective over c: splits it into one communicator per color (ranks keep their order); *out
 * gets this rank's part. The ensemble's members (ensemble.c). */
void comm_split(const mpc_comm *c, int color, mpc_comm *out);
/* Local. Wall-clock seconds. */
double comm_time(void);

/* Reductions (every rank gets the result unless "root" says rank 0 only). */
void comm_sum_double(const mpc_comm *c, double *values, int n);          /* in place */
void comm_sum_double_root(const mpc_comm *c, const double *in, double *out, int n);
long long comm_sum_ll(const mpc_comm *c, long long v);
long long comm_sum_ll_root(const mpc_comm *c, long long v); /* meaningful on rank 0 */
void comm_max_int(const mpc_comm *c, int *values, int n);               /* in place */
void comm_max_double(const mpc_comm *c, double *values, int n);         /* in place */
int comm_any(const mpc_comm *c, int flag);                               /* logical or */
/* min, max and sum of values[0..n) over ranks, on rank 0. */
void comm_min_max_sum_root(const mpc_comm *c, const double *values, int n, double *mn, double *mx,
                           double *sum);
void comm_bcast(const mpc_comm *c, void *buf, size_t bytes, int root);
void comm_allgather_int(const mpc_comm *c, int mine, int *all);
void comm_allgather_ll(const mpc_comm *c, long long mine, long long *all);
void comm_barrier(const mpc_comm *c);
/* The number of ranks of c that share this rank's node (its memory): MPI_COMM_TYPE_SHARED. */
int comm_ranks_on_node(const mpc_comm *c);

/* Point to point (not collective): blocking send / receive of n doubles, for the bead hand-off
 * between the ranks a vesicle spans. */
void comm_send_doubles(const mpc_comm *c, const double *buf, int n, int to);
void comm_recv_doubles(const mpc_comm *c, double *buf, int n, int from);

/* Variable-length gather to and scatter from one rank (the vesicle's near particles, sent to its
 * owner and back). Gather: every rank sends n doubles; on root the pieces arrive in rank order in
 * *recv (grown as needed, capacity in *cap doubles) and the total is returned (0 elsewhere).
 * Scatter: on root, send holds counts[r] doubles for each rank r in rank order (send and counts
 * are read on root only); every rank receives its piece into *recv (grown as needed) and gets its
 * length back. */
size_t comm_gather_doubles(const mpc_comm *c, const double *send, size_t n, int root, double **recv,
                           size_t *cap);
size_t comm_scatter_doubles(const mpc_comm *c, const double *send, const size_t *counts, int root,
                            double **recv, size_t *cap);

/* The owner's hand-off without a wait on its side: the root posts one message per other rank and
 * goes on; each other rank, when it is ready, takes its piece whatever its length. Post (root, not
 * collective): piece r of send (counts[r] doubles, in rank order; the root's own is not sent) to
 * rank r; send must stay untouched until complete. Complete (root): waits for the posted sends.
 * Receive (not the root): blocks for the piece from root, into *recv (grown as needed), and
 * returns its length. Every post must be matched by one receive on each other rank. */
typedef struct {
    MPI_Request *req;
    int n, cap;
} mpc_handoff;
void comm_handoff_post(const mpc_comm *c, mpc_handoff *h, const double *send, const size_t *counts);
void comm_handoff_complete(mpc_handoff *h);
size_t comm_handoff_recv(const mpc_comm *c, int root, double **recv, size_t *cap);
void comm_handoff_destroy(mpc_handoff *h); /* completes what is still posted, then frees */

/* Neighbour exchange. Direction 0 goes to the left neighbour (and arrives from the right one),
 * direction 1 to the right. First two counts of the caller's choosing (particles, say) ... */
void comm_neighbour_counts(const mpc_comm *c, mpc_exchange_kind kind, int left, int right,
                           const long long out[2], long long in[2]);
/* ... then the data: send[k] holds out[k] doubles, recv[k] has room for in[k] doubles. */
void comm_neighbour_data(const mpc_comm *c, mpc_exchange_kind kind, int left, int right,
                         double *const send[2], const long long out[2], double *const recv[2],
                         const long long in[2]);

/* Errors.
 * comm_fail_all: a condition every rank sees identically (a bad scene key: every rank parses the
 *   same broadcast text). Rank 0 prints the one-line message, all ranks exit(1). Never returns.
 * comm_check_all: a condition that may hold on some ranks only. The flags are OR-reduced, every
 *   failing rank prints its line, all exit(1). Returns when no rank failed.
 * comm_exit_failure: every rank of c exits with status 1 after a failure already printed; msg is
 *   its line on the rank that printed it, NULL on the others.
 * Inside an ensemble member (comm_on_fail set) each of these ends the whole job with MPI_Abort
 * instead: the other members would wait for the failed one in MPI_Finalize. The hook runs first,
 * on the one rank with the message (and on a rank that dies with MPC_DIE). */
void comm_fail_all(const mpc_comm *c, const char *fmt, ...)
    __attribute__((noreturn, format(printf, 2, 3)));
void comm_check_all(const mpc_comm *c, int local_failed, const char *msg);
void comm_exit_failure(const mpc_comm *c, const char *msg) __attribute__((noreturn));
/* Leaves at once, without MPI_Finalize or the exit handlers (HDF5 1.10 crashes in them on a file
 * whose close failed): inside an ensemble member through its hook (msg on the rank that reports,
 * NULL on the others) and MPI_Abort, so that the other members do not wait; else _exit(1). */
void comm_exit_now(const mpc_comm *c, const char *msg) __attribute__((noreturn));
typedef void (*comm_fail_hook)(const char *msg);
/* Local. Sets the hook (NULL: none). */
void comm_on_fail(comm_fail_hook hook);

#endif
