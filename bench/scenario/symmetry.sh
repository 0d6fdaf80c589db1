#!/usr/bin/env bash
# The symmetric half-bin against the full bin (issue 20): one small treatment (3 km/h, rake 45,
# DEPTH cm) in a small bin (0.6 x 0.3 m, bed 0.2 m deep; frictionless walls) simulated whole and as
# the half y >= 0 with a frictionless symmetry wall at the tine's mid-plane, on SEEDS beds each.
#
#   bench/scenario/symmetry.sh [BUILD_DIR]    # RADIUS_MM=12.5 DEPTH=10 SEEDS="0 1 2" LENGTH=0.6 WIDTH=0.3
#                                             # BED=0.2 HEIGHT=0.3 OUT=bench/scenario/results/symmetry.csv
#
# Rows go to OUT (scenario_convergence's columns; label half-SEED / full-SEED); the fixed measuring
# stretch is the stretch_kN column. The fill keeps `fast`'s volume per second per m2 of plate at any
# radius (Table 5.7's 4000/s per 0.4 x 0.2 m at 12.5 mm, times (12.5 / r)^3).
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
exe=$build/bench/scenario/scenario_convergence
[ -x "$exe" ] || { echo "build $exe first (-DDRAFTLAB_BENCH=ON)" >&2; exit 2; }
r=${RADIUS_MM:-12.5}; depth=${DEPTH:-10}; L=${LENGTH:-0.6}; W=${WIDTH:-0.3}; bed=${BED:-0.2}; H=${HEIGHT:-0.3}
out=${OUT:-bench/scenario/results/symmetry.csv}
for seed in ${SEEDS:-0 1 2}; do
  for half in 1 0; do
    simulated=$(awk -v w="$W" -v h="$half" 'BEGIN { print (h ? w / 2 : w) }')
    rate=$(awk -v r="$r" -v l="$L" -v w="$simulated" 'BEGIN { printf "%.0f", 4000 / (0.4 * 0.2) * l * w * (12.5 / r)^3 }')
    label=$([ "$half" = 1 ] && echo half || echo full)-$seed
    nice -n 10 "$exe" out="$out" label="$label" radius_mm="$r" length_m="$L" width_m="$W" height_m="$H" \
      bed_height_m="$bed" fill_rate_per_s="$rate" speed_kph=3 rake_deg=45 depths_cm="$depth" half="$half" \
      frictionless_walls=1 bed_seed="$seed" threads="${THREADS:-1}"
  done
done
awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next }
  { split($c["label"], p, "-"); k = p[1]; n[k]++; s[k] += $c["stretch_kN"]; q[k] += $c["stretch_kN"]^2 }
  END { for (k in n) { m = s[k] / n[k]; v = n[k] > 1 ? (q[k] - n[k] * m * m) / (n[k] - 1) : 0
      printf "%s: %d beds, mean %.4f kN, sd %.4f kN\n", k, n[k], m, sqrt(v > 0 ? v : 0) } }' "$out"
