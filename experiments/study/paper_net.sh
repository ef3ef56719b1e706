#!/usr/bin/env bash
# Issue 25, item 5: train the paper's net for the study's two main losses and report it like
# the study, into $OUT of paper_net.conf (results/study_paper_net/):
#   1. the runs of paper_net_runs.txt, two side by side (train_queues.sh), and the untrained net
#   2. predictions and evaluations on the study's test frames (evaluate_runs.sh)
#   3. report.md (study_report; a validation row per epoch is a row of the ranking table)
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

stage "report"
reading=()
[[ -n ${READING:-} && -f ${READING:-} ]] && reading=(--reading "$READING")
build/experiments/study_report --study_dir "$OUT" --runs_file "$RUNS_FILE" \
  --aloe_stats results/loss_landscape/stats.json --conf "$conf" --batch "$BATCH" --budget_every "$VAL_EVERY" \
  "${reading[@]}"
stage "done: $OUT/report.md"
