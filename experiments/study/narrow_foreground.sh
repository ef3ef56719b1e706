#!/usr/bin/env bash
# Do the nets resolve the thin structures (poles, trunks, far cars)? narrow_foreground on
# every run of the .conf's RUNS_FILE and on the reference points that have predictions
# (untrained, median_depth; the stereo optimiser on KITTI 2015), into
# $OUT/narrow_foreground/{dense,kitti}/ (summary.md, summary.csv, per_image.csv).
#   bash experiments/study/narrow_foreground.sh CONF
# Needs stage 2's predictions (evaluate_runs.sh); runs in about a second. Every run is scored
# against the default world's GT: the camera world has the same geometry and GT files.
set -euo pipefail
cd "$(dirname "$0")/../.."
source "$1"
p=$OUT/predictions
names=()
for name in untrained median_depth optimizer optimizer_256px optimizer_512px optimizer_256px_local $(awk '!/^#/ && NF {print $1}' "$RUNS_FILE"); do
  names+=("$name")
done
with() {  # set: the names whose predictions of that set exist, comma-separated
  local out=()
  for name in "${names[@]}"; do [[ -f $p/$name/$1/disparities.npy ]] && out+=("$name"); done
  (IFS=,; echo "${out[*]}")
}
score() {  # split gt list set
  local out=$OUT/narrow_foreground/$1 runs
  runs=$(with "$4")
  # A fresh clone has the predictions of seed 1 only (What is committed, docs/study.md): keep
  # a summary that scored runs whose predictions are gone rather than shrink it.
  if [[ -f $out/summary.csv ]]; then
    local lost
    lost=$(tail -n +2 "$out/summary.csv" | cut -d, -f1 | grep -vxF -f <(tr , '\n' <<< "$runs") || true)
    if [[ -n $lost ]]; then
      echo "narrow foreground: kept $out (no predictions now of: $(paste -sd' ' <<< "$lost"))"
      return
    fi
  fi
  build/experiments/narrow_foreground --split "$1" --gt_path "$2" --filenames_file "$OUT/lists/$3" \
    --predictions_dir "$p" --runs "$runs" --out "$out" > /dev/null
  echo "narrow foreground: $out/summary.md"
}
score dense "$WORLD_DEFAULT" test_files.txt test
score kitti "$WORLD_DEFAULT/kitti2015" kitti2015_files.txt kitti2015
