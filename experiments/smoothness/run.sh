#!/usr/bin/env bash
# Does the smoothness term erase the thin structures? The study's nets resolve none of the
# poles, trunks and far cars (results/study/narrow_foreground/), where the per-image
# optimiser of the same loss resolves about half. This trains the bf16 experiment's fp32
# runs (zncc, seeds 1 and 2, 2,500 steps) again with w_d = 0.01 instead of 0.1
# (wd001.conf), two side by side, evaluates them with the study's protocols, scores their
# thin structures beside the w_d = 0.1 runs (narrow_foreground), and compares the two arms
# seed against seed and image against image (bf16_compare with this experiment's labels).
# Writes results/smoothness/report.md and results/smoothness/narrow_foreground/.
#   bash experiments/smoothness/run.sh
# Needs results/bf16's fp32 runs evaluated (experiments/bf16/run.sh). Resumable as the study
# is. Nothing else may compute meanwhile: the runs take the two cores.
set -euo pipefail
cd "$(dirname "$0")/../.."
conf=experiments/smoothness/wd001.conf
source "$conf"
base=results/bf16
for run in zncc_fp32_s1 zncc_fp32_s2; do
  [[ -f $base/predictions/$run/test/disparities.npy && -f $base/eval/$run/eigen80/per_image.csv ]] ||
    { echo "smoothness/run.sh: $base has no evaluated $run; run experiments/bf16/run.sh first" >&2; exit 1; }
done
start=$(date +%s)
echo "== smoothness/run.sh: the w_d = 0.01 runs (logs: $OUT/logs/wd001_{a,b}.log)"
bash experiments/study/train_queues.sh "$conf" wd001
echo "== smoothness/run.sh: predictions and evaluations"
bash experiments/study/evaluate_runs.sh "$conf" zncc_wd001_s1 zncc_wd001_s2
for split in dense kitti; do
  if [[ $split == dense ]]; then gt=$WORLD_DEFAULT list=test_files.txt; else gt=$WORLD_DEFAULT/kitti2015 list=kitti2015_files.txt; fi
  build/experiments/narrow_foreground --split "$split" --gt_path "$gt" --filenames_file "$OUT/lists/$list" \
    --predictions_dir "$OUT/predictions" \
    --runs "w_d 0.1 s1=$base/predictions/zncc_fp32_s1,w_d 0.1 s2=$base/predictions/zncc_fp32_s2,w_d 0.01 s1=$OUT/predictions/zncc_wd001_s1,w_d 0.01 s2=$OUT/predictions/zncc_wd001_s2" \
    --out "$OUT/narrow_foreground/$split" > /dev/null
done
build/experiments/bf16_compare --fp32_dir "$base" --fp32_runs zncc_fp32_s1,zncc_fp32_s2 --bf16_dir "$OUT" \
  --bf16_runs zncc_wd001_s1,zncc_wd001_s2 --fp32_label "w_d=0.1" --bf16_label "w_d=0.01" \
  --title "Smoothness weight w_d = 0.01 against the paper's 0.1" --made_by experiments/smoothness/run.sh \
  --about "The w_d = 0.01 runs are the w_d = 0.1 runs' settings (\`experiments/bf16/fp32.conf\`) with \`--w_d 0.01\` (\`experiments/smoothness/wd001.conf\`); thin structures: [narrow_foreground](narrow_foreground/dense/summary.md)" \
  --out "$OUT/report.md" > /dev/null
echo "== smoothness/run.sh: $OUT/report.md in $(( $(date +%s) - start )) s"
