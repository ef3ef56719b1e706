#!/usr/bin/env bash
# bf16 against fp32 training (issue 28, item 4): the study's zncc run of the default world
# (half net, 256x128, batch 4), seeds 1 and 2, trained for the same budget in fp32
# (experiments/bf16/fp32.conf) and with --precision bf16 (bf16.conf), each pair side by side
# with one thread each; evaluated with the study's protocols (experiments/study/
# evaluate_runs.sh) and compared seed against seed and image against image (bf16_compare).
# Writes results/bf16/report.md.
#   bash experiments/bf16/run.sh
# Resumable as the study is (experiments/study/train_runs.sh). Nothing else may compute
# meanwhile: the runs take the two cores.
set -euo pipefail
cd "$(dirname "$0")/../.."
[[ -x build/experiments/bf16_compare ]] || { echo "bf16/run.sh: build/experiments/bf16_compare not built; run scripts/build.sh" >&2; exit 1; }
source experiments/bf16/fp32.conf
mkdir -p "$OUT/logs"
train_arm() {  # conf name
  echo "== bf16/run.sh: the $2 runs (logs: $OUT/logs/$2_{a,b}.log)"
  bash experiments/study/train_queues.sh "$1" "$2"
}
start=$(date +%s)
train_arm experiments/bf16/fp32.conf fp32
train_arm experiments/bf16/bf16.conf bf16
echo "== bf16/run.sh: predictions and evaluations"
bash experiments/study/evaluate_runs.sh experiments/bf16/fp32.conf zncc_fp32_s1 zncc_fp32_s2
bash experiments/study/evaluate_runs.sh experiments/bf16/bf16.conf zncc_bf16_s1 zncc_bf16_s2
build/experiments/bf16_compare --fp32_dir "$OUT" --fp32_runs zncc_fp32_s1,zncc_fp32_s2 --bf16_dir "$OUT" \
  --bf16_runs zncc_bf16_s1,zncc_bf16_s2 --out "$OUT/report.md" > /dev/null
echo "== bf16/run.sh: $OUT/report.md in $(( $(date +%s) - start )) s"
