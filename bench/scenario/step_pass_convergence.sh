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
# mean draft over the measuring stretch, the sd over the passes and its standard error, and the
# mean difference from the pass at BASE_PASS (default pass0.7) on the same beds (their sd and count),
# then the draft's least-squares slopes per halving of the step: the pass's, the bed's, both at one rule.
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
awk -F, -v base="${BASE_PASS:-pass0.7}" 'NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next }
  { split($1, a, "-"); p = match($1, /-(pass|fixed)/); pass = substr($1, p + 1); r = a[1] "," pass
    if (!(r in n)) order[++k] = r
    x = $c["stretch_kN"]; n[r]++; s[r] += x; s2[r] += x * x; b[r] += $c["bulk_density_kg_per_m3"]
    st[r] += $c["pass_steps"]; cpu[r] += $c["tine_cpu_s"]; bed = a[1] "-" a[2]; v[bed, pass] = x; rule_of[bed] = a[1]; seen[pass] = 1
    beds[bed] = 1 }
  END { print "| bed rule | pass rule | passes | draft kN mean | sd | standard error | minus the " base " pass on the same bed: mean (sd, beds) | bed density kg/m3 | pass steps | pass CPU s |"
        print "|---|---|---|---|---|---|---|---|---|---|"
        for (i = 1; i <= k; ++i) { r = order[i]; m = s[r] / n[r]; split(r, q, ",")
          sd = n[r] > 1 ? sqrt((s2[r] - n[r] * m * m) / (n[r] - 1)) : 0
          nd = 0; d1 = 0; d2 = 0
          for (bd in beds) if (rule_of[bd] == q[1] && ((bd, q[2]) in v) && ((bd, base) in v) && q[2] != base) {
            d = v[bd, q[2]] - v[bd, base]; nd++; d1 += d; d2 += d * d }
          diff = "-"
          if (nd > 0) { dm = d1 / nd; dsd = nd > 1 ? sqrt((d2 - nd * dm * dm) / (nd - 1)) : 0
            diff = sprintf("%+.3f (%.3f, %d)", dm, dsd, nd) }
          printf "| %s | %s | %d | %.3f | %.3f | %.3f | %s | %.0f | %.0f | %.0f |\n", q[1], q[2], n[r], m, sd, sd / sqrt(n[r]),
                 diff, b[r] / n[r], st[r] / n[r], cpu[r] / n[r] }
        # Least-squares slopes against the fraction taken off 0.7, as kN per halving from 0.7 (0.35 off):
        # the pass (each pass less the 0.7 pass on its bed, through the origin), the bed (the 0.7 passes
        # against their beds rule) and the two at one rule (bed and pass at the same fraction).
        np_ = 0; sxy = 0; sxx = 0
        for (bd in beds) for (q2 in seen) if (q2 ~ /^pass/ && q2 != "pass0.7" && ((bd, q2) in v) && ((bd, "pass0.7") in v)) {
          xx = 0.7 - substr(q2, 5); yy = v[bd, q2] - v[bd, "pass0.7"]; np_++; sxy += xx * yy; sxx += xx * xx; px[np_] = xx; py[np_] = yy }
        if (np_ > 1) { sl = sxy / sxx; rr = 0; for (i = 1; i <= np_; ++i) rr += (py[i] - sl * px[i])^2
          printf "\npass: %+.4f +- %.4f kN per halving (%d passes paired with their beds 0.7 pass)\n", 0.35 * sl, 0.35 * sqrt(rr / (np_ - 1) / sxx), np_ }
        fit("bed", "pass0.7"); fit("one rule", "") }
  function fit(what, pass,   bd, m, xx, yy, n1, mx, my, sxx1, sxy1, i, sl, rr, a0) {
    n1 = 0; mx = 0; my = 0
    for (bd in beds) { xx = 0.7 - substr(rule_of[bd], 4); q2 = pass == "" ? "pass" substr(rule_of[bd], 4) : pass
      if ((bd, q2) in v) { n1++; fx[n1] = xx; fy[n1] = v[bd, q2]; mx += xx; my += v[bd, q2] } }
    if (n1 < 3) return
    mx /= n1; my /= n1; sxx1 = 0; sxy1 = 0
    for (i = 1; i <= n1; ++i) { sxx1 += (fx[i] - mx)^2; sxy1 += (fx[i] - mx) * (fy[i] - my) }
    if (sxx1 == 0) return
    sl = sxy1 / sxx1; a0 = my - sl * mx; rr = 0; for (i = 1; i <= n1; ++i) rr += (fy[i] - a0 - sl * fx[i])^2
    printf "%s: %+.4f +- %.4f kN per halving (%d passes; %.3f kN at 0.7)\n", what, 0.35 * sl, 0.35 * sqrt(rr / (n1 - 2) / sxx1), n1, a0 }' "$out"
