#!/usr/bin/env bash
# The same DEM study as 1 rank x 2 threads and as 2 ranks x 1 thread (mpirun, issue 24), each from
# an empty cache (beds included), on this machine: wall and CPU time of each, and the two CSVs
# compared byte for byte. Needs the MPI build (-DDRAFTLAB_MPI=ON, scripts/setup.sh does it).
#
#   bench/scenario/mpi_ranks.sh [BUILD_DIR]     # FIDELITY=check, TREATMENTS=(5 speeds, rake 45, 10 cm)
#   FIDELITY=fast TREATMENTS=data/thesis/thesis_appendix_b_specific_draft.csv bench/scenario/mpi_ranks.sh
#
# Cost: `check` with its 5 treatments about 4 min of CPU (a bed and 5 passes, twice); the Appendix B
# study at `fast` about 2 x 69 min of CPU by the estimate (2 beds, 48 passes each time; the
# estimate was low by up to 3x under contention, docs/studies/2026-12-21-loop-closed-on-dem.md).
# Writes bench/scenario/results/mpi_ranks.csv (config,fidelity,treatments,wall_s,user_s,sys_s,
# same_csv) and keeps its caches in WORK (default /tmp/draftlab-mpi-ranks, emptied first).
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
exe=$build/app/draftlab
[ -x "$exe" ] || { echo "build $exe first" >&2; exit 2; }
fidelity=${FIDELITY:-check}
work=${WORK:-/tmp/draftlab-mpi-ranks}
rm -rf "$work"
mkdir -p "$work" bench/scenario/results
treatments=${TREATMENTS:-}
if [ -z "$treatments" ]; then
  # Five passes that reach a steady draft in the small `check` bin (rake 45 at 10 cm; at 15 cm and
  # 3 km/h its stretch drifted 49 %, over the preset's 25 %, and predict stops there, exit 1).
  treatments=$work/treatments.csv
  printf 'block,speed_kph,rake_deg,depth_cm\n1,6,45,10\n1,8,45,10\n1,10,45,10\n1,12,45,10\n1,15,45,10\n' > "$treatments"
fi
n=$("$exe" predict --model dem --fidelity "$fidelity" --treatments "$treatments" --out "$work/x.csv" \
      --estimate-cost 2>&1 | sed -n 's/.*dem: \([0-9]*\) distinct treatments.*/\1/p')
export OMP_WAIT_POLICY=passive OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
out=bench/scenario/results/mpi_ranks.csv
echo "config,fidelity,treatments,wall_s,user_s,sys_s,same_csv" > "$out"

run() {  # $1 label, then the command
  local label=$1; shift
  if ! /usr/bin/time -f "%e %U %S" -o "$work/$label.time" "$@" 2> "$work/$label.log"; then
    echo "$label failed: $(tr '\r' '\n' < "$work/$label.log" | grep -m1 'error')" >&2
    exit 1
  fi
  read -r wall user sys < "$work/$label.time"
  echo "$label $wall s wall, $user s user" >&2
  echo "$wall $user $sys"
}
t1=$(run one_rank_2_threads nice -n 10 "$exe" predict --model dem --fidelity "$fidelity" --treatments "$treatments" \
       --cache "$work/cache1" --threads 2 --out "$work/one.csv")
t2=$(run two_ranks_1_thread nice -n 10 mpirun -np 2 --oversubscribe --bind-to none "$exe" predict --model dem \
       --fidelity "$fidelity" --treatments "$treatments" --cache "$work/cache2" --threads 1 --out "$work/two.csv")
same=no
cmp -s "$work/one.csv" "$work/two.csv" && same=yes
read -r w u s <<< "$t1"; echo "1 rank x 2 threads,$fidelity,$n,$w,$u,$s,$same" >> "$out"
read -r w u s <<< "$t2"; echo "2 ranks x 1 thread,$fidelity,$n,$w,$u,$s,$same" >> "$out"
cat "$out"
grep -h '^\[dem\]' "$work/two_ranks_1_thread.log" >&2 || true
