#!/bin/sh
# The loop closed on the DEM, end to end at `fast` on a tiny design: the DEM's own predictions
# times 2.5 (a stronger field) with the tine short of its nominal depth at 25 cm (21 cm
# attained) and 2 % noise are the "measured" data; `loop --model dem` must find attained_depth
# on the DEM's table and, re-simulating the tine at its working depth (the runs are cached from
# step 1), give an error below the error before.
# Usage: bench/loop/dem_closed_loop.sh BUILD_DIR OUT_DIR   (about 2-3 min of CPU at fast, one thread)
set -eu
build=${1:-build}; out=${2:-/tmp/dem_closed_loop}
mkdir -p "$out"; cache="$out/cache"
d="$build/app/draftlab"
# 1. The DEM at the three working depths the design needs (one bed, three passes).
printf 'block,speed_kph,rake_deg,depth_cm,attained_depth_cm\n1,5,45,15,15\n1,5,45,25,25\n1,5,45,25,21\n' > "$out/sheet.csv"
"$d" predict --model dem --fidelity fast --threads 1 --cache "$cache" --treatments "$out/sheet.csv" --out "$out/dem.csv"
# 2. Measured: 2.5 x the DEM at the working depth, x (1 + 0.02 z) with fixed standard normal draws z.
awk -F, 'NR==FNR { if (FNR > 1) { for (i = 1; i <= NF; ++i) if (h[i] == "predicted_kN_per_cm") p[FNR-1] = $i; }
                   else for (i = 1; i <= NF; ++i) h[i] = $i; next }
  BEGIN { split("0.31 -1.20 0.85 -0.42 1.57 -0.66 0.08 1.02 -1.49 0.44 -0.15 0.93 -0.77 0.26 1.31 -0.58", z, " ");
          print "block,speed_kph,rake_deg,depth_cm,attained_depth_cm,measured_kN_per_cm"; n = 0 }
  END { for (b = 1; b <= 4; ++b) for (r = 1; r <= 2; ++r) {
          printf "%d,5,45,15,15,%.6f\n", b, 2.5 * p[1] * (1 + 0.02 * z[++n]);
          printf "%d,5,45,25,21,%.6f\n", b, 2.5 * p[3] * (1 + 0.02 * z[++n]); } }' "$out/dem.csv" /dev/null > "$out/measured.csv"
# 3. The loop on the DEM, its effects simulated (the default).
"$d" loop --model dem --fidelity fast --threads 1 --cache "$cache" --measured "$out/measured.csv" --json "$out/loop.json" \
  | tee "$out/loop.txt"
