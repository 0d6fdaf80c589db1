#!/usr/bin/env bash
# The convergence study of the DEM tine scenario (issue 7): draft of one treatment against particle
# radius, bin length and bin width, each a variant of the `fast` preset (everything else the
# preset's: materials, contact parameters of thesis Table 5.10, step 20 % of Rayleigh, bed skimmed
# at 0.495 m, pass from 7 cm after the leading wall to 12 cm before the far one).
#
#   bench/scenario/convergence.sh [BUILD_DIR]        # default build/
#
# Writes bench/scenario/results/convergence.csv (one row per pass) and convergence_series.csv (the
# draft series of every pass). A point already in convergence.csv is skipped, so an interrupted
# study resumes; delete the CSVs to start again. OUT=FILE, SERIES=FILE and GRID=TEXT (rows as
# below) run another study into other files. One thread per run, niced (shared 2-core machine):
# wall times include waiting for a core, the *_cpu_s columns do not. LAUNCH="mpirun -np 2 ..." with
# CACHE=DIR (a folder every rank sees) shares each point's depths among the ranks; a point's
# rows are the same, its bed_*_s columns the passing rank's time to get the bed (made or read).
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
exe=$build/bench/scenario/scenario_convergence
[ -x "$exe" ] || { echo "build $exe first (cmake -DDRAFTLAB_SCENARIO_SIM=ON -DDRAFTLAB_BENCH=ON)" >&2; exit 2; }
results=bench/scenario/results
mkdir -p "$results"
out=${OUT:-$results/convergence.csv}
series=${SERIES:-$results/convergence_series.csv}

# label radius_mm length_m width_m rake_deg depths_cm [KEY=VALUE...], in order of importance (an interrupted run
# has the first ones). Each family changes one thing from the fast point (12.5 mm, 0.4 x 0.2 m bin,
# rake 45): bin length; particle radius and bin width in the 0.4 m bin; rake 30 and 75 deg (the
# rake 30 pass reached no steady state in the 0.4 m bin); then radius and width in a 0.6 m bin.
# The rep rows are the same variant on another bed: the library seeds its factory with a fixed
# seed, so a 0.02 s longer settle stands in for a new seed and shows the bed-to-bed scatter.
grid=${GRID:-"
base        12.5 0.4 0.2 45 25,40
L0.6        12.5 0.6 0.2 45 25,40
L0.8        12.5 0.8 0.2 45 25,40
base-rep1   12.5 0.4 0.2 45 25,40 settle_s=0.52
base-rep2   12.5 0.4 0.2 45 25,40 settle_s=0.54
r10         10   0.4 0.2 45 25,40
r8          8    0.4 0.2 45 25,40
W0.3        12.5 0.4 0.3 45 25,40
rake30      12.5 0.4 0.2 30 25,40
L0.6-rake30 12.5 0.6 0.2 30 25,40
L0.6-r10    10   0.6 0.2 45 25,40
L0.6-W0.3   12.5 0.6 0.3 45 25,40
L1.0        12.5 1.0 0.2 45 25,40
W0.4        12.5 0.4 0.4 45 25,40
L0.6-r8     8    0.6 0.2 45 25
L0.8-rake30 12.5 0.8 0.2 30 25,40
L0.6-rake75 12.5 0.6 0.2 75 25,40
L0.8-rep1   12.5 0.8 0.2 45 25,40 settle_s=0.52
"}

while read -r label radius length width rake depths extra; do
  [ -n "${label:-}" ] || continue
  if [ -f "$out" ] && grep -q "^$label," "$out"; then
    echo "$label: already in $out, skipped"
    continue
  fi
  echo "$label: radius $radius mm, bin $length x $width m, rake $rake deg, depths $depths cm ${extra:-}"
  nice -n 10 ${LAUNCH:-} "$exe" ${CACHE:+cache="$CACHE"} out="$out" series="$series" label="$label" radius_mm="$radius" length_m="$length" \
    width_m="$width" speed_kph="${SPEED:-3}" rake_deg="$rake" depths_cm="$depths" threads="${THREADS:-1}" ${extra:-}
done <<< "$grid"
echo "wrote $out and $series"
