#!/usr/bin/env bash
# Demonstration run of build/experiments/train on the synthetic world (issue 10's default,
# data/synthetic_kitti, generated when absent): the half-width net at 256x128, 300 steps of
# batch 4 with validation every 100 steps, into results/train/run/; and the untrained
# baseline (--max_steps 0, same seed) into results/train/untrained/. A few minutes on the
# 2-core machine. Then build/experiments/predict (experiments/predict/run.sh) evaluates both
# on the test split.
# Run from the repository root after the Release build (scripts/reproduce.sh does both).
set -euo pipefail
cd "$(dirname "$0")/../.."

world=${WORLD:-data/synthetic_kitti}
out=results/train
if [[ ! -f "$world/splits/train_files.txt" ]]; then
  echo "== generating the synthetic world in $world"
  build/experiments/synthesize_kitti --out "$world"
fi
rm -rf "$out"
mkdir -p "$out"
common=(--data_path "$world" --filenames_file "$world/splits/train_files.txt"
        --val_filenames_file "$world/splits/val_files.txt" --net half --input_width 256 --input_height 128
        --batch_size 4 --seed 1 --threads 2)
echo "== untrained baseline (--max_steps 0)"
build/experiments/train "${common[@]}" --max_steps 0 --out "$out/untrained"
echo "== 300 steps"
build/experiments/train "${common[@]}" --max_steps 300 --log_every_steps 25 --val_every_steps 100 \
  --save_every_steps 100 --out "$out/run"
