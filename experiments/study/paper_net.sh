#!/usr/bin/env bash
# Issue 25, item 5: train the paper's net for the study's two main losses and report it like
# the study, into $OUT of paper_net.conf (results/study_paper_net/):
#   1. the runs of paper_net_runs.txt, two side by side (train_queues.sh), and the untrained net
#   2. predictions and evaluations on the study's test frames (evaluate_runs.sh)
#   3. the confidence figure (zncc_paper against l1_paper) and report.md (study_report; a
#      validation row per epoch is a row of the ranking table)
#   bash experiments/study/paper_net.sh [experiments/study/paper_net.conf]
# Resumable like the study: rerun after an interruption. Nothing else may compute meanwhile.
set -euo pipefail
cd "$(dirname "$0")/../.."
conf=${1:-experiments/study/paper_net.conf}
source "$conf"
start=$(date +%s)
stage() { echo "== paper net: $1 (at $(( $(date +%s) - start )) s)"; }

stage "training runs (logs: $OUT/logs/queue_{a,b}.log)"
bash experiments/study/train_queues.sh "$conf"

stage "predictions and evaluations"
names=(untrained)
while read -r name _; do [[ -z $name || $name == \#* ]] || names+=("$name"); done < "$RUNS_FILE"
bash experiments/study/evaluate_runs.sh "$conf" "${names[@]}"

stage "confidence figure, thin structures and report"
# At the net's own 512 px per tile: a lamp pole is about 7 px wide there.
build/experiments/confidence_figure --data_path "$WORLD_DEFAULT" --filenames_file "$OUT/lists/test_files.txt" \
  --run_a "$OUT/predictions/zncc_paper/test" --run_b "$OUT/predictions/l1_paper/test" --label_b l1 \
  --tile_width "$INPUT_WIDTH" --out "$OUT/confidence_figure.png" > /dev/null
bash experiments/study/thin_structures.sh "$conf"
bash experiments/study/narrow_foreground.sh "$conf"
reading=()
[[ -n ${READING:-} && -f ${READING:-} ]] && reading=(--reading "$READING")
build/experiments/study_report --study_dir "$OUT" --runs_file "$RUNS_FILE" \
  --aloe_stats results/loss_landscape/stats.json --conf "$conf" --batch "$BATCH" --budget_every "$VAL_EVERY" \
  --title "The paper's net at 512x256: ZNCC against L1, and the confidence" --made_by experiments/study/paper_net.sh \
  "${reading[@]}"
stage "done: $OUT/report.md"
