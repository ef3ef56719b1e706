#!/usr/bin/env bash
# Issue 14's figures: measure here (measure.sh), then model N = 2 .. 64 nodes (scaling_model).
#   bash experiments/scaling/run.sh [WORLD] [NET] [STEPS]
set -euo pipefail
cd "$(dirname "$0")/../.."
bash experiments/scaling/measure.sh "$@"
build/experiments/scaling_model --measured results/scaling/measured.json --out results/scaling
