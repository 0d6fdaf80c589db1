#!/usr/bin/env bash
# The convergence study's table, from what bench/scenario/convergence.sh wrote: per pass the
# steady-state result of the scenario library (draft mean and 95 % CI over the window it found, or
# why there is none) and, to compare every variant over the same stretch of soil whatever its
# window, the mean draft over fixed stretches of the tine's travel: 0.10-0.20 m (after the entry
# transient; the 0.4 m bin's pass is 0.21 m), 0.30-0.40 m and 0.50-0.60 m where the pass is that
# long. A stretch mean is a plain mean of the 2 ms samples, not a steady-state estimate.
#
#   bench/scenario/convergence_table.sh [STEM]   # default convergence: reads results/STEM.csv and
#                                                # STEM_series.csv, writes STEM_table.csv, prints Markdown
set -euo pipefail
cd "$(dirname "$0")"
stem=${1:-convergence}
awk -F, -v OFS=, '
  FNR == 1 { next }
  FILENAME == ARGV[1] {
    k = $1 "|" $8; speed[k] = $6 / 3.6; order[++n] = k; row[k] = $0; next }
  { k = $1 "|" $5; if (!(k in speed)) next; x = $6 * speed[k]
    for (s = 0; s < 3; ++s) { lo = 0.1 + 0.2 * s; if (x >= lo && x < lo + 0.1) { sum[k, s] += $7; cnt[k, s]++ } } }
  END {
    print "label,radius_mm,bin_length_m,bin_width_m,rake_deg,depth_cm,particles,pass_m,steady,draft_kN,ci_low_kN," \
          "ci_high_kN,window_begin_s,window_end_s,stretch_0.1_0.2_kN,stretch_0.3_0.4_kN,stretch_0.5_0.6_kN," \
          "cpu_s,reason"
    for (i = 1; i <= n; ++i) {
      k = order[i]; split(row[k], f, ",")
      line = f[1] OFS f[2] OFS f[3] OFS f[4] OFS f[7] OFS f[8] OFS f[9] OFS f[14] OFS f[16] OFS f[17] OFS f[18] \
             OFS f[19] OFS f[20] OFS f[21]
      for (s = 0; s < 3; ++s) line = line OFS (cnt[k, s] ? sprintf("%.3f", sum[k, s] / cnt[k, s]) : "")
      # CPU: the bed (made once for all depths of a label) plus this pass.
      print line, sprintf("%.1f", f[26] + f[28]), f[31]
    }
  }' "results/$stem.csv" "results/${stem}_series.csv" > "results/${stem}_table.csv"
awk -F, 'NR == 1 { next }
  { d = ($9 == "yes") ? sprintf("%.3f [%.3f, %.3f], %.2f-%.2f s", $10, $11, $12, $13, $14) : "none"
    if ($9 != "yes" && $19 ~ /aborted/) d = "aborted (overlap limit)"
    else if ($9 != "yes" && $19 ~ /drifts/) d = "none (drifts)"
    printf "| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", $1, $2, $3, $4, $5, $6, $7, d, \
      ($15 == "" ? "-" : $15), ($16 == "" ? "-" : $16), ($17 == "" ? "-" : $17), $18 }' "results/${stem}_table.csv"
