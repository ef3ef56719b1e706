#!/usr/bin/env bash
# The paper working, end to end, in one command (issue 26; scripts/reproduce.sh runs it):
#   1. the loss landscape of Middlebury Aloe (L1 against the paper's multi-scale ZNCC)
#   2. the per-image Ceres solve of Eq. 2 on Aloe, against OpenCV's SGBM, BM, SGBM + WLS
#   3. the synthetic KITTI world (data/synthetic_kitti, generated when absent)
#   4. one training of the half net with the paper's loss (zncc), STEPS steps at 256x128,
#      batch 4, and the untrained net beside it
#   5. prediction and evaluation of both: Eigen-style (velodyne GT, Garg crop, 80 m), KITTI
#      2015 D1-all, the confidence (sparsification AUSE / AURG of ConfidenceNet and of
#      1 - L_PM)
#   6. the confidence figure (input, GT, trained and untrained depth, L_PM, confidence)
#   7. results/quick/summary.md: every number above with its file, and the pictures
#   bash experiments/quick/run.sh          (STEPS=3000 THREADS=2 WORLD=data/synthetic_kitti)
# Resumable: a finished stage is skipped, the training continues from its checkpoint.
# Run from the repository root after the Release build.
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${OUT:-results/quick}
world=${WORLD:-data/synthetic_kitti}
steps=${STEPS:-3000}
threads=${THREADS:-2}
bin=build/experiments
mkdir -p "$out"
timings=$out/timings.tsv
[[ -f $timings ]] || printf 'stage\tseconds\n' > "$timings"
stage() {  # name command...: runs the stage unless its marker exists, and times it
  local name=$1
  shift
  if [[ -f $out/.done_$name ]]; then echo "== $name: done, skipped"; return; fi
  echo "== $name"
  local start=$(date +%s)
  "$@"
  printf '%s\t%s\n' "$name" "$(( $(date +%s) - start ))" >> "$timings"
  touch "$out/.done_$name"
}

aloe=(--left data/middlebury/aloe/aloeL.jpg --right data/middlebury/aloe/aloeR.jpg
      --gt data/middlebury/aloe/aloeGT.png --gt_scale 1 --scale 0.5)
landscape() { rm -rf "$out/landscape"; "$bin/loss_landscape" --stats --pixels 2000 --seed 1 "${aloe[@]}" --out "$out/landscape" > /dev/null; }
solve() { rm -rf "$out/optimize_disparity"; "$bin/optimize_disparity" --threads "$threads" --out "$out/optimize_disparity" > /dev/null; }
source experiments/synthesize_kitti/make_world.sh
train_args=(--data_path "$world" --filenames_file "$world/splits/train_files.txt"
            --val_filenames_file "$world/splits/val_files.txt" --net half --input_width 256 --input_height 128
            --batch_size 4 --seed 1 --loss zncc --threads "$threads")
train() {
  local resume=()
  [[ -f $out/train/checkpoints/latest.ckpt ]] && resume=(--resume)
  "$bin/train" "${train_args[@]}" --max_steps "$steps" --save_every_steps 250 --val_every_steps 500 \
    --log_every_steps 100 "${resume[@]}" --out "$out/train"
  rm -rf "$out/untrained"
  "$bin/train" "${train_args[@]}" --max_steps 0 --out "$out/untrained" > /dev/null
}
lists() {  # every 4th test frame (as the study), and the KITTI 2015 frames among them
  mkdir -p "$out/lists"
  awk '(NR - 1) % 4 == 0' "$world/splits/test_files.txt" > "$out/lists/test_files.txt"
  awk 'NR == FNR { want[$1] = 1; next } ($2 in want) { id = $1; sub(/\.png$/, "", id);
       print "training/image_2/" id ".png training/image_3/" id ".png" }' \
      <(cut -d' ' -f1 "$out/lists/test_files.txt") "$world/kitti2015/frames.txt" > "$out/lists/kitti2015_files.txt"
}
evaluate() {
  lists
  for run in train untrained; do
    local p=$out/predictions/$run e=$out/eval/$run
    rm -rf "$p" "$e"
    "$bin/predict" --checkpoint "$out/$run/checkpoints/latest.ckpt" --data_path "$world" \
      --filenames_file "$out/lists/test_files.txt" --pictures=false --threads "$threads" --out "$p/test" > /dev/null
    "$bin/predict" --checkpoint "$out/$run/checkpoints/latest.ckpt" --data_path "$world/kitti2015" \
      --filenames_file "$out/lists/kitti2015_files.txt" --pictures=false --pm_confidence=false --threads "$threads" \
      --out "$p/kitti2015" > /dev/null
    local test=(--filenames_file "$out/lists/test_files.txt" --gt_path "$world" --predicted_disp_path "$p/test/disparities.npy")
    "$bin/evaluate_kitti" --split eigen "${test[@]}" --garg_crop --max_depth 80 --out "$e/eigen80" > /dev/null
    "$bin/evaluate_kitti" --split kitti --gt_path "$world/kitti2015" --filenames_file "$out/lists/kitti2015_files.txt" \
      --d1_rule monodepth --predicted_disp_path "$p/kitti2015/disparities.npy" --out "$e/kitti" > /dev/null
    "$bin/evaluate_kitti" --split dense "${test[@]}" --max_depth 80 --predicted_conf_path "$p/test/confidences.npy" \
      --out "$e/conf_net" > /dev/null
    "$bin/evaluate_kitti" --split dense "${test[@]}" --max_depth 80 --predicted_conf_path "$p/test/pm_confidences.npy" \
      --out "$e/conf_pm" > /dev/null
  done
}
figure() {
  "$bin/confidence_figure" --data_path "$world" --filenames_file "$out/lists/test_files.txt" \
    --run_a "$out/predictions/train/test" --run_b "$out/predictions/untrained/test" \
    --label_a "zncc, $steps steps" --label_b "untrained" --out "$out/confidence_figure.png" > /dev/null
}

start=$(date +%s)
stage landscape landscape
stage solve solve
stage world make_world "$world" "$threads"
stage train train
stage evaluate evaluate
stage figure figure
"$bin/quick_summary" --dir "$out" --steps "$steps" --world "$world"
# Keep the numbers and pictures, not the checkpoints and prediction stacks (.gitignore).
echo "quick: done in $(( $(date +%s) - start )) s: $out/summary.md"
