#!/bin/sh
# One calibration at two particle sizes (issue 19): soiltest density, triaxial and cone on the
# preset's spheres and on spheres of SMALL_MM, the calibration carried to them by each scaling rule
# (stress: stiffness ~ d, adhesion ~ d^2, Thakur et al. 2016; bond: surface energy ~ d^2, the
# presets' rule), SEEDS samples each. Prints the mean and standard error of every figure.
#   bench/scenario/particle_scale.sh BUILD_DIR OUT_DIR   # CALIBRATION= FIDELITY=fast SMALL_MM=16 SEEDS="1 2 3"
set -eu
build=${1:-build}; out=${2:-/tmp/particle_scale}; mkdir -p "$out"
d="$build/app/draftlab"
cal=${CALIBRATION:+--calibration $CALIBRATION}
for variant in preset "stress ${SMALL_MM:-16}" "bond ${SMALL_MM:-16}"; do
  set -- $variant
  size=""; [ "$1" = preset ] || size="--particle-diameter-mm $2 --particle-scaling $1"
  for seed in ${SEEDS:-1 2 3}; do
    for test in density triaxial cone; do
      json="$out/$1-$test-seed$seed.json"
      [ -f "$json" ] && continue
      # shellcheck disable=SC2086
      "$d" soiltest "$test" --fidelity "${FIDELITY:-fast}" --lab-size small --seed "$seed" --threads 1 $cal $size --json "$json" > /dev/null
    done
  done
done
python3 - "$out" <<'PY'
import glob, json, math, sys
out = sys.argv[1]
figs = {"density": ["bulk_density_kg_per_m3"], "triaxial": ["cohesion_kPa", "friction_angle_deg"], "cone": ["cone_index_kPa"]}
print("| rule | particle diameter mm | " + " | ".join(f for v in figs.values() for f in v) + " |")
print("|---|---|" + "---|" * sum(len(v) for v in figs.values()))
for rule in ("preset", "stress", "bond"):
    row, diam = [], None
    for test, names in figs.items():
        files = sorted(glob.glob(f"{out}/{rule}-{test}-seed*.json"))
        data = [json.load(open(f)) for f in files]
        diam = 1000 * data[0]["particle_diameter_m"]
        for n in names:
            xs = [x[n] for x in data]
            m = sum(xs) / len(xs); se = math.sqrt(sum((x - m) ** 2 for x in xs) / (len(xs) - 1) / len(xs)) if len(xs) > 1 else float("nan")
            row.append(f"{m:.4g} +- {se:.2g}")
    print(f"| {rule} | {diam:.3g} | " + " | ".join(row) + " |")
PY
