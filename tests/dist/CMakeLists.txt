# The sharing of a study's jobs among ranks, in one process: threads as ranks over a mailbox.
draftlab_test(dist SOURCES share_test.cpp DEPS draftlab::dist draftlab_testing)
# mpirun -np 2 on the command line (the MPI build only): a small `check` study, about a minute
# of CPU, beside the other simulations' lock.
if(DRAFTLAB_MPI)
  draftlab_test(dist_mpi
    SOURCES mpi_cli_test.cpp
    DEPS draftlab_testing
    PROPERTIES RESOURCE_LOCK dem_bed_or_realtime ENVIRONMENT OMP_WAIT_POLICY=passive TIMEOUT 900)
  target_compile_definitions(test_dist_mpi PRIVATE DRAFTLAB_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
