#!/usr/bin/env bash
# Regenerates results/loss_landscape/ from the shipped Middlebury Aloe pair (GT scale 1)
# at image scale 0.5: stats.json, summary.md, pixels.csv and the three representative
# curves (curve_<x>_<y>.csv/png) chosen by rule from the drawn pixels.
# Run from anywhere after the Release build (scripts/build.sh).
set -euo pipefail
cd "$(dirname "$0")/../.."

out=results/loss_landscape
# Curves of an earlier draw must not linger next to the new ones.
rm -rf "$out"
build/experiments/loss_landscape --stats --pixels 2000 --seed 1 --scale 0.5 \
  --left data/middlebury/aloe/aloeL.jpg --right data/middlebury/aloe/aloeR.jpg \
  --gt data/middlebury/aloe/aloeGT.png --gt_scale 1 --out "$out"
