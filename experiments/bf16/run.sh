#!/usr/bin/env bash
# bf16 against fp32 training (issue 28, item 4): trains the study's two zncc runs of the
# default world again with --precision bf16 (experiments/bf16/bf16.conf: every other setting
# is the study's), evaluates them with the study's protocols and compares them, seed against
# seed, with the study's fp32 runs zncc_s1 and zncc_s2 (results/study/eval/, which
# experiments/study/study.sh makes). Writes results/bf16/report.md.
#   bash experiments/bf16/run.sh
# Resumable as the study is (experiments/study/train_runs.sh). Nothing else may compute
# meanwhile: the two runs take the two cores.
set -euo pipefail
cd "$(dirname "$0")/../.."
conf=experiments/bf16/bf16.conf
source "$conf"
for run in zncc_s1 zncc_s2; do
  [[ -f results/study/eval/$run/eigen80/per_image.csv ]] ||
    { echo "bf16/run.sh: results/study/eval/$run/ missing: run experiments/study/study.sh experiments/study/full.conf first" >&2; exit 1; }
done
[[ -x build/experiments/bf16_compare ]] || { echo "bf16/run.sh: build/experiments/bf16_compare not built; run scripts/build.sh" >&2; exit 1; }
mkdir -p "$OUT/logs"
echo "== bf16: training (logs: $OUT/logs/queue_{a,b}.log)"
bash experiments/study/train_runs.sh "$conf" > "$OUT/logs/queue_a.log" 2>&1 &
pid_a=$!
sleep 1
bash experiments/study/train_runs.sh "$conf" > "$OUT/logs/queue_b.log" 2>&1 &
pid_b=$!
status=0
wait "$pid_a" || status=$?
wait "$pid_b" || status=$?
[[ $status -eq 0 ]] || { echo "bf16/run.sh: a training queue failed:" >&2; tail -n 5 "$OUT"/logs/queue_*.log >&2; exit 1; }
echo "== bf16: predictions and evaluations"
bash experiments/study/evaluate_runs.sh "$conf" zncc_bf16_s1 zncc_bf16_s2
build/experiments/bf16_compare --fp32_dir results/study --fp32_runs zncc_s1,zncc_s2 --bf16_dir "$OUT" \
  --bf16_runs zncc_bf16_s1,zncc_bf16_s2 --out "$OUT/report.md"
echo "== bf16: done, $OUT/report.md"
