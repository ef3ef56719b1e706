#!/usr/bin/env bash
# Where are the thin structures lost? Two diagnostics beside narrow_foreground.sh, whose
# scores show that no net resolves the poles, trunks and far cars while the per-image
# optimiser of Eq. 2 at 621 px resolves about half:
#   1. the same optimiser (optimize_disparity) at the nets' input widths, 256 and 512 px, on
#      the .conf's KITTI 2015 frames: $OUT/optimizer_<W>px/<id>/ (its text files and
#      disp_ceres.png), stacked as $OUT/predictions/optimizer_<W>px/kitti2015/disparities.npy,
#      which narrow_foreground.sh then scores beside the nets;
#   2. the seed-1 nets of each loss on the default world (and the paper net's, if trained)
#      on every 13th training frame (52 of 665), scored like the test frames:
#      $OUT/narrow_foreground/train/ (the predictions in $OUT/predictions/train_frames/).
#   bash experiments/study/thin_structures.sh experiments/study/full.conf
# Needs the runs' checkpoints (a fresh clone has none: then step 2 keeps what is committed).
# About 2 minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/../.."
source "$1"
bin=build/experiments
lists=$OUT/lists
for width in 256 512; do
  o=$OUT/optimizer_${width}px pngs=()
  scale=$(awk -v w="$width" 'BEGIN { printf "%.6f", w / 1242 }')  # the world's frames are 1242 px wide
  while read -r left right; do
    id=$(basename "$left" .png)
    if [[ ! -f $o/$id/disp_ceres.png ]]; then  # a fresh clone has its figures only: redo (seconds)
      "$bin/optimize_disparity" --left "$WORLD_DEFAULT/kitti2015/$left" --right "$WORLD_DEFAULT/kitti2015/$right" \
        --gt "$WORLD_DEFAULT/kitti2015/training/disp_noc_0/$id.png" --gt_scale 256 --scale "$scale" --threads 2 \
        --out "$o/$id" > "$o.$id.log" 2>&1 || { cat "$o.$id.log" >&2; exit 1; }
      rm -f "$o.$id.log"
      find "$o/$id" -name '*.png' ! -name disp_ceres.png -delete
    fi
    pngs+=("$o/$id/disp_ceres.png")
  done < <(mkdir -p "$o"; cat "$lists/kitti2015_files.txt")
  mkdir -p "$OUT/predictions/optimizer_${width}px/kitti2015"
  "$bin/study_references" --mode stack --pngs "$(IFS=,; echo "${pngs[*]}")" \
    --out "$OUT/predictions/optimizer_${width}px/kitti2015/disparities.npy" > /dev/null
  echo "thin structures: the optimiser at ${width} px in $o"
done

t=$OUT/predictions/train_frames
awk '(NR - 1) % 13 == 0' "$WORLD_DEFAULT/splits/train_files.txt" > "$lists/train_frames.txt"
runs=()
for run in zncc_s1 l1_s1 ssim_l1_s1 zncc_paper l1_paper; do
  ckpt=$OUT/runs/$run/checkpoints/latest.ckpt
  [[ -f $ckpt ]] || continue
  [[ -f $t/$run/test/disparities.npy ]] ||
    "$bin/predict" --checkpoint "$ckpt" --data_path "$WORLD_DEFAULT" --filenames_file "$lists/train_frames.txt" \
      --pictures=false --pm_confidence=false --out "$t/$run/test" > /dev/null
  runs+=("$run=$t/$run")
done
if (( ${#runs[@]} )); then
  "$bin/narrow_foreground" --split dense --gt_path "$WORLD_DEFAULT" --filenames_file "$lists/train_frames.txt" \
    --predictions_dir "$t" --runs "$(IFS=,; echo "${runs[*]}")" --out "$OUT/narrow_foreground/train" > /dev/null
  echo "thin structures: the nets on training frames in $OUT/narrow_foreground/train"
else
  echo "thin structures: no checkpoints in $OUT/runs; kept $OUT/narrow_foreground/train"
fi
