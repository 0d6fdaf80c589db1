#!/bin/sh
# The loop closed on the DEM with one undeclared effect put into the DEM itself: "measured" is the
# DEM's own draft (x 2, a stronger field) on a bed that bonds RATIO times as strongly below
# LAYER_CM (EFFECT=layer) or with soil-tine adhesion of ADHESION_KPA (EFFECT=adhesion), with 2 %
# noise, on 4 blocks x 2 replicates x DEPTHS x RAKES at 5 km/h. `loop --model dem` must name the
# effect on the plain DEM's table and, simulating it, bring the error below the error before.
# Usage: bench/loop/dem_layer_loop.sh BUILD_DIR OUT_DIR [EFFECT]
#   PRESET=check RAKES="45 60" DEPTHS="10 13 16" LAYER_CM=10 RATIO=3 ADHESION_KPA=5 THREADS=1
set -eu
build=${1:-build}; out=${2:-/tmp/dem_layer_loop}; effect=${3:-layer}
preset=${PRESET:-check}; rakes=${RAKES:-45 60}; depths=${DEPTHS:-10 13 16}
mkdir -p "$out"; cache="$out/cache"
d="$build/app/draftlab"
dem="--model dem --fidelity $preset --threads ${THREADS:-1} --cache $cache"
sheet="$out/sheet.csv"
printf 'block,speed_kph,rake_deg,depth_cm\n' > "$sheet"
for rake in $rakes; do for depth in $depths; do printf '1,5,%s,%s\n' "$rake" "$depth" >> "$sheet"; done; done
# 1. The plain DEM (the loop's table) and the DEM with the effect (the "field").
# shellcheck disable=SC2086
"$d" predict $dem --treatments "$sheet" --out "$out/dem.csv"
case "$effect" in
  layer) field="--layer-depth-cm ${LAYER_CM:-10} --layer-strength-ratio ${RATIO:-3}" ;;
  adhesion) field="--tool-adhesion-kpa ${ADHESION_KPA:-5}" ;;
  *) echo "EFFECT: layer or adhesion" >&2; exit 2 ;;
esac
# shellcheck disable=SC2086
"$d" predict $dem --treatments "$sheet" $field --out "$out/field.csv"
# 2. Measured: 2 x the field's draft x (1 + 0.02 z), z fixed standard-normal draws, each sheet row
# run in 4 blocks x 2 replicates.
awk -F, 'FNR == 1 { for (i = 1; i <= NF; ++i) h[$i] = i; next }
  { ++k; rk[k] = $h["rake_deg"]; dp[k] = $h["depth_cm"]; p[k] = $h["predicted_kN_per_cm"] }
  BEGIN { split("0.31 -1.20 0.85 -0.42 1.57 -0.66 0.08 1.02 -1.49 0.44 -0.15 0.93 -0.77 0.26 1.31 -0.58 0.12 -0.91 0.67 -0.33 1.12 -1.05 0.49 -0.21 0.73 -0.64 0.18 1.44 -0.87 0.36 -1.33 0.95 -0.07 0.58 -0.49 1.21 -0.28 0.81 -1.12 0.04 0.62 -0.71 0.29 -0.95 1.06 -0.38 0.15 -0.55", z, " ")
          print "block,speed_kph,rake_deg,depth_cm,measured_kN_per_cm"; n = 0 }
  END { for (b = 1; b <= 4; ++b) for (r = 1; r <= 2; ++r) for (i = 1; i <= k; ++i)
          printf "%d,5,%s,%s,%.6f\n", b, rk[i], dp[i], 2 * p[i] * (1 + 0.02 * z[n++ % 48 + 1]); }' "$out/field.csv" > "$out/measured.csv"
# 3. The loop on the DEM, its effects simulated (the default).
# shellcheck disable=SC2086
"$d" loop $dem --measured "$out/measured.csv" --json "$out/loop.json" | tee "$out/loop.txt"
