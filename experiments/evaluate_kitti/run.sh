#!/usr/bin/env bash
# Regenerates results/evaluate_kitti/: the three splits and the confidence metrics on a small
# synthetic world (issue 10's generator: 3 drives x 8 frames, the last drive's 8 frames for
# testing) with predictions MADE FROM THE GT WITH NOISE (evaluate_kitti_gt_predictions), not
# by a network, plus a constant prediction; docs/evaluation.md, example 2. The world lives in
# /tmp/evaluate_kitti_world and is deleted afterwards. Run from the repository root after the
# Release build.
set -euo pipefail
cd "$(dirname "$0")/../.."

bin=build/experiments
out=results/evaluate_kitti
world=/tmp/evaluate_kitti_world  # a fixed path, so that the files in results/ do not change between runs
rm -rf "$world"
trap 'rm -rf "$world"' EXIT
"$bin/synthesize_kitti" --out "$world" --drives 3 --frames 8 --test_drives 1 --stereo_frames 8 | tail -1
"$bin/evaluate_kitti_gt_predictions" --split dense --gt_path "$world" \
  --out_disp "$world/noisy_disparities.npy" --out_conf "$world/noisy_confidence.npy"
"$bin/evaluate_kitti_gt_predictions" --split kitti --gt_path "$world/kitti2015" \
  --out_disp "$world/kitti_noisy_disparities.npy" --out_conf "$world/kitti_noisy_confidence.npy"
"$bin/evaluate_kitti_gt_predictions" --split dense --gt_path "$world" --constant_disparity 0.02 \
  --out_disp "$world/constant_disparities.npy" --out_conf "$world/constant_confidence.npy"
rm -rf "$out"
"$bin/evaluate_kitti" --split eigen --garg_crop --gt_path "$world" --predicted_disp_path "$world/noisy_disparities.npy" \
  --predicted_conf_path "$world/noisy_confidence.npy" --out "$out/eigen"
"$bin/evaluate_kitti" --split dense --garg_crop --gt_path "$world" --predicted_disp_path "$world/noisy_disparities.npy" \
  --predicted_conf_path "$world/noisy_confidence.npy" --out "$out/dense"
"$bin/evaluate_kitti" --split kitti --gt_path "$world/kitti2015" --predicted_disp_path "$world/kitti_noisy_disparities.npy" \
  --predicted_conf_path "$world/kitti_noisy_confidence.npy" --out "$out/kitti"
"$bin/evaluate_kitti" --split kitti --d1_rule devkit --gt_path "$world/kitti2015" \
  --predicted_disp_path "$world/kitti_noisy_disparities.npy" --out "$out/kitti_devkit"
"$bin/evaluate_kitti" --split eigen --garg_crop --gt_path "$world" --predicted_disp_path "$world/constant_disparities.npy" \
  --predicted_conf_path "$world/constant_confidence.npy" --out "$out/eigen_constant"
