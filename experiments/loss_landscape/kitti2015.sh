#!/usr/bin/env bash
# Loss-landscape statistics pooled over the stereo pairs of a (synthetic) KITTI 2015 world,
# whose GT disparity is exact (uint16 x 256) and dense, unlike Aloe's 8-bit GT:
#   kitti2015.sh WORLD OUT [PAIRS]
#   WORLD   folder holding kitti2015/training/{image_2,image_3,disp_noc_0}
#   OUT     output folder (replaced): stats.json, summary.md, pixels.csv, <id>/curve_*
#           at a 0.25 px sweep step, and OUT/step_1px/ at a 1 px step (as run.sh for Aloe)
#   PAIRS   number of pairs, evenly spaced over the sorted ids (default 20)
# 1000 pixels per pair, seed 1, full size (1242x375 holds about as many pixels as Aloe at
# half size, and no GT resampling). THREADS=n sets the OpenMP threads (default: all cores).
# Run from anywhere after the Release build (scripts/build.sh).
set -euo pipefail
if [[ $# -lt 2 || $# -gt 3 ]]; then
  echo "usage: kitti2015.sh WORLD OUT [PAIRS]" >&2
  exit 2
fi
# Relative to the repository root, so that the summaries record no machine's path.
root=$(cd "$(dirname "$0")/../.." && pwd)
world=$(realpath --relative-to="$root" "$1")
out=$(realpath -m --relative-to="$root" "$2")
pairs=${3:-20}
cd "$root"

rm -rf "$out"
run=(build/experiments/loss_landscape --stats --kitti2015_dir "$world/kitti2015" --pairs "$pairs"
     --pixels 1000 --seed 1 --scale 1 --threads "${THREADS:-0}")
"${run[@]}" --out "$out"
"${run[@]}" --d_step 1 --representative_curves=false --out "$out/step_1px"
