#!/usr/bin/env bash
# How many independent samples a pass's measuring stretch holds: the autocorrelation of the draft
# series (scenario_convergence series=FILE) over each pass's stretch (FROM..TO of its samples,
# default 0.5..0.95, the `check` and `fast` presets' stretch), each pass's own mean removed, pooled
# over the passes; the integrated autocorrelation time (1 + 2 sum of the autocorrelation up to its
# first negative lag) and, from it and the samples' sd, the standard error of one pass's mean.
#
#   bench/scenario/series_autocorrelation.sh SERIES.csv [FROM] [TO]
set -euo pipefail
[ $# -ge 1 ] || { echo "usage: $0 SERIES.csv [FROM] [TO]" >&2; exit 2; }
awk -F, -v from="${2:-0.5}" -v to="${3:-0.95}" -v maxlag=60 -v dt_label=t_s '
  NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next }
  NF == length(c) { l = $c["label"]; if (!(l in n)) order[++k] = l; x[l, ++n[l]] = $c["draft_kN"]; t[l, n[l]] = $c["t_s"] }
  END {
    passes = 0; sdsum = 0; smin = 1e9
    for (q = 1; q <= k; ++q) { l = order[q]; N = n[l]; a = int(N / 2) + 1; b = int(N * to); if (from != 0.5) a = int(N * from) + 1
      if (b - a < maxlag) continue
      ++passes; m = 0; for (i = a; i <= b; ++i) m += x[l, i]; m /= b - a + 1
      v = 0; for (i = a; i <= b; ++i) v += (x[l, i] - m)^2; sdsum += sqrt(v / (b - a)); if (b - a + 1 < smin) smin = b - a + 1
      dt = (t[l, b] - t[l, a]) / (b - a)
      for (L = 0; L <= maxlag; ++L) for (i = a; i + L <= b; ++i) { num[L] += (x[l, i] - m) * (x[l, i + L] - m); cnt[L]++ } }
    if (passes == 0) { print "no pass long enough" > "/dev/stderr"; exit 1 }
    tau = 1; stop = 0
    for (L = 1; L <= maxlag; ++L) { acf[L] = (num[L] / cnt[L]) / (num[0] / cnt[0]); if (!stop && acf[L] < 0) stop = 1; if (!stop) tau += 2 * acf[L] }
    printf "passes %d, stretch %d samples (%.1f ms each), sd of a sample %.3f kN\n", passes, smin, dt * 1000, sdsum / passes
    printf "autocorrelation:"; for (L = 1; L <= maxlag; L += (L < 5 ? 1 : 5)) printf " %d:%.2f", L, acf[L]; printf "\n"
    printf "integrated autocorrelation time %.1f samples (%.0f ms): %.1f independent samples per stretch, standard error of one pass %.3f kN\n",
           tau, tau * dt * 1000, smin / tau, sdsum / passes / sqrt(smin / tau) }' "$1"
