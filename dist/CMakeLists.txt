# Sharing a study's independent simulations among processes: the team of ranks (one rank, or
# MPI_COMM_WORLD in the MPI build) and the sharing of jobs whose results live in files.
draftlab_library(dist
  SOURCES src/team.cpp src/share.cpp
  DEPS draftlab::core Threads::Threads)
if(DRAFTLAB_MPI)
  draftlab_library(dist_mpi
    SOURCES src/team_mpi.cpp
    DEPS draftlab::dist
    PRIVATE_DEPS MPI::MPI_C)
endif()
if(DRAFTLAB_MPI)
  # The C API only: mpi.h would otherwise pull in Open MPI's deprecated C++ bindings.
  target_compile_definitions(draftlab_dist_mpi PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
endif()
