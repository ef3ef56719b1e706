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
for name in untrained median_depth optimizer $(awk '!/^#/ && NF {print $1}' "$RUNS_FILE"); do
  names+=("$name")
done
with() {  # set: the names whose predictions of that set exist, comma-separated
  local out=()
  for name in "${names[@]}"; do [[ -f $p/$name/$1/disparities.npy ]] && out+=("$name"); done
  (IFS=,; echo "${out[*]}")
}
build/experiments/narrow_foreground --split dense --gt_path "$WORLD_DEFAULT" --filenames_file "$OUT/lists/test_files.txt" \
  --predictions_dir "$p" --runs "$(with test)" --out "$OUT/narrow_foreground/dense" > /dev/null
build/experiments/narrow_foreground --split kitti --gt_path "$WORLD_DEFAULT/kitti2015" \
  --filenames_file "$OUT/lists/kitti2015_files.txt" --predictions_dir "$p" --runs "$(with kitti2015)" \
  --out "$OUT/narrow_foreground/kitti" > /dev/null
echo "narrow foreground: $OUT/narrow_foreground/{dense,kitti}/summary.md"
