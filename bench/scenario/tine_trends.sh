#!/usr/bin/env bash
# The raked tine's trends at a preset (issue 20): draft against depth at every rake (15, 25, 40 cm;
# rake 30, 45, 60, 75) at one speed, through `predict --model dem`, on the preset's beds. Checks
# that the draft rises with depth at every rake and that at 40 cm the 75 deg tine draws more than
# the 45 deg tine (the measured trend, thesis Appendix B), and prints the shank's share.
#
#   bench/scenario/tine_trends.sh [BUILD_DIR]     # FIDELITY=fast SPEED=5 BEDS=(preset's) THREADS=1
#   LAUNCH="mpirun -np 4" bench/scenario/tine_trends.sh   # the treatments shared among 4 ranks (MPI build)
#
# Writes bench/scenario/results/tine_trends_FIDELITY.csv (the predict output) and _run.txt; the
# cache in WORK (default /tmp/draftlab-tine-trends) lets an interrupted run resume. Exit 1 when a
# trend does not hold (the rows are kept).
source "$(dirname "$0")/common.sh"  # exe, launch, fidelity, results (at the repository root)
speed=${SPEED:-5}
work=${WORK:-/tmp/draftlab-tine-trends}
mkdir -p "$work"
sheet=$work/sheet.csv
echo "block,speed_kph,rake_deg,depth_cm" > "$sheet"
for rake in 30 45 60 75; do for depth in 15 25 40; do echo "1,$speed,$rake,$depth" >> "$sheet"; done; done
out=$results/tine_trends_$fidelity.csv
beds=()
[ -n "${BEDS:-}" ] && beds=(--beds "$BEDS")
start=$(date -u +%FT%TZ)
/usr/bin/time -v nice -n 10 "${launch[@]}" "$exe" predict --model dem --fidelity "$fidelity" --threads "${THREADS:-1}" "${beds[@]}" \
  --cache "$work/cache" --treatments "$sheet" --out "$out" 2> "$work/time.txt"
{
  echo "command: $0 $* (FIDELITY=$fidelity SPEED=$speed BEDS=${BEDS:-preset} THREADS=${THREADS:-1})"
  echo "commit: $(git rev-parse --short HEAD) started $start ended $(date -u +%FT%TZ) on $(nproc) cores"
  grep -E 'dem\]|Elapsed|User time' "$work/time.txt"
} > "$results/tine_trends_${fidelity}_run.txt"
awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next }
  { d[$c["rake_deg"] "," $c["depth_cm"]] = $c["predicted_kN"]
    printf "rake %s depth %s: %.3f kN (beds sd %.3f, shank %.3f kN)\n", $c["rake_deg"], $c["depth_cm"],
      $c["predicted_kN"], $c["bed_sd_kN"], $c["shank_kN"] }
  END { bad = 0
    split("30 45 60 75", r, " ")
    for (k = 1; k <= 4; ++k) {
      if (!(d[r[k] ",25"] > d[r[k] ",15"] && d[r[k] ",40"] > d[r[k] ",25"])) { print "NOT rising with depth at rake " r[k]; bad = 1 }
    }
    if (!(d["75,40"] > d["45,40"])) { print "NOT: rake 75 above rake 45 at 40 cm"; bad = 1 }
    else print "rake 75 / rake 45 at 40 cm: " d["75,40"] / d["45,40"]
    exit bad }' "$out" | tee -a "$results/tine_trends_${fidelity}_run.txt"
