#!/usr/bin/env bash
# The bed's and the pass's part of the draft's dependence on the time step (issue 20), at PRESET
# (default check), 3 km/h, rake 45, 15 cm. Each bed is made once under keep_step_stable at its rule
# and a tine is drawn through fresh copies of it, one pass per pass rule: a fraction of the
# contacts' stable step (pass_stable_fractions) or a fixed step (pass_steps_s, never changed).
#
#   bench/scenario/step_pass_convergence.sh [BUILD_DIR]
#     BED_RULE=0.7 SEEDS="0 1 2" PASS_FRACTIONS=0.7,0.175 PASS_STEPS= THREADS=1 PRESET=check
#   bench/scenario/step_pass_convergence.sh --table     # the table only, from the results file
#
# Resumable: a bed whose first pass is in the results file is skipped. Appends to
# bench/scenario/results/step_convergence_pass_PRESET.csv (scenario_convergence's columns, label
# bedRULE-bedSEED-passFRACTION or -fixedSTEP) and prints, per bed rule and pass rule, the passes, the
# mean draft over the measuring stretch, the sd over the passes and its standard error.
set -euo pipefail
cd "$(dirname "$0")/../.."
preset=${PRESET:-check}
out=bench/scenario/results/step_convergence_pass_$preset.csv
if [ "${1:-}" != "--table" ]; then
  build=${1:-build}
  exe=$build/bench/scenario/scenario_convergence
  [ -x "$exe" ] || { echo "build $exe first (-DDRAFTLAB_BENCH=ON)" >&2; exit 2; }
  rule=${BED_RULE:-0.7}
  for seed in ${SEEDS:-0 1 2}; do
    label="bed$rule-bed$seed"
    if [ -f "$out" ] && grep -q "^$label-" "$out"; then continue; fi
    echo "== $label" >&2
    OMP_WAIT_POLICY=passive "$exe" out="$out" preset="$preset" stable_fraction="$rule" bed_seed="$seed" speed_kph=3 \
      rake_deg=45 depths_cm=15 threads="${THREADS:-1}" label="$label" \
      pass_stable_fractions="${PASS_FRACTIONS-0.7,0.175}" pass_steps_s="${PASS_STEPS:-}"
  done
fi
awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next }
  { split($1, a, "-"); p = match($1, /-(pass|fixed)/); r = a[1] "," substr($1, p + 1); if (!(r in n)) order[++k] = r
    x = $c["stretch_kN"]; n[r]++; s[r] += x; s2[r] += x * x; b[r] += $c["bulk_density_kg_per_m3"]
    st[r] += $c["pass_steps"]; cpu[r] += $c["tine_cpu_s"] }
  END { print "| bed rule | pass rule | passes | draft kN mean | sd | standard error | bed density kg/m3 | pass steps | pass CPU s |"
        print "|---|---|---|---|---|---|---|---|---|"
        for (i = 1; i <= k; ++i) { r = order[i]; m = s[r] / n[r]; split(r, q, ",")
          sd = n[r] > 1 ? sqrt((s2[r] - n[r] * m * m) / (n[r] - 1)) : 0
          printf "| %s | %s | %d | %.3f | %.3f | %.3f | %.0f | %.0f | %.0f |\n", q[1], q[2], n[r], m, sd, sd / sqrt(n[r]),
                 b[r] / n[r], st[r] / n[r], cpu[r] / n[r] } }' "$out"
