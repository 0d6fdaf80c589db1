#!/usr/bin/env bash
# The draft and the bed against the time-step rule (issue 20), several beds per rule: the presets'
# fixed step (20 % of Rayleigh, the old rule: STABLE=1e9 never shortens it), and each loaded step
# kept at 0.7 (the default) and 0.35 of the contacts' stable step (keep_step_stable). One pass per
# bed (3 km/h, rake 45, 15 cm) at PRESET (default check). Resumable: a (rule, bed) row already in
# the results file is skipped.
#
#   bench/scenario/step_convergence.sh [BUILD_DIR]   # PRESET=check BEDS="0 1 2" THREADS=2 RULES="1e9 0.7 0.35"
#
# Writes bench/scenario/results/step_convergence_PRESET.csv (scenario_convergence's columns) and
# prints the per-rule mean and bed-to-bed spread of the draft and the bulk density.
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
exe=$build/bench/scenario/scenario_convergence
[ -x "$exe" ] || { echo "build $exe first (-DDRAFTLAB_BENCH=ON)" >&2; exit 2; }
preset=${PRESET:-check}
out=bench/scenario/results/step_convergence_$preset.csv
for rule in ${RULES:-1e9 0.7 0.35}; do
  for bed in ${BEDS:-0 1 2}; do
    label="stable$rule-bed$bed"
    if [ -f "$out" ] && grep -q "^$label," "$out"; then continue; fi
    echo "== $label" >&2
    "$exe" out="$out" preset="$preset" stable_fraction="$rule" bed_seed="$bed" speed_kph=3 rake_deg=45 \
      depths_cm=15 threads="${THREADS:-2}" label="$label"
  done
done
# Per rule: beds, mean draft (stretch), bed-to-bed sd, mean bulk density and its sd, CPU per bed+pass.
awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next }
  { split($1, a, "-bed"); r = a[1]; if (!(r in n)) order[++k] = r
    n[r]++; d[r] += $c["stretch_kN"]; d2[r] += $c["stretch_kN"]^2; b[r] += $c["bulk_density_kg_per_m3"]
    b2[r] += $c["bulk_density_kg_per_m3"]^2; cpu[r] += $c["bed_cpu_s"] + $c["tine_cpu_s"]
    st[r] += $c["pass_steps"]; bs[r] += $c["bed_steps"]
    if (!(r in mn) || $c["pass_min_step_s"] + 0 < mn[r]) mn[r] = $c["pass_min_step_s"] + 0 }
  END { print "| rule | beds | draft kN (mean +- sd over beds) | bulk density kg/m3 (mean +- sd) | bed steps | pass steps | shortest pass step s | CPU s per bed + pass |"
        print "|---|---|---|---|---|---|---|---|"
        for (i = 1; i <= k; ++i) { r = order[i]; m = d[r] / n[r]; bm = b[r] / n[r]
          sd = n[r] > 1 ? sqrt((d2[r] - n[r] * m * m) / (n[r] - 1)) : 0; bsd = n[r] > 1 ? sqrt((b2[r] - n[r] * bm * bm) / (n[r] - 1)) : 0
          printf "| %s | %d | %.3f +- %.3f | %.0f +- %.0f | %.0f | %.0f | %.3g | %.0f |\n", r, n[r], m, sd, bm, bsd, bs[r] / n[r], st[r] / n[r], mn[r], cpu[r] / n[r] } }' "$out"
