cmake_minimum_required(VERSION 3.25)
project(draftlab VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

option(DRAFTLAB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DRAFTLAB_BENCH "Build the Google Benchmark programs in bench/" OFF)
option(DRAFTLAB_TESTS "Build the GoogleTest suites" ON)
# Links the command line with Debian's Open MPI (libopenmpi-dev) so that `mpirun draftlab ...`
# shares a study's simulations among the ranks (docs/reference/mpi.md). Off: MPI-free.
option(DRAFTLAB_MPI "Build the command line with MPI (the dist_mpi library)" OFF)

find_package(Boost 1.74 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Qt6 REQUIRED COMPONENTS Core Gui Svg)
find_package(OpenMP REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(libserialport REQUIRED IMPORTED_TARGET libserialport)
if(DRAFTLAB_MPI)
  find_package(MPI REQUIRED COMPONENTS C)  # MPI::MPI_C and MPIEXEC_EXECUTABLE, for dist/ and tests/
endif()

# Warnings are errors on our code only: third-party headers come in through
# imported targets, which CMake marks as SYSTEM includes.
add_library(draftlab_warnings INTERFACE)
target_compile_options(draftlab_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Werror
  # Designated initialisers that leave optional members at their defaults are intended.
  -Wno-missing-field-initializers)
if(DRAFTLAB_SANITIZE)
  target_compile_options(draftlab_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(draftlab_warnings INTERFACE -fsanitize=address,undefined)
endif()

# draftlab_library(NAME SOURCES... DEPS ...): one static library per concern,
# public headers under NAME/include/draftlab/NAME/, exported as draftlab::NAME.
function(draftlab_library name)
  cmake_parse_arguments(ARG "" "DIR" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  if(NOT ARG_DIR)
    set(ARG_DIR ${CMAKE_CURRENT_SOURCE_DIR})
  endif()
  add_library(draftlab_${name} STATIC ${ARG_SOURCES})
  add_library(draftlab::${name} ALIAS draftlab_${name})
  target_include_directories(draftlab_${name} PUBLIC ${ARG_DIR}/include)
  target_link_libraries(draftlab_${name} PUBLIC ${ARG_DEPS} PRIVATE draftlab_warnings ${ARG_PRIVATE_DEPS})
endfunction()

add_subdirectory(core)
foreach(dir daq dem analysis dist firmware-sim)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
add_subdirectory(app)

if(DRAFTLAB_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(DRAFTLAB_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
