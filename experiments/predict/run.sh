#!/usr/bin/env bash
# Predictions of the demonstration run (experiments/train/run.sh) and of its untrained
# baseline on the synthetic world's test split, in monodepth's formats (disparities.npy,
# disparities_pp.npy, confidences.npy, depths.npy from the KITTI calibration, pictures), into
# results/predict/{run,untrained}/; then, if build/experiments/evaluate_kitti exists, its
# dense-GT evaluation of both.
# Run from the repository root after experiments/train/run.sh.
set -euo pipefail
cd "$(dirname "$0")/../.."

world=${WORLD:-data/synthetic_kitti}
for name in untrained run; do
  out=results/predict/$name
  rm -rf "$out"
  echo "== predict: $name"
  build/experiments/predict --checkpoint "results/train/$name/checkpoints/latest.ckpt" --data_path "$world" \
    --filenames_file "$world/splits/test_files.txt" --kitti_calibration --out "$out"
  if [[ -x build/experiments/evaluate_kitti ]]; then
    echo "== evaluate_kitti --split dense: $name"
    build/experiments/evaluate_kitti --split dense --predicted_disp_path "$out/disparities.npy" \
      --predicted_conf_path "$out/confidences.npy" --gt_path "$world" \
      --filenames_file "$world/splits/test_files.txt" --out "$out/evaluation"
  fi
done
