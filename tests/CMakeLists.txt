# Unit tests run as plain processes; MPI tests run under mpiexec on 2 (or 3) ranks. As root, Open MPI
# needs the two OMPI_ALLOW_* variables; they are harmless otherwise. Every test has a label for its
# kind: unit (one process), mpi (a Check suite under mpiexec), shell (a script driving mpcves), so that
# e.g. `ctest --test-dir build -L unit` runs one kind.
set(MPI_TEST_ENV "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1;CK_FORK=no")

function(mpc_unit_test name)
  add_executable(${name} ${name}.c)
  target_link_libraries(${name} PRIVATE mpccore PkgConfig::CHECK)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES TIMEOUT 600 LABELS unit)
endfunction()

function(mpc_mpi_test name ranks)
  if(NOT TARGET ${name})
    add_executable(${name} ${name}.c)
    target_link_libraries(${name} PRIVATE mpccore PkgConfig::CHECK)
  endif()
  add_test(NAME ${name}_np${ranks}
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${ranks} ${MPIEXEC_PREFLAGS}
                   $<TARGET_FILE:${name}> ${MPIEXEC_POSTFLAGS})
  set_tests_properties(${name}_np${ranks} PROPERTIES TIMEOUT 900 ENVIRONMENT "${MPI_TEST_ENV}"
                       PROCESSORS ${ranks} LABELS mpi)
endfunction()

mpc_unit_test(test_kernels)
mpc_unit_test(test_rng)
mpc_unit_test(test_scene)
mpc_unit_test(test_transport)
mpc_unit_test(test_membrane)
mpc_unit_test(test_stresslet)
mpc_unit_test(test_srd)
mpc_mpi_test(test_migrate 2)
mpc_mpi_test(test_migrate 3)
mpc_mpi_test(test_flow 2)
add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli.sh $<TARGET_FILE:mpcves> ${MPIEXEC_EXECUTABLE} ${PROJECT_SOURCE_DIR})
set_tests_properties(cli PROPERTIES TIMEOUT 600 PROCESSORS 2 LABELS shell)
mpc_mpi_test(test_vesicle 2)
add_test(NAME restart COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/restart.sh $<TARGET_FILE:mpcves> ${MPIEXEC_EXECUTABLE})
set_tests_properties(restart PROPERTIES TIMEOUT 900 PROCESSORS 2 LABELS shell)
add_test(NAME tools COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools.sh $<TARGET_FILE:mpcves> ${MPIEXEC_EXECUTABLE})
# tools.sh exits 77 when /usr/bin/python3 (or $MPCVES_PYTHON) lacks numpy, h5py or matplotlib.
set_tests_properties(tools PROPERTIES TIMEOUT 600 PROCESSORS 2 LABELS shell SKIP_RETURN_CODE 77)
# ... and on bad input (short runs without error bars, runs that are not replicas, a run not past its
# discard point, options out of range, a directory or FIFO for a file): one line, no traceback; 77
# likewise.
add_test(NAME tools_input COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools_input.sh $<TARGET_FILE:mpcves> ${MPIEXEC_EXECUTABLE})
set_tests_properties(tools_input PROPERTIES TIMEOUT 300 PROCESSORS 2 LABELS shell SKIP_RETURN_CODE 77)
# The output through the readers users have (issue 14): pyh5md (the venv tools/setup makes) and
# ParaView's three XDMF readers (pvpython); exits 77 when one is missing.
add_test(NAME readers COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/readers.sh $<TARGET_FILE:mpcves> ${MPIEXEC_EXECUTABLE})
set_tests_properties(readers PROPERTIES TIMEOUT 600 PROCESSORS 2 LABELS shell SKIP_RETURN_CODE 77)
# docs/keys.md and docs/observables.md are the program's own tables (tools/gendocs rewrites them).
add_test(NAME docs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docs.sh $<TARGET_FILE:mpcves> ${PROJECT_SOURCE_DIR})
set_tests_properties(docs PROPERTIES TIMEOUT 60 LABELS shell)
# One results path (issue 23): every summary line is a registry entry's, none is missing.
add_test(NAME summary_lines COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/summary_lines.sh $<TARGET_FILE:mpcves> ${MPIEXEC_EXECUTABLE} ${PROJECT_SOURCE_DIR})
set_tests_properties(summary_lines PROPERTIES TIMEOUT 300 LABELS shell)

# Hostile input (issue 13): the streaming kernel on bad particles, the corpus of bad scenes and
# command lines through the real binary, and a time-bounded mutational fuzz of the shipped scenes
# (FUZZ_SECONDS=600 for a longer run).
add_executable(test_stream_faults hostile/test_stream_faults.c)
target_include_directories(test_stream_faults PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_stream_faults PRIVATE mpccore PkgConfig::CHECK)
add_test(NAME test_stream_faults COMMAND test_stream_faults)
set_tests_properties(test_stream_faults PROPERTIES TIMEOUT 60 LABELS unit)
add_test(NAME hostile COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hostile.sh $<TARGET_FILE:mpcves> ${MPIEXEC_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/hostile)
set_tests_properties(hostile PROPERTIES TIMEOUT 900 PROCESSORS 2 LABELS shell)
add_test(NAME fuzz COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fuzz.sh $<TARGET_FILE:mpcves> ${MPIEXEC_EXECUTABLE} ${PROJECT_SOURCE_DIR}/input)
set_tests_properties(fuzz PROPERTIES TIMEOUT 900 PROCESSORS 2 LABELS shell)
add_test(NAME target COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/target.sh $<TARGET_FILE:mpcves> ${MPIEXEC_EXECUTABLE} ${PROJECT_SOURCE_DIR})
set_tests_properties(target PROPERTIES TIMEOUT 600 PROCESSORS 2 LABELS shell)
add_test(NAME plan COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plan.sh $<TARGET_FILE:mpcves> ${MPIEXEC_EXECUTABLE} ${PROJECT_SOURCE_DIR})
set_tests_properties(plan PROPERTIES TIMEOUT 300 PROCESSORS 2 LABELS shell)
# The measured eta_out (issue 9): mpcves reference at two wall velocities, and vesicle.eta_out = REF.h5.
add_test(NAME reference COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_reference.sh $<TARGET_FILE:mpcves> ${MPIEXEC_EXECUTABLE} ${PROJECT_SOURCE_DIR})
set_tests_properties(reference PROPERTIES TIMEOUT 600 PROCESSORS 2 LABELS shell)
# Faults (issue 13, driver side): the files of a run (duplicates, locks, run ids).
add_test(NAME paths COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/paths.sh $<TARGET_FILE:mpcves> ${MPIEXEC_EXECUTABLE})
set_tests_properties(paths PROPERTIES TIMEOUT 300 PROCESSORS 2 LABELS shell)
# ... damaged and edited checkpoints refused with one line
add_test(NAME corrupt COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/corrupt.sh $<TARGET_FILE:mpcves> ${MPIEXEC_EXECUTABLE})
set_tests_properties(corrupt PROPERTIES TIMEOUT 600 PROCESSORS 2 LABELS shell)
# ... a full disk: one line, no .tmp, a readable output (skipped where no tmpfs can be mounted)
add_test(NAME fullfs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fullfs.sh $<TARGET_FILE:mpcves> ${MPIEXEC_EXECUTABLE})
set_tests_properties(fullfs PROPERTIES TIMEOUT 600 PROCESSORS 2 LABELS shell SKIP_RETURN_CODE 77)
# The SLURM scripts under a real single-node SLURM; opt-in (MPCVES_SLURM_TEST=1): it starts daemons.
add_test(NAME slurm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm.sh $<TARGET_FILE:mpcves> ${MPIEXEC_EXECUTABLE} ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm PROPERTIES TIMEOUT 900 PROCESSORS 2 LABELS shell SKIP_RETURN_CODE 77)
# ... signals to the ranks and to mpirun
add_test(NAME signals COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/signals.sh $<TARGET_FILE:mpcves> ${MPIEXEC_EXECUTABLE})
set_tests_properties(signals PROPERTIES TIMEOUT 300 PROCESSORS 2 LABELS shell)
# Sweeps and ensembles (issue 12): a tiny sweep run as an ensemble of 2 one-rank members, the job
# array scripts with fake launchers, the sweep file's errors.
add_test(NAME sweep COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep.sh $<TARGET_FILE:mpcves> ${MPIEXEC_EXECUTABLE} ${PROJECT_SOURCE_DIR})
set_tests_properties(sweep PROPERTIES TIMEOUT 300 PROCESSORS 2 LABELS shell)
# The stresslet estimator (issue 9): zero at rest within its error (1 rank, ~40 s), and the two
# eta_I estimators on one small scene at lambda = 1 and 4 (a reference on 1 rank, then the two runs
# side by side on 1 rank each; ~1.5 min on 2 idle cores), with the thin bead layer of the paper
# case (at the demo's thicker default layer they disagree: docs/stresslet.md).
mpc_mpi_test(test_stresslet_rest 1)
# The rigid ring at R0 = 3.1 in the paper's confinement against the resolution series (issue 19).
add_test(NAME rigid_ring COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/rigid_ring.sh $<TARGET_FILE:mpcves> ${MPIEXEC_EXECUTABLE} ${PROJECT_SOURCE_DIR})
set_tests_properties(rigid_ring PROPERTIES TIMEOUT 600 PROCESSORS 2 LABELS shell)
add_test(NAME eta_agreement COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/eta_agreement.sh $<TARGET_FILE:mpcves> ${MPIEXEC_EXECUTABLE})
set_tests_properties(eta_agreement PROPERTIES TIMEOUT 900 PROCESSORS 2 LABELS shell)
# Hostile input and faults, second round (issue 22): the ensemble's faults (a failing and a crashed
# member, stale and live claims, a directory shared with run_point.sh, a damaged points.tsv), the
# output safety of every command that writes, the generated scripts under hostile paths, the
# sweep's points checked when it is written, the numbers read from files (h5attr damages one
# attribute), and signals to the long-running commands. Each well under 2 minutes on 2 cores.
add_executable(h5attr h5attr.c)
target_link_libraries(h5attr PRIVATE MPI::MPI_C mpcves_hdf5)
foreach(t ensemble_faults output_safety scripts_hostile sweep_points file_ranges signals_long)
  add_test(NAME ${t} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${t}.sh $<TARGET_FILE:mpcves>
                             ${MPIEXEC_EXECUTABLE} ${PROJECT_SOURCE_DIR} $<TARGET_FILE:h5attr>)
  set_tests_properties(${t} PROPERTIES TIMEOUT 300 PROCESSORS 2 LABELS shell)
endforeach()
