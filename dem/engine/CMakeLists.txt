# The DEM engine: particles (SoA), clumps, neighbour grid, contact sub-models, walls and
# meshes, integrator, checkpoint and output. It knows nothing of daq, SQLite or analysis.
draftlab_library(dem
  SOURCES
    src/material.cpp
    src/scaling.cpp
    src/clump.cpp
    src/mesh.cpp
    src/stl.cpp
    src/system.cpp
    src/neighbors.cpp
    src/forces.cpp
    src/stepper.cpp
    src/checkpoint.cpp
    src/vtk.cpp
    src/force_csv.cpp
  DEPS draftlab::core Eigen3::Eigen OpenMP::OpenMP_CXX)
# The force loop is the hot path: let the compiler use the machine's vector units only when
# asked (a portable build stays the default).
option(DRAFTLAB_DEM_NATIVE "Compile the DEM engine with -march=native" OFF)
if(DRAFTLAB_DEM_NATIVE)
  target_compile_options(draftlab_dem PRIVATE -march=native)
endif()
# The engine never reads errno nor traps on floating-point exceptions: without them a square root
# is one instruction (no test and call for a negative argument) and the compiler may turn small
# branches into selects. Neither changes a computed value.
target_compile_options(draftlab_dem PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O3> -fno-math-errno -fno-trapping-math)
