#!/usr/bin/env bash
# Issue 25: does a target found by search bring the thin structures (poles, trunks, far cars)
# into a net? Not the paper's loss: Depth Hints (train --hints, src/losses/hint_loss.h), the
# search the per-image optimiser of Eq. 2. Into $OUT of depth_hints.conf:
#   1. the hints: depth_hints on the default world's training pairs at the input size ($HINTS,
#      git-ignored; --source $HINT_SOURCE: optimizer, or gt for depth_hints_gt.conf's control),
#      and the left hints of thin_structures.sh's 52 training frames (every 13th) scored like
#      the nets there, beside the study's zncc_s1 and, once trained, the run's own prediction of
#      them, where these are local: $OUT/narrow_foreground/train/;
#   2. the run of depth_hints_runs.txt (train_runs.sh with the .conf's TRAIN_FLAGS: resumable,
#      evaluated on the study's test frames when it ends; the untrained net comes with it);
#   3. its thin-structure scores on the study's test (dense) and KITTI 2015 frames beside the
#      study's zncc_s1 (and the per-image optimiser, where its stacks are local):
#      $OUT/narrow_foreground/{dense,kitti}/;
#      and where the term supervises the thin pixels of the training frames, for the run's net
#      and zncc_s1 (hint_coverage): $OUT/hint_coverage/<net>/;
#   4. the paired comparison of the evaluated runs with the study's runs of the same loss and
#      seed, over the test images and the seeds (compare_runs): $OUT/comparison/;
#   5. the confidence figure, zncc_hints_s1 against zncc_s1: $OUT/confidence_figure.png.
#   bash experiments/study/depth_hints.sh [experiments/study/depth_hints.conf]
# About 10 minutes of hints and an hour of training on 2 cores; nothing else may compute
# meanwhile. Rerun after an interruption: the run resumes from its checkpoint. The prediction
# stacks are not committed: on a fresh clone steps 3 and 5 keep what is committed.
set -euo pipefail
cd "$(dirname "$0")/../.."
conf=${1:-experiments/study/depth_hints.conf}
source "$conf"
bin=build/experiments
start=$(date +%s)
stage() { echo "== depth hints: $1 (at $(( $(date +%s) - start )) s)"; }
p=$OUT/predictions
# The runs of RUNS_FILE (name loss world seed) and their partners without hints, the study's
# run of the same loss and seed; the first is the figure's.
runs=() partners=()
while read -r name loss _ seed; do runs+=("$name"); partners+=("${loss}_s$seed"); done < <(awk '!/^#/ && NF' "$RUNS_FILE")
run=${runs[0]}
kept=()  # <run>_step<s>: the run's checkpoints kept at other budgets (KEEP_EVERY), once predicted

stage "hints: $HINTS"
source experiments/synthesize_kitti/make_world.sh
make_world "$WORLD_DEFAULT" "$THREADS" "${WORLD_FLAGS[@]}"
hint_flags=(--source "${HINT_SOURCE:-optimizer}" --data_path "$WORLD_DEFAULT" --width "$INPUT_WIDTH"
            --height "$INPUT_HEIGHT" --threads "$THREADS")
[[ -f $HINTS ]] || "$bin/depth_hints" "${hint_flags[@]}" --filenames_file "$WORLD_DEFAULT/splits/train_files.txt" --out "$HINTS"
frames=$STUDY/lists/train_frames.txt
[[ -f $p/train_frames/hints/test/disparities.npy ]] ||
  "$bin/depth_hints" "${hint_flags[@]}" --filenames_file "$frames" --left_out "$p/train_frames/hints/test/disparities.npy" > /dev/null
# score_train: the hints, and the nets' predictions where they are local, on the 52 training frames.
score_train() {
  local scored=("hints=$p/train_frames/hints") r
  for r in "${runs[@]}" ${kept[@]+"${kept[@]}"}; do
    [[ -f $p/train_frames/$r/test/disparities.npy ]] && scored+=("$r=$p/train_frames/$r")
  done
  [[ -f $STUDY/predictions/train_frames/zncc_s1/test/disparities.npy ]] && scored+=("zncc_s1=$STUDY/predictions/train_frames/zncc_s1")
  # A fresh clone lacks the nets' stacks: keep a summary that scored more than is local now.
  local summary=$OUT/narrow_foreground/train/summary.csv
  if [[ -f $summary ]] && tail -n +2 "$summary" | cut -d, -f1 | grep -qvxF -f <(printf '%s\n' "${scored[@]%%=*}"); then
    echo "depth hints: kept $OUT/narrow_foreground/train (it scored nets whose predictions are not local)"
    return
  fi
  "$bin/narrow_foreground" --split dense --gt_path "$WORLD_DEFAULT" --filenames_file "$frames" \
    --runs "$(IFS=,; echo "${scored[*]}")" --out "$OUT/narrow_foreground/train" > /dev/null
}
score_train

stage "training ${runs[*]} (log: $OUT/logs/train.log)"
mkdir -p "$OUT/logs"
bash experiments/study/train_runs.sh "$conf" >> "$OUT/logs/train.log" 2>&1 ||
  { tail -n 5 "$OUT/logs/train.log" >&2; exit 1; }

stage "thin structures, comparison and confidence figure"
if [[ -f $p/$run/test/disparities.npy ]]; then
  score() {  # split gt_path list set [label=folder...]
    local split=$1 gt=$2 list=$3 set=$4 out=() r candidates=()
    shift 4
    for r in "${runs[@]}" ${kept[@]+"${kept[@]}"}; do candidates+=("$r=$p/$r"); done
    for r in "${candidates[@]}" "zncc_s1=$STUDY/predictions/zncc_s1" "$@"; do
      [[ -f ${r#*=}/$set/disparities.npy ]] && out+=("$r")
    done
    "$bin/narrow_foreground" --split "$split" --gt_path "$gt" --filenames_file "$list" \
      --runs "$(IFS=,; echo "${out[*]}")" --out "$OUT/narrow_foreground/$split" > /dev/null
  }
  for r in "${runs[@]}"; do
    ckpt=$OUT/runs/$r/checkpoints/latest.ckpt
    # Again when the checkpoint is newer (a run trained again with another budget).
    [[ -f $ckpt && ( ! -f $p/train_frames/$r/test/disparities.npy || $ckpt -nt $p/train_frames/$r/test/disparities.npy ) ]] &&
      "$bin/predict" --checkpoint "$ckpt" --data_path "$WORLD_DEFAULT" --filenames_file "$frames" --pictures=false \
        --pm_confidence=false --out "$p/train_frames/$r/test" > /dev/null
  done
  # The checkpoints kept at other budgets (train --keep_every_steps; the last is the run's):
  # the training frames, the test and the KITTI 2015 frames, as runs named <run>_step<s>.
  for r in "${runs[@]}"; do
    for ckpt in "$OUT/runs/$r"/checkpoints/step_*.ckpt; do
      [[ -f $ckpt ]] || continue
      s=${ckpt##*/step_} s=${s%.ckpt}
      [[ $s == "$STEPS" ]] && continue
      k=${r}_step$s
      kept+=("$k")
      [[ -f $p/$k/kitti2015/disparities.npy && ! $ckpt -nt $p/$k/kitti2015/disparities.npy ]] && continue
      for set in "train_frames/$k/test $WORLD_DEFAULT $frames" "$k/test $WORLD_DEFAULT $OUT/lists/test_files.txt" \
                 "$k/kitti2015 $WORLD_DEFAULT/kitti2015 $OUT/lists/kitti2015_files.txt"; do
        read -r to data list <<< "$set"
        "$bin/predict" --checkpoint "$ckpt" --data_path "$data" --filenames_file "$list" --pictures=false \
          --pm_confidence=false --out "$p/$to" > /dev/null
      done
    done
  done
  score_train
  # Where the term supervises, on the same frames: the thin pixels and the GT at the input size
  # (local_descent's maps, no descent), then hint_coverage of each net against the hints.
  m=$p/train_frames/maps
  [[ -f $m/gt.npy ]] ||
    "$bin/local_descent" --split dense --gt_path "$WORLD_DEFAULT" --filenames_file "$frames" \
      --predictions "$p/train_frames/hints/test/disparities.npy" --width "$INPUT_WIDTH" --height "$INPUT_HEIGHT" \
      --max_iterations 0 --thin_weight 2 --weights_out "$m/thin.npy" --gt_out "$m/gt.npy" --out "$m/descent" > /dev/null
  # Unmasked hints (depth_hints_supervised.conf) supervised every pixel: no mask to look into.
  [[ " ${TRAIN_FLAGS[*]} " == *" --hint_mask=false "* ]] && rm -rf "$OUT/hint_coverage" && coverage=() || coverage=("${runs[@]}" zncc_s1)
  for r in "${coverage[@]}"; do
    net=$p/train_frames/$r/test/disparities.npy
    [[ $r == zncc_s1 ]] && net=$STUDY/predictions/train_frames/zncc_s1/test/disparities.npy
    [[ -f $net ]] || continue
    "$bin/hint_coverage" --data_path "$WORLD_DEFAULT" --filenames_file "$frames" \
      --hints "$p/train_frames/hints/test/disparities.npy" --predictions "$net" --thin "$m/thin.npy" --gt "$m/gt.npy" \
      --out "$OUT/hint_coverage/$r" > /dev/null
  done
  score dense "$WORLD_DEFAULT" "$OUT/lists/test_files.txt" test
  score kitti "$WORLD_DEFAULT/kitti2015" "$OUT/lists/kitti2015_files.txt" kitti2015 \
    "optimizer_256px=$STUDY/predictions/optimizer_256px" "optimizer=$STUDY/predictions/optimizer"
  "$bin/confidence_figure" --data_path "$WORLD_DEFAULT" --filenames_file "$OUT/lists/test_files.txt" \
    --run_a "$p/$run/test" --run_b "$STUDY/predictions/zncc_s1/test" --label_a "$run" --label_b zncc_s1 \
    --out "$OUT/confidence_figure.png" > /dev/null
else
  echo "depth hints: no $p/$run/test/disparities.npy (a fresh clone); kept $OUT/narrow_foreground and the figure"
fi
evaluated_runs=() evaluated_partners=()
for i in "${!runs[@]}"; do
  [[ -f $OUT/eval/${runs[i]}/evaluated ]] || continue
  evaluated_runs+=("${runs[i]}")
  evaluated_partners+=("${partners[i]}")
done
"$bin/compare_runs" --a "$OUT:$(IFS=,; echo "${evaluated_runs[*]}")" --b "$STUDY:$(IFS=,; echo "${evaluated_partners[*]}")" \
  --metrics eigen80:abs_rel,dense:abs_rel,kitti:d1_all,eigen80:a1,conf_net:abs_rel_ause,conf_net:d1_auc \
    --out "$OUT/comparison" > /dev/null
stage "done: $OUT/narrow_foreground/{train,dense,kitti}/summary.md, $OUT/comparison/summary.md"
