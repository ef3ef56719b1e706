#!/usr/bin/env bash
# Where are the thin structures lost? Two diagnostics beside narrow_foreground.sh, whose
# scores show that no net resolves the poles, trunks and far cars while the per-image
# optimiser of Eq. 2 at 621 px resolves about half:
#   1. the same optimiser (optimize_disparity) at the nets' input widths, 256 and 512 px, on
#      the .conf's KITTI 2015 frames: $OUT/optimizer_<W>px/<id>/ (its text files and
#      disp_ceres.png), stacked as $OUT/predictions/optimizer_<W>px/kitti2015/disparities.npy,
#      which narrow_foreground.sh then scores beside the nets;
#      and at 256 px with the least discrete search it allows (optimizer_256px_local);
#   2. the seed-1 nets of each loss on the default world (and the paper net's, if trained)
#      on every 13th training frame (52 of 665), scored like the test frames:
#      $OUT/narrow_foreground/train/ (the predictions in $OUT/predictions/train_frames/);
#   3. the .conf's net trained on the 13th test frame alone (OVERFIT_STEPS, default 1500) and
#      scored on it: $OUT/overfit_one_frame/ (its log, curves and narrow_foreground/; once);
#   4. is a net's prediction a local minimum of Eq. 2 without the poles? local_descent from
#      the KITTI 2015 predictions of the .conf's LOCAL_DESCENT_RUNS ("name w_p" pairs; none by
#      default) and from the one-frame fit's prediction of its frame, at the nets' input size:
#      $OUT/local_descent/<name>/ (summary.md, objective.csv; its stacks stay local), scored
#      into $OUT/local_descent/narrow_foreground/{kitti,one_frame}/;
#   5. do the nets resolve them once the loss pays for them? Not the paper's loss: the one-frame
#      fit of step 3 again without augmentation, once as it is and once with the frame's
#      narrow-foreground pixels weighted K times in the full-scale left L_PM and L_VR, for each K
#      of THIN_WEIGHTS (train --appearance_weights; unset: skipped), and, with TARGET_WEIGHT, once
#      with TARGET_WEIGHT x an L1 pull towards the frame's GT beside Eq. 2 (train
#      --target_disparity: can the net hold the poles when it is given them?) and once towards
#      the per-pixel optimiser's disparity of the frame instead (a hint found without GT):
#      $OUT/thin_weight/ (logs, log.csv, narrow_foreground/; each arm once).
#   bash experiments/study/thin_structures.sh experiments/study/full.conf
# Needs the runs' checkpoints (a fresh clone has none: then step 2 keeps what is committed).
# About 2 minutes on 2 cores, the first time 5 more for step 3 with the half net and 3 a run
# for step 4, the first time 5 a fit for step 5.
set -euo pipefail
cd "$(dirname "$0")/../.."
source "$1"
bin=build/experiments
lists=$OUT/lists
source experiments/study/optimizer_stack.sh
optimise() {  # name width [optimize_disparity flags]
  local name=$1 width=$2
  shift 2
  # The world's frames are 1242 px wide.
  optimizer_stack "$name" "$(awk -v w="$width" 'BEGIN { printf "%.6f", w / 1242 }')" "$@"
  echo "thin structures: $name in $OUT/$name"
}
optimise optimizer_256px 256
optimise optimizer_512px 512
# The least discrete search the optimiser allows: no local offsets, no propagation, only the
# upsampled values 1 px away; the rest is the coarsest level's winner-take-all and Ceres.
optimise optimizer_256px_local 256 --search_radius 0 --search_spread 1 --propagation_sweeps 0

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
# A net of the .conf fitted to one test frame alone (4 copies a batch, OVERFIT_STEPS steps from
# seed 1): can it resolve that frame's thin structures when it need not generalise?
o=$OUT/overfit_one_frame
# fit_frame RUN_DIR LOG PREDICTIONS_DIR [train flags]: the .conf's net fitted with zncc to
# $o/frame.txt from seed 1 (2 threads), and its prediction of the frame into
# PREDICTIONS_DIR/test/; the checkpoint and samples are deleted (the study stays within 60 MB).
fit_frame() {
  local run=$1 log=$2 predictions=$3
  shift 3
  "$bin/train" --data_path "$WORLD_DEFAULT" --filenames_file "$o/frame.txt" --loss zncc --net "$NET" \
    --input_width "$INPUT_WIDTH" --input_height "$INPUT_HEIGHT" --batch_size 4 --seed 1 --threads 2 \
    --learning_rate "$LEARNING_RATE" --max_steps "${OVERFIT_STEPS:-1500}" --save_every_steps "${OVERFIT_STEPS:-1500}" \
    --log_every_steps 250 "$@" --out "$run" > "$log" 2>&1 || { cat "$log" >&2; exit 1; }
  "$bin/predict" --checkpoint "$run/checkpoints/latest.ckpt" --data_path "$WORLD_DEFAULT" \
    --filenames_file "$o/frame_once.txt" --pictures=false --pm_confidence=false --out "$predictions/test" > /dev/null
  rm -rf "$run/checkpoints" "$run/samples.png"
}
if (( ${OVERFIT_STEPS:-1500} > 0 )) && [[ ! -f $o/done ]]; then
  mkdir -p "$o"
  sed -n 13p "$lists/test_files.txt" > "$o/frame.txt"
  for i in 1 2 3; do sed -n 13p "$lists/test_files.txt"; done >> "$o/frame.txt"
  head -n 1 "$o/frame.txt" > "$o/frame_once.txt"
  fit_frame "$o/run" "$o/train.log" "$t/overfit_zncc"
  "$bin/narrow_foreground" --split dense --gt_path "$WORLD_DEFAULT" --filenames_file "$o/frame_once.txt" \
    --predictions_dir "$t" --runs "overfit_zncc" --out "$o/narrow_foreground" > /dev/null
  touch "$o/done"
  echo "thin structures: a net fitted to one frame in $o/narrow_foreground"
fi
if (( ${#runs[@]} )); then
  "$bin/narrow_foreground" --split dense --gt_path "$WORLD_DEFAULT" --filenames_file "$lists/train_frames.txt" \
    --predictions_dir "$t" --runs "$(IFS=,; echo "${runs[*]}")" --out "$OUT/narrow_foreground/train" > /dev/null
  echo "thin structures: the nets on training frames in $OUT/narrow_foreground/train"
else
  echo "thin structures: no checkpoints in $OUT/runs; kept $OUT/narrow_foreground/train"
fi

# Step 4. d: the local_descent output; a run whose stacks exist is not descended again.
d=$OUT/local_descent
descend() {  # name split gt_path list predictions [local_descent flags]
  local name=$1 split=$2 gt=$3 list=$4 predictions=$5 set=kitti2015
  shift 5
  [[ $split == dense ]] && set=test
  [[ -f $d/$name/pasted_descended/$set/disparities.npy ]] && return 0
  mkdir -p "$d"
  "$bin/local_descent" --split "$split" --gt_path "$gt" --filenames_file "$list" --predictions "$predictions" \
    --width "$INPUT_WIDTH" --height "$INPUT_HEIGHT" "$@" --out "$d/$name" > "$d/$name.log" 2>&1 ||
    { cat "$d/$name.log" >&2; exit 1; }
  rm "$d/$name.log"
}
states() {  # name: its four states as narrow_foreground's label=folder runs
  local s out=()
  for s in net net_descended pasted pasted_descended; do out+=("$1_$s=$d/$1/$s"); done
  (IFS=,; echo "${out[*]}")
}
descended=()
while read -r run w_p; do
  [[ -n $run ]] || continue
  p=$OUT/predictions/$run/kitti2015/disparities.npy
  [[ -f $p ]] || { echo "thin structures: no $p; kept $d/$run"; continue; }
  descend "$run" kitti "$WORLD_DEFAULT/kitti2015" "$lists/kitti2015_files.txt" "$p" --w_p "$w_p"
  descended+=("$(states "$run")")
done < <(tr ',' '\n' <<< "${LOCAL_DESCENT_RUNS:-}")
if (( ${#descended[@]} )); then
  "$bin/narrow_foreground" --split kitti --gt_path "$WORLD_DEFAULT/kitti2015" --filenames_file "$lists/kitti2015_files.txt" \
    --runs "$(IFS=,; echo "${descended[*]}")" --out "$d/narrow_foreground/kitti" > /dev/null
  echo "thin structures: local descent from the nets in $d/narrow_foreground/kitti"
fi
p=$t/overfit_zncc/test/disparities.npy
if [[ -n ${LOCAL_DESCENT_RUNS:-} && -f $p ]]; then
  descend one_frame dense "$WORLD_DEFAULT" "$o/frame_once.txt" "$p"
  "$bin/narrow_foreground" --split dense --gt_path "$WORLD_DEFAULT" --filenames_file "$o/frame_once.txt" \
    --runs "$(states one_frame)" --out "$d/narrow_foreground/one_frame" > /dev/null
  echo "thin structures: local descent from the one-frame fit in $d/narrow_foreground/one_frame"
fi

# Step 5: the one-frame fits one after the other (2 threads each): unweighted, and
# weighted_<K> for each K of THIN_WEIGHTS, gt_target and hint_target with TARGET_WEIGHT; an arm
# with a prediction is kept.
w=$OUT/thin_weight
frame_maps() {  # PREDICTIONS [local_descent flags]: the frame's maps at the input size, into $w/mask
  local predictions=$1
  shift
  "$bin/local_descent" --split dense --gt_path "$WORLD_DEFAULT" --filenames_file "$o/frame_once.txt" \
    --predictions "$predictions" --width "$INPUT_WIDTH" --height "$INPUT_HEIGHT" --max_iterations 0 "$@" \
    --out "$w/mask" > /dev/null
}
if [[ -n ${THIN_WEIGHTS:-} && -f $p ]]; then
  mkdir -p "$w"
  arms=()
  targeted=()
  if [[ -n ${TARGET_WEIGHT:-} ]]; then
    targeted=(gt_target hint_target)
    # The hint: the per-pixel optimiser of Eq. 2 on the frame at the input width (no GT), at
    # the input size (local_descent's `net` state of it), scored as optimizer_hint.
    if [[ ! -f $w/predictions/optimizer_hint/test/disparities.npy ]]; then
      read -r left right < "$o/frame_once.txt"
      "$bin/optimize_disparity" --left "$WORLD_DEFAULT/$left" --right "$WORLD_DEFAULT/$right" \
        --scale "$(awk -v w="$INPUT_WIDTH" 'BEGIN { printf "%.6f", w / 1242 }')" --baselines=false --threads 2 \
        --out "$w/optimizer" > /dev/null
      "$bin/study_references" --mode stack --pngs "$w/optimizer/disp_ceres.png" --out "$w/optimizer/stack.npy" > /dev/null
      frame_maps "$w/optimizer/stack.npy"
      mkdir -p "$w/predictions/optimizer_hint/test"
      cp "$w/mask/net/test/disparities.npy" "$w/predictions/optimizer_hint/test/disparities.npy"
      rm -rf "$w/optimizer"
    fi
    arms+=("optimizer_hint=$w/predictions/optimizer_hint")
  fi
  for arm in unweighted $(for k in $THIN_WEIGHTS; do echo "weighted_$k"; done) "${targeted[@]}"; do
    flags=()
    arms+=("$arm=$w/predictions/$arm")
    [[ -f $w/predictions/$arm/test/disparities.npy ]] && continue
    if [[ $arm == gt_target ]]; then
      frame_maps "$p" --gt_out "$w/$arm.npy"
      flags=(--target_disparity "$w/$arm.npy" --target_weight "$TARGET_WEIGHT")
    elif [[ $arm == hint_target ]]; then
      flags=(--target_disparity "$w/predictions/optimizer_hint/test/disparities.npy" --target_weight "$TARGET_WEIGHT")
    elif [[ $arm == weighted_* ]]; then
      frame_maps "$p" --thin_weight "${arm#weighted_}" --weights_out "$w/$arm.npy"
      flags=(--appearance_weights "$w/$arm.npy")
    fi
    fit_frame "$w/$arm" "$w/$arm.log" "$w/predictions/$arm" --augment=false "${flags[@]}"
    rm -f "$w/$arm/curves.png"  # within 60 MB: log.csv has the curve
  done
  "$bin/narrow_foreground" --split dense --gt_path "$WORLD_DEFAULT" --filenames_file "$o/frame_once.txt" \
    --runs "$(IFS=,; echo "${arms[*]}")" --out "$w/narrow_foreground" > /dev/null
  rm -rf "$w/mask"
  echo "thin structures: the one-frame fits with the thin pixels weighted in $w/narrow_foreground"
fi
