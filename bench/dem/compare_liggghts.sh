#!/usr/bin/env bash
# Side by side, in one run: LIGGGHTS 3.8 (Debian package) and `draftlab bench bed` on the same
# settled cohesive bed and the same physics (bench/dem/liggghts/in.common), 1 and 2 ranks/threads,
# at the anchor size (4,787 spheres) and ten times larger. Prints a table and writes
# bench/dem/results/compare.csv. Both codes run in the same script, one after the other, so a
# busy machine slows both; run it when the machine is quiet. Each row records the 1-minute load
# average when it finished. The host's speed drifts from minute to minute (two runs of one binary
# minutes apart differ by up to 30 %), so REPEATS=N runs N rounds, each round both codes at every
# size and worker count one after the other, and the table gives the medians and the median of
# the per-round ratios. Both codes wait as they do by default: LIGGGHTS's MPI ranks poll, draftlab's
# OpenMP threads spin briefly at a barrier and then sleep (libgomp's default; set OMP_WAIT_POLICY
# to choose; passive is kinder to a machine shared with other jobs).
#   bench/dem/compare_liggghts.sh                  # both sizes, one round
#   REPEATS=3 SIZES=1 STEPS=20000 bench/dem/compare_liggghts.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
draftlab=${DRAFTLAB:-$root/build/app/draftlab}
sizes=${SIZES:-"1 10"}
steps=${STEPS:-20000}        # timed steps at the anchor size
steps10=${STEPS10:-2000}     # timed steps at ten times the size
repeats=${REPEATS:-1}
out=${OUT:-$root/bench/dem/results}
mkdir -p "$out"
if ! command -v liggghts >/dev/null || ! command -v mpirun >/dev/null; then
  sudo=""; [ "$(id -u)" = 0 ] || sudo="sudo"
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q liggghts openmpi-bin
fi
[ -x "$draftlab" ] || { echo "build draftlab first (scripts/setup.sh)" >&2; exit 1; }
work="$out/liggghts_work"
mkdir -p "$work"
cp "$root"/bench/dem/liggghts/in.* "$work"/
mpi=(mpirun --allow-run-as-root --oversubscribe)

# particle-steps/s of the last "Loop time of T on P procs for S steps with A atoms" in a log
rate() { awk '/^Loop time of/ {t=$4; s=$9; a=$12} END {printf "%.4g %d %.4g\n", a*s/t, a, t}' "$1"; }

load1() { cut -d" " -f1 /proc/loadavg; }
echo "(load average at the start: $(cut -d' ' -f1-3 /proc/loadavg))"
echo "round,size,code,workers,spheres,steps,seconds,particle_steps_per_s,load1" > "$out/compare.csv"
for round in $(seq 1 "$repeats"); do
for scale in $sizes; do
  n=$(( 4787 * scale )); s=$steps; [ "$scale" = 1 ] || s=$steps10
  ( cd "$work"
    if [ ! -f "settled_${scale}.restart" ]; then
      echo "LIGGGHTS: settling the bed (x$scale) ..." >&2
      "${mpi[@]}" -np 2 liggghts -in in.settle.scaled -var scale "$scale" -log "settle_${scale}.log" > /dev/null
    fi )
  for w in 1 2; do
    ( cd "$work"; "${mpi[@]}" -np "$w" liggghts -in in.bench.scaled -var scale "$scale" -var nsteps "$s" \
        -log "bench_${scale}_${w}.log" > /dev/null )
    read -r lr la lt < <(rate "$work/bench_${scale}_${w}.log")
    echo "$round,x$scale,liggghts,$w,$la,$s,$lt,$lr,$(load1)" >> "$out/compare.csv"
    "$draftlab" bench bed --spheres "$n" --steps "$s" --threads "$w" \
      --cache "$out/draftlab_cache" --json "$out/draftlab_${scale}_${w}.json" > /dev/null
    python3 - "$out/draftlab_${scale}_${w}.json" "$round" "$scale" "$w" "$(load1)" >> "$out/compare.csv" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
print(f"{sys.argv[2]},x{sys.argv[3]},draftlab,{sys.argv[4]},{j['spheres']},{j['steps']},{j['seconds']:.4g},{j['particle_steps_per_s']:.4g},{sys.argv[5]}")
PY
  done
done
done
python3 - "$out/compare.csv" <<'PY'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
print(f"{'bed':>5} {'workers':>7} {'rounds':>6} {'LIGGGHTS p-steps/s':>19} {'draftlab p-steps/s':>19} {'ratio':>6} {'ratio range':>12} {'load':>9}")
for size in dict.fromkeys(r['size'] for r in rows):
    for w in ('1', '2'):
        def rate(code):
            return {r['round']: float(r['particle_steps_per_s']) for r in rows
                    if r['size'] == size and r['workers'] == w and r['code'] == code}
        l, d = rate('liggghts'), rate('draftlab')
        both = [k for k in l if k in d]
        if not both:
            continue
        ratios = [d[k] / l[k] for k in both]
        loads = [float(r['load1']) for r in rows if r['size'] == size and r['workers'] == w]
        print(f"{size:>5} {w:>7} {len(both):>6} {statistics.median(l[k] for k in both):>19.3g} "
              f"{statistics.median(d[k] for k in both):>19.3g} {statistics.median(ratios):>6.2f} "
              f"{min(ratios):>5.2f}-{max(ratios):<6.2f} {min(loads):>4.1f}-{max(loads):<4.1f}")
PY
echo "(load average at the end: $(cut -d' ' -f1-3 /proc/loadavg))"
