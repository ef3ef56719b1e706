#!/usr/bin/env bash
# Regenerates results/loss_landscape/ from the shipped Middlebury Aloe pair (GT scale 1)
# at image scale 0.5:
#   stats.json, summary.md, pixels.csv   statistics of 2000 pixels, sweep step 0.25 px
#   curve_<x>_<y>.csv/png                the three representative pixels, chosen by rule
#   step_1px/                            the same statistics at a 1 px sweep step (the
#                                        local-minimum count depends on the step)
# Run from anywhere after the Release build (scripts/build.sh).
set -euo pipefail
cd "$(dirname "$0")/../.."

out=results/loss_landscape
# Curves of an earlier draw must not linger next to the new ones.
rm -rf "$out"
pair=(--left data/middlebury/aloe/aloeL.jpg --right data/middlebury/aloe/aloeR.jpg
      --gt data/middlebury/aloe/aloeGT.png --gt_scale 1 --scale 0.5)
build/experiments/loss_landscape --stats --pixels 2000 --seed 1 "${pair[@]}" --out "$out"
build/experiments/loss_landscape --stats --pixels 2000 --seed 1 "${pair[@]}" --d_step 1 \
  --representative_curves=false --out "$out/step_1px"
