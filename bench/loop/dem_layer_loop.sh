#!/bin/sh
# The loop closed on the DEM with one undeclared effect put into the DEM itself: "measured" is the
# DEM's own draft (x 2, a stronger field) on a bed that bonds EFFECT times as strongly below
# LAYER_CM (EFFECT=layer) or with soil-tine adhesion of ADHESION_KPA (EFFECT=adhesion), with 2 %
# noise, on 4 blocks x 2 replicates x depths 10/13/16 cm x rakes 45/60 at 5 km/h. `loop --model
# dem` must name the effect on the plain DEM's table and, simulating it, bring the error below
# the error before.
# Usage: bench/loop/dem_layer_loop.sh BUILD_DIR OUT_DIR [EFFECT]   (check preset, one thread)
set -eu
build=${1:-build}; out=${2:-/tmp/dem_layer_loop}; effect=${3:-layer}
mkdir -p "$out"; cache="$out/cache"
d="$build/app/draftlab"
sheet="$out/sheet.csv"
printf 'block,speed_kph,rake_deg,depth_cm\n' > "$sheet"
for rake in 45 60; do for depth in 10 13 16; do printf '1,5,%s,%s\n' "$rake" "$depth" >> "$sheet"; done; done
# 1. The plain DEM (the loop's table) and the DEM with the effect (the "field").
"$d" predict --model dem --fidelity check --threads 1 --cache "$cache" --treatments "$sheet" --out "$out/dem.csv"
case "$effect" in
  layer) field="--layer-depth-cm ${LAYER_CM:-10} --layer-strength-ratio ${RATIO:-3}" ;;
  adhesion) field="--tool-adhesion-kpa ${ADHESION_KPA:-5}" ;;
  *) echo "EFFECT: layer or adhesion" >&2; exit 2 ;;
esac
# shellcheck disable=SC2086
"$d" predict --model dem --fidelity check --threads 1 --cache "$cache" --treatments "$sheet" $field --out "$out/field.csv"
# 2. Measured: 2 x the field's draft x (1 + 0.02 z), z fixed standard-normal draws.
awk -F, 'NR==FNR { if (FNR > 1) { for (i = 1; i <= NF; ++i) if (h[i] == "predicted_kN_per_cm") p[FNR-1] = $i; }
                   else for (i = 1; i <= NF; ++i) h[i] = $i; next }
  BEGIN { split("0.31 -1.20 0.85 -0.42 1.57 -0.66 0.08 1.02 -1.49 0.44 -0.15 0.93 -0.77 0.26 1.31 -0.58 0.12 -0.91 0.67 -0.33 1.12 -1.05 0.49 -0.21 0.73 -0.64 0.18 1.44 -0.87 0.36 -1.33 0.95 -0.07 0.58 -0.49 1.21 -0.28 0.81 -1.12 0.04 0.62 -0.71 0.29 -0.95 1.06 -0.38 0.15 -0.55", z, " ");
          print "block,speed_kph,rake_deg,depth_cm,measured_kN_per_cm"; n = 0 }
  END { split("45 45 45 60 60 60", rk, " "); split("10 13 16 10 13 16", dp, " ");
        for (b = 1; b <= 4; ++b) for (r = 1; r <= 2; ++r) for (k = 1; k <= 6; ++k)
          printf "%d,5,%s,%s,%.6f\n", b, rk[k], dp[k], 2 * p[k] * (1 + 0.02 * z[++n]); }' "$out/field.csv" /dev/null > "$out/measured.csv"
# 3. The loop on the DEM, its effects simulated (the default).
"$d" loop --model dem --fidelity check --threads 1 --cache "$cache" --measured "$out/measured.csv" --json "$out/loop.json" \
  | tee "$out/loop.txt"
