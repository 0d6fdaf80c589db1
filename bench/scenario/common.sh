# shellcheck shell=bash
# The preamble of the bench scripts that run the draftlab program; sourced, never run:
#   source "$(dirname "$0")/common.sh"
# Leaves the shell at the repository root with exe (BUILD_DIR's program, the script's first
# argument, default build/), launch (LAUNCH's words put before it, e.g. mpirun -np 4: the ranks
# share the DEM's treatments, docs/reference/mpi.md), fidelity (FIDELITY, default fast) and
# results (the folder the results go in, made here).
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
exe=$build/app/draftlab
read -ra launch <<< "${LAUNCH:-}"
[ -x "$exe" ] || { echo "build $exe first" >&2; exit 2; }
fidelity=${FIDELITY:-fast}
results=bench/scenario/results
mkdir -p "$results"
