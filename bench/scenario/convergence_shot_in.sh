#!/usr/bin/env bash
# The convergence study again on the `fast` bed as the preset now makes it (shot in at 20 m/s from a
# plate, bin 0.6 m high, pass stopping 12 cm + half a depth short of the far wall, overlap guard 60 %):
# draft against bin length, particle radius and bin width, 3 km/h, rake 45. The older study
# (convergence.sh's own grid) was made on the bed let fall at once, in 0.5 m high bins.
#
#   bench/scenario/convergence_shot_in.sh [BUILD_DIR]
#
# Writes bench/scenario/results/convergence_shot_in.csv and convergence_shot_in_series.csv; resumes
# as convergence.sh does. The plate's rate is Table 5.7's 4000 particles/s per 400 x 200 mm of plate
# at 12.5 mm, scaled with the plate's area and, for smaller particles, by (12.5 mm / r)^3 so that
# every fill lays down the same volume per second (at 12.5 mm the rate did not change the bed:
# results/bed_fill.txt).
set -euo pipefail
cd "$(dirname "$0")/../.."
results=bench/scenario/results
# label radius_mm length_m width_m rake_deg depths_cm [KEY=VALUE...], most important first.
GRID="
L1.2        12.5 1.2 0.2 45 25,40 fill_rate_per_s=12000
L0.8        12.5 0.8 0.2 45 25,40 fill_rate_per_s=8000
L1.2-rep1   12.5 1.2 0.2 45 25,40 fill_rate_per_s=12000 settle_s=0.52
L0.8-r10    10   0.8 0.2 45 25,40 fill_rate_per_s=15625
L0.8-r8     8    0.8 0.2 45 25,40 fill_rate_per_s=30518
L0.8-W0.3   12.5 0.8 0.3 45 25,40 fill_rate_per_s=12000
L1.6        12.5 1.6 0.2 45 25,40 fill_rate_per_s=16000
L0.8-W0.4   12.5 0.8 0.4 45 25,40 fill_rate_per_s=16000
L0.8-rep1   12.5 0.8 0.2 45 25,40 fill_rate_per_s=8000 settle_s=0.52
L0.8-r6.5   6.5  0.8 0.2 45 25    fill_rate_per_s=56890
" OUT=$results/convergence_shot_in.csv SERIES=$results/convergence_shot_in_series.csv \
  exec bench/scenario/convergence.sh "$@"
