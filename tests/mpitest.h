/* mpitest.h — running a Check suite under MPI. Check forks each test by default, which does not mix
 * with MPI, so MPI tests run without fork; the failure count is summed over ranks so that every
 * rank exits alike. */
#ifndef MPC_MPITEST_H
#define MPC_MPITEST_H

#include <check.h>
#include <mpi.h>
#include <stdlib.h>

static inline int mpitest_run(Suite *suite)
{
    int rank;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    SRunner *sr = srunner_create(suite);
    srunner_set_fork_status(sr, CK_NOFORK);
    srunner_run_all(sr, rank == 0 ? CK_NORMAL : CK_SILENT);
    int failed = srunner_ntests_failed(sr), total = 0;
    srunner_free(sr);
    MPI_Allreduce(&failed, &total, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
    MPI_Finalize();
    return total ? EXIT_FAILURE : EXIT_SUCCESS;
}

/* Plain (single-process) suites keep Check's fork mode. */
static inline int unittest_run(Suite *suite)
{
    SRunner *sr = srunner_create(suite);
    srunner_run_all(sr, CK_NORMAL);
    int failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed ? EXIT_FAILURE : EXIT_SUCCESS;
}

#endif
