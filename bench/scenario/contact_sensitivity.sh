#!/usr/bin/env bash
# Draft against each contact parameter of the Appendix C box (and surface energy past it), one at a
# time from thesis Table 5.10, on the `fast` bed as the preset makes it but 0.8 m long (3 km/h,
# rake 45, 25 and 40 cm): which of them sets the draft, which the angle of repose is calibrated on.
#
#   bench/scenario/contact_sensitivity.sh [BUILD_DIR]
#
# Writes bench/scenario/results/contact_sensitivity.csv and contact_sensitivity_series.csv; resumes
# as convergence.sh does. The Table 5.10 point itself is convergence_shot_in.sh's L0.8 row. The
# pass-/bed- rows change a parameter for the tine's pass only, or for the bed only; the r10-/r8-
# rows ask the restitution question at finer particles (their Table 5.10 points are
# convergence_shot_in.sh's L0.8-r10 and L0.8-r8 rows, the same beds).
set -euo pipefail
cd "$(dirname "$0")/../.."
results=bench/scenario/results
# label radius_mm length_m width_m rake_deg depths_cm [KEY=VALUE...]
GRID="
gamma10     12.5 0.8 0.2 45 25,40 fill_rate_per_s=8000 surface_energy_J_per_m2=10
gamma20     12.5 0.8 0.2 45 25,40 fill_rate_per_s=8000 surface_energy_J_per_m2=20
mus0.6      12.5 0.8 0.2 45 25,40 fill_rate_per_s=8000 static_friction=0.6
mur0.12     12.5 0.8 0.2 45 25,40 fill_rate_per_s=8000 rolling_friction=0.12
e0.4        12.5 0.8 0.2 45 25,40 fill_rate_per_s=8000 restitution=0.4
gamma40     12.5 0.8 0.2 45 25,40 fill_rate_per_s=8000 surface_energy_J_per_m2=40
mus0.2      12.5 0.8 0.2 45 25,40 fill_rate_per_s=8000 static_friction=0.2
e0.1        12.5 0.8 0.2 45 25,40 fill_rate_per_s=8000 restitution=0.1
e0.3        12.5 0.8 0.2 45 25,40 fill_rate_per_s=8000 restitution=0.3
e0.4-rep1   12.5 0.8 0.2 45 25,40 fill_rate_per_s=8000 restitution=0.4 settle_s=0.52
pass-e0.4   12.5 0.8 0.2 45 25,40 fill_rate_per_s=8000 pass_restitution=0.4
bed-e0.4    12.5 0.8 0.2 45 25,40 fill_rate_per_s=8000 restitution=0.4 pass_restitution=0.2
pass-dashpot-overlap 12.5 0.8 0.2 45 25,40 fill_rate_per_s=8000 pass_jkr_dashpot=overlap
r10-pass-e0.4 10 0.8 0.2 45 25,40 fill_rate_per_s=15625 pass_restitution=0.4
r8-pass-e0.4  8  0.8 0.2 45 25,40 fill_rate_per_s=30518 pass_restitution=0.4
" OUT=$results/contact_sensitivity.csv SERIES=$results/contact_sensitivity_series.csv \
  exec bench/scenario/convergence.sh "$@"
