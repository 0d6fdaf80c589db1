# Sharing a study's independent simulations among processes: the team of ranks (one rank, or
# MPI_COMM_WORLD in the MPI build) and the sharing of jobs whose results live in files. In the
# MPI build, dist links its MPI part (dist_mpi: the one source that includes mpi.h), so that
# dist::world() is MPI_COMM_WORLD under mpirun; the MPI-free build has no MPI at all.
draftlab_library(dist
  SOURCES src/team.cpp src/share.cpp src/world.cpp
  DEPS draftlab::core Threads::Threads)
if(DRAFTLAB_MPI)
  add_library(draftlab_dist_mpi STATIC src/team_mpi.cpp)
  add_library(draftlab::dist_mpi ALIAS draftlab_dist_mpi)
  target_include_directories(draftlab_dist_mpi PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(draftlab_dist_mpi PRIVATE MPI::MPI_C draftlab_warnings)
  # The C API only: mpi.h would otherwise pull in Open MPI's deprecated C++ bindings.
  target_compile_definitions(draftlab_dist_mpi PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
  target_link_libraries(draftlab_dist PRIVATE draftlab_dist_mpi)
  target_compile_definitions(draftlab_dist PRIVATE DRAFTLAB_MPI=1)
endif()
