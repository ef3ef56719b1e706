#!/usr/bin/env bash
# The study of issues 13 and 25, stage by stage, into $OUT of the given .conf:
#   1. the worlds and the training runs of runs.txt (train_runs.sh), two queues side by side
#   2. predictions and evaluations of every run and reference point (evaluate_runs.sh)
#   3. the loss landscape on the world's KITTI 2015 pairs (loss_landscape/kitti2015.sh), and
#      the training losses of uniform disparity fields there (uniform_disparity_loss)
#   4. the confidence figure, the thin-structure scores (narrow_foreground.sh) and the report (report.md)
#   bash experiments/study/study.sh experiments/study/quick.conf     # scripts/reproduce.sh --smoke
#   bash experiments/study/study.sh experiments/study/full.conf      # scripts/reproduce.sh --full
# Resumable: finished runs are skipped, unfinished ones continue from their checkpoint.
set -euo pipefail
cd "$(dirname "$0")/../.."
conf=$1
source "$conf"
mkdir -p "$OUT/logs"
start=$(date +%s)
stage() { echo "== study: $1 (at $(( $(date +%s) - start )) s)"; }

stage "worlds and training runs (logs: $OUT/logs/queue_{a,b}.log)"
bash experiments/study/train_queues.sh "$conf"

stage "predictions and evaluations"
bash experiments/study/evaluate_runs.sh "$conf"

stage "loss landscape on $LANDSCAPE_PAIRS KITTI 2015 pairs"
THREADS=2 bash experiments/loss_landscape/kitti2015.sh "$WORLD_DEFAULT" "$OUT/landscape" "$LANDSCAPE_PAIRS" \
  > "$OUT/logs/landscape.log"

stage "training losses of uniform disparity fields on $LANDSCAPE_PAIRS KITTI 2015 pairs"
build/experiments/uniform_disparity_loss --kitti2015_dir "$WORLD_DEFAULT/kitti2015" --pairs "$LANDSCAPE_PAIRS" \
  --input_width "$INPUT_WIDTH" --input_height "$INPUT_HEIGHT" --threads 2 --out "$OUT/uniform_disparity_loss" \
  > "$OUT/logs/uniform_disparity_loss.log"

stage "confidence figure, thin structures and report"
build/experiments/confidence_figure --data_path "$WORLD_DEFAULT" --filenames_file "$OUT/lists/test_files.txt" \
  --run_a "$OUT/predictions/zncc_s1/test" --run_b "$OUT/predictions/ssim_l1_s1/test" \
  --out "$OUT/confidence_figure.png" > /dev/null
bash experiments/study/thin_structures.sh "$conf"
bash experiments/study/narrow_foreground.sh "$conf"
reading=()
[[ -n ${READING:-} && -f ${READING:-} ]] && reading=(--reading "$READING")
build/experiments/study_report --study_dir "$OUT" --runs_file "${RUNS_FILE:-experiments/study/runs.txt}" \
  --aloe_stats results/loss_landscape/stats.json --conf "$conf" --batch "$BATCH" "${reading[@]}"
stage "done: $OUT/report.md"
