#!/usr/bin/env bash
# The DEM prediction of the thesis's field data (issue 7): calibrate the `fast` DEM on the angle of
# repose alone (34 deg, thesis Table 5.1), predict every treatment of Appendix B with it and score
# the prediction against the measured specific draft, beside the same score of the thesis's EDEM
# column (predicted_kN_per_cm of the same file).
#
#   bench/scenario/appendix_b.sh [BUILD_DIR]          # default build/; THREADS=1, FIDELITY=fast
#   CALIBRATE_ARGS="--max-runs 20 --write-best" bench/scenario/appendix_b.sh    # extra calibrate options
#   CALIBRATION=bench/scenario/results/appendix_b_calibration.txt bench/scenario/appendix_b.sh  # reuse one
#   LAUNCH="mpirun -np 4" bench/scenario/appendix_b.sh    # predict's treatments shared among 4 ranks (MPI build)
#
# Writes, in bench/scenario/results, files named appendix_b_FIDELITY_DATE_COMMIT_rRANKS_tTHREADS (a rerun
# writes new files, never over the indexed ones): .csv (model,n,rmse,mae,bias,r_squared,r,note;
# kN/cm, per run, bias = predicted - measured), _dem_predictions.csv (the predict output),
# _calibration.txt and, when it calibrated, _calibrate.log. The calibration and the DEM cache live in
# WORK (default /tmp/draftlab-appendix-b), so an interrupted run resumes; delete it to start again.
# When the calibration finds no parameter set, the row for the DEM says so (no number is made up)
# and the script exits 1; treatments that give no steady draft are left out of the score, the row
# says how many runs, and the script exits 1 too.
source "$(dirname "$0")/common.sh"  # exe, launch, fidelity, results (at the repository root)
threads=${THREADS:-1}
work=${WORK:-/tmp/draftlab-appendix-b}
data=data/thesis/thesis_appendix_b_specific_draft.csv
mkdir -p "$work"
ranks=$(grep -o -- '-np [0-9]*' <<< "${LAUNCH:-}" | awk '{ print $2 }' || true)
name=$results/appendix_b_${fidelity}_$(date -u +%F)_$(git rev-parse --short HEAD)_r${ranks:-1}_t$threads
summary=$name.csv
calibration=${CALIBRATION:-$work/calibration-$fidelity.txt}

# The thesis's EDEM column, scored with the definitions of `predict --score-against`
# (models::summarise_errors): RMSE, MAE, bias = mean(predicted - measured), R^2 = 1 - SS_res/SS_tot
# about the measured mean, r = Pearson.
edem=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i; next }
  { m[++n] = $col["measured_kN_per_cm"]; p[n] = $col["predicted_kN_per_cm"]; sm += m[n]; sp += p[n] }
  END { sm /= n; sp /= n
    for (i = 1; i <= n; ++i) { e = p[i] - m[i]; res += e * e; ae += (e < 0 ? -e : e); b += e
      tot += (m[i] - sm)^2; pp += (p[i] - sp)^2; cr += (m[i] - sm) * (p[i] - sp) }
    printf "thesis EDEM (predicted_kN_per_cm),%d,%.4f,%.4f,%.4f,%.4f,%.4f,", n, sqrt(res / n), ae / n, b / n,
      1 - res / tot, cr / sqrt(tot * pp) }' "$data")

write_summary() {  # $1: the DEM row
  {
    echo "model,n,rmse_kN_per_cm,mae_kN_per_cm,bias_kN_per_cm,r_squared,r,note"
    echo "$1"
    echo "$edem"
  } > "$summary"
  cat "$summary"
}

if [ ! -f "$calibration" ]; then
  echo "calibrating ($fidelity) on the angle of repose, target 34 deg" >&2
  # shellcheck disable=SC2086  # CALIBRATE_ARGS is a list of options
  if ! nice -n 10 "$exe" calibrate repose --target 34 --fidelity "$fidelity" --threads "$threads" \
      ${CALIBRATE_ARGS:-} --out "$calibration" 2>&1 | tee "$name"_calibrate.log; then
    reason=$(grep -m1 'calibrate:' "$name"_calibrate.log | tr ',' ';' || echo "calibrate failed")
    write_summary "dem ($fidelity; repose target 34 deg),,,,,,,not available: $reason"
    exit 1
  fi
fi
cp "$calibration" "$name"_calibration.txt
# The angle the calibration reached (with --write-best it may miss the 34 deg target; the row says so).
reached=$(awk -F' *= *' '$1 == "measured_angle_deg" { printf "%.2f deg", $2 }' "$calibration")
label="dem ($fidelity; repose target 34 deg, reached $reached)"

score=$work/score-$fidelity.txt
status=0
nice -n 10 "${launch[@]}" "$exe" predict --model dem --fidelity "$fidelity" --calibration "$calibration" \
    --cache "$work/cache" --threads "$threads" --treatments "$data" \
    --out "$name"_dem_predictions.csv --score-against measured_kN_per_cm > "$score" 2> "$work/predict.log" ||
  status=$?
# Treatments that did not steady have no prediction: the rest is scored and the row says how many runs.
note=""
if [ "$status" != 0 ]; then
  cp "$work/predict.log" "$name"_predict.log
  if ! grep -q '^model=.* n=[1-9]' "$score"; then
    reason=$(grep -m1 -i 'error\|steady' "$work/predict.log" | tr ',' ';' || echo "predict failed")
    write_summary "$label,,,,,,,not available: $reason"
    exit 1
  fi
  note="$(grep -o 'not_ready_runs=[0-9]*' "$score") (not steady; ${name##*/}_predict.log)"
fi
cat "$score" >&2
# model=dem n=96 rmse_kN_per_cm=... mae_kN_per_cm=... bias_kN_per_cm=... r_squared=... r=...
dem=$(grep -m1 '^model=' "$score" | awk '{ for (i = 1; i <= NF; ++i) { split($i, kv, "="); v[kv[1]] = kv[2] }
  printf "%s,%s,%s,%s,%s,%s,%s,%s", label, v["n"], v["rmse_kN_per_cm"], v["mae_kN_per_cm"],
    v["bias_kN_per_cm"], v["r_squared"], v["r"], note }' label="$label" note="$note")
write_summary "$dem"
exit "$status"
