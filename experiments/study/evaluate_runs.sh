#!/usr/bin/env bash
# Study stage 2: predictions and evaluations of every run of stage 1 and of the reference
# points, into $OUT/predictions/<name>/ (the committed .npy files) and $OUT/eval/<name>/.
#   bash experiments/study/evaluate_runs.sh experiments/study/full.conf [NAME...]
# With NAMEs only those runs (and 'references': the constant and the optimiser) are done.
# Test frames: every TEST_STRIDE-th line of the world's test list, and OPTIMIZER_PAIRS KITTI
# 2015 frames of the same drive frames (evenly spaced; the per-image optimiser runs on these
# too), so that the committed predictions stay small. Each evaluation is
# build/experiments/evaluate_kitti with the protocol named in its folder:
#   eigen80, eigen50   velodyne GT (evaluate_kitti.py's eigen split), Garg crop, cap 80 / 50 m
#   dense              the world's dense GT, cap 80 m, no crop
#   kitti              KITTI 2015 disp_noc_0, D1-all with --d1_rule monodepth
#   conf_{net,pm,random}  dense protocol with a confidence: ConfidenceNet, 1 - L_PM, random
# Committed (.gitignore): every evaluation (eval/<run>/<protocol>/metrics.json, per_image.csv),
# and the predictions of seed 1 of each loss on the default world (test/ and kitti2015/
# disparities.npy; zncc_s1's confidence stacks too); the other runs' predictions stay local,
# and their per-image evaluations are what the report's comparisons read.
# A run's evaluation ends with eval/<run>/evaluated, a copy of its done marker: a run evaluated
# at its budget is skipped (REEVALUATE=1 redoes those that still have a checkpoint), so a
# finished and evaluated run needs its checkpoint no more, and a fresh clone keeps it.
# train_runs.sh evaluates each run as it finishes; two may do so at once (the lists and the
# random confidence are written under a lock, and renamed into place).
set -euo pipefail
cd "$(dirname "$0")/../.."
conf=$1; shift
source "$conf"
only=("$@")
source experiments/study/run_markers.sh
wanted() { [[ ${#only[@]} -eq 0 || " ${only[*]} " == *" $1 "* ]]; }
bin=build/experiments
lists=$OUT/lists
mkdir -p "$lists" "$OUT/predictions"

# The test frames; kitti2015/frames.txt maps each KITTI 2015 id to its drive frame.
write_lists() {
  local tmp
  tmp=$(mktemp -d "$lists/.tmp.XXXXXX")
  awk -v s="$TEST_STRIDE" '(NR - 1) % s == 0' "$WORLD_DEFAULT/splits/test_files.txt" > "$tmp/test_files.txt"
  awk 'NR == FNR { want[$1] = 1; next } ($2 in want) { id = $1; sub(/\.png$/, "", id);
       print "training/image_2/" id ".png training/image_3/" id ".png" }' \
      <(cut -d' ' -f1 "$tmp/test_files.txt") "$WORLD_DEFAULT/kitti2015/frames.txt" > "$tmp/kitti2015_all.txt"
  local n_kitti
  n_kitti=$(wc -l < "$tmp/kitti2015_all.txt")
  [[ $n_kitti -gt 0 ]] || { echo "evaluate_runs: no KITTI 2015 frame among the test frames" >&2; rm -rf "$tmp"; exit 1; }
  awk -v n="$n_kitti" -v k="$OPTIMIZER_PAIRS" 'BEGIN { for (i = 0; i < k; ++i) pick[int(i * n / k) + 1] = 1 }
       (FNR in pick)' "$tmp/kitti2015_all.txt" > "$tmp/kitti2015_files.txt"
  mv "$tmp/test_files.txt" "$lists/test_files.txt"
  mv "$tmp/kitti2015_files.txt" "$lists/kitti2015_files.txt"
  rm -rf "$tmp"
}
exec {lists_lock}> "$OUT/predictions/lists.lock"
flock "$lists_lock"
write_lists
flock -u "$lists_lock"
echo "== $(wc -l < "$lists/test_files.txt") test frames, $(wc -l < "$lists/kitti2015_files.txt") KITTI 2015 frames"

world_of() { case $1 in *_camera_*) echo "$WORLD_CAMERA" ;; *) echo "$WORLD_DEFAULT" ;; esac; }

predict_run() {  # name checkpoint world
  local p=$OUT/predictions/$1
  rm -rf "$p"
  "$bin/predict" --checkpoint "$2" --data_path "$3" --filenames_file "$lists/test_files.txt" --pictures=false \
    --out "$p/test" > /dev/null
  "$bin/predict" --checkpoint "$2" --data_path "$3/kitti2015" --filenames_file "$lists/kitti2015_files.txt" \
    --pictures=false --pm_confidence=false --out "$p/kitti2015" > /dev/null
  # The raw network outputs are what the evaluation reads.
  rm -f "$p"/*/disparities_pp.npy "$p"/*/depths.npy "$p/kitti2015/confidences.npy"
}

evaluate() {  # name world test_disp kitti_disp
  local e=$OUT/eval/$1 w=$2
  local common=(--filenames_file "$lists/test_files.txt" --gt_path "$w")
  "$bin/evaluate_kitti" --split eigen "${common[@]}" --garg_crop --max_depth 80 --predicted_disp_path "$3" \
    --out "$e/eigen80" > /dev/null
  "$bin/evaluate_kitti" --split eigen "${common[@]}" --garg_crop --max_depth 50 --predicted_disp_path "$3" \
    --out "$e/eigen50" > /dev/null
  "$bin/evaluate_kitti" --split dense "${common[@]}" --max_depth 80 --predicted_disp_path "$3" --out "$e/dense" > /dev/null
  "$bin/evaluate_kitti" --split kitti --gt_path "$w/kitti2015" --filenames_file "$lists/kitti2015_files.txt" \
    --d1_rule monodepth --predicted_disp_path "$4" --out "$e/kitti" > /dev/null
}

evaluate_confidence() {  # name world disp kind conf
  "$bin/evaluate_kitti" --split dense --filenames_file "$lists/test_files.txt" --gt_path "$2" --max_depth 80 \
    --predicted_disp_path "$3" --predicted_conf_path "$5" --out "$OUT/eval/$1/conf_$4" > /dev/null
}

names=(untrained)
while read -r name _; do [[ -z $name || $name == \#* ]] || names+=("$name"); done < "${RUNS_FILE:-experiments/study/runs.txt}"

random_confidences() {  # like: a ConfidenceNet stack of the test frames, for the shape
  local r=$OUT/predictions/random
  exec {random_lock}> "$OUT/predictions/random.lock"
  flock "$random_lock"
  if [[ ! -f $r/confidences.npy ]]; then
    mkdir -p "$r"
    "$bin/study_references" --mode random --like "$1" --seed 1 --out "$r/.confidences.npy" > /dev/null
    mv "$r/.confidences.npy" "$r/confidences.npy"
  fi
  flock -u "$random_lock"
}

for name in "${names[@]}"; do
  wanted "$name" || continue
  run=$OUT/runs/$name
  if evaluated "$OUT" "$name" && [[ -z ${REEVALUATE:-} || ! -f $run/checkpoints/latest.ckpt ]]; then
    echo "== $name: evaluated at its budget ($(cat "$run/done")), skipped"; continue
  fi
  if [[ ! -f $run/done || ! -f $run/checkpoints/latest.ckpt ]]; then
    echo "== $name: not trained (no $run/done or no checkpoint), skipped"; continue
  fi
  w=$(world_of "$name") p=$OUT/predictions/$name
  echo "== $name: predict, evaluate"
  rm -rf "$OUT/eval/$name"
  predict_run "$name" "$run/checkpoints/latest.ckpt" "$w"
  evaluate "$name" "$w" "$p/test/disparities.npy" "$p/kitti2015/disparities.npy"
  evaluate_confidence "$name" "$w" "$p/test/disparities.npy" net "$p/test/confidences.npy"
  evaluate_confidence "$name" "$w" "$p/test/disparities.npy" pm "$p/test/pm_confidences.npy"
  random_confidences "$p/test/confidences.npy"
  evaluate_confidence "$name" "$w" "$p/test/disparities.npy" random "$OUT/predictions/random/confidences.npy"
  cp "$run/done" "$OUT/eval/$name/evaluated"
done

wanted references || { echo "== evaluations in $OUT/eval"; exit 0; }

# The constant prediction at the training set's median GT depth (default world).
p=$OUT/predictions/median_depth
if [[ -f $OUT/predictions/untrained/test/disparities.npy ]]; then
  echo "== median_depth: the constant reference"
  mkdir -p "$p/test" "$p/kitti2015"
  for set in test kitti2015; do
    "$bin/study_references" --mode median_depth --data_path "$WORLD_DEFAULT" \
      --filenames_file "$WORLD_DEFAULT/splits/train_files.txt" \
      --like "$OUT/predictions/untrained/$set/disparities.npy" --out "$p/$set/disparities.npy"
  done
  evaluate median_depth "$WORLD_DEFAULT" "$p/test/disparities.npy" "$p/kitti2015/disparities.npy"
fi

# The per-image Ceres optimiser of Eq. 2 on the KITTI 2015 frames (a stereo method: an
# upper reference), at image scale 0.5, then as width fractions.
source experiments/study/optimizer_stack.sh
optimizer_stack optimizer 0.5
"$bin/evaluate_kitti" --split kitti --gt_path "$WORLD_DEFAULT/kitti2015" --filenames_file "$lists/kitti2015_files.txt" \
  --d1_rule monodepth --predicted_disp_path "$OUT/predictions/optimizer/kitti2015/disparities.npy" \
  --out "$OUT/eval/optimizer/kitti" > /dev/null
echo "== evaluations in $OUT/eval"
