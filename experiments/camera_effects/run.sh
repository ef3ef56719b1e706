#!/usr/bin/env bash
# Issue 25's picture and table: what each real-camera effect does to a GT-aligned pair.
# Generates small worlds that share the default world's seed and geometry (1 train drive,
# 1 test drive of FRAMES frames, every test frame a KITTI 2015 pair) and differ in one
# effect at the strength of the study's real-camera world (experiments/study/full.conf),
# then measures them all with build/experiments/camera_effects into OUT.
#   bash experiments/camera_effects/run.sh [OUT] [FRAMES]     # results/camera_effects, 10
# Run from the repository root after the Release build. About a minute on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:-results/camera_effects}
frames=${2:-10}
source experiments/study/full.conf   # CAMERA_EFFECTS: the real-camera world's strengths
bin=build/experiments
worlds_dir=data/camera_effects
declare -A strength
for flag in "${CAMERA_EFFECTS[@]}"; do
  [[ $flag == --* ]] && name=${flag#--} || strength[$name]=$flag
done
effects=(auto_exposure vignetting response_difference specular)

world() {  # name flags...
  local dir=$worlds_dir/$1
  shift
  if [[ ! -f $dir/README.md ]]; then
    rm -rf "$dir"
    "$bin/synthesize_kitti" --out "$dir" --drives 2 --test_drives 1 --frames "$frames" --stereo_frames "$frames" \
      "$@" > /dev/null
  fi
  list+="${list:+,}$(basename "$dir")=$dir"
}
list=""
world default
for e in "${effects[@]}"; do world "$e" "--$e" "${strength[$e]}"; done
world all "${CAMERA_EFFECTS[@]}"
"$bin/camera_effects" --worlds "$list" --pairs "$frames" --out "$out"
