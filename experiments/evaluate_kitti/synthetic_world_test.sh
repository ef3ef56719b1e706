#!/usr/bin/env bash
# End-to-end CTest: a tiny synthetic KITTI world (synthesize_kitti, 1242 x 375 so the kitti
# split's focal table applies), GT-derived stand-in predictions with a confidence, and
# evaluate_kitti on all three splits; each must write every file with every key.
#   synthetic_world_test.sh <synthesize_kitti> <evaluate_kitti_gt_predictions> <evaluate_kitti> <dir>
set -euo pipefail
synthesize=$1 predictions=$2 evaluate=$3 dir=$4
world=$dir/world
rm -rf "$dir"
"$synthesize" --out "$world" --drives 2 --frames 2 --test_drives 1 --stereo_frames 2 > "$dir.synthesize.log"
"$predictions" --split dense --gt_path "$world" --out_disp "$dir/raw_disp.npy" --out_conf "$dir/raw_conf.npy"
"$predictions" --split kitti --gt_path "$world/kitti2015" --out_disp "$dir/kitti_disp.npy" --out_conf "$dir/kitti_conf.npy"
check() {  # <out dir> <keys...>
  local out=$1
  shift
  for f in metrics.json per_image.csv sparsification.png sparsification.csv; do
    [[ -s "$out/$f" ]] || { echo "missing $out/$f"; exit 1; }
  done
  for key in abs_rel sq_rel rms log_rms a1 a2 a3 d1_all confidence ause aurg "$@"; do
    grep -q "\"$key\"" "$out/metrics.json" || { echo "no key $key in $out/metrics.json"; cat "$out/metrics.json"; exit 1; }
  done
}
"$evaluate" --split eigen --gt_path "$world" --garg_crop --predicted_disp_path "$dir/raw_disp.npy" \
  --predicted_conf_path "$dir/raw_conf.npy" --out "$dir/eigen"
check "$dir/eigen"
"$evaluate" --split dense --gt_path "$world" --predicted_disp_path "$dir/raw_disp.npy" \
  --predicted_conf_path "$dir/raw_conf.npy" --out "$dir/dense"
check "$dir/dense" d1 auc optimal_auc
"$evaluate" --split kitti --gt_path "$world/kitti2015" --predicted_disp_path "$dir/kitti_disp.npy" \
  --predicted_conf_path "$dir/kitti_conf.npy" --out "$dir/kitti"
check "$dir/kitti" d1 auc optimal_auc
grep -q '"d1_all": null' "$dir/eigen/metrics.json" || { echo "eigen has a d1_all"; exit 1; }
echo "synthetic world: the three splits and the confidence metrics ran"
