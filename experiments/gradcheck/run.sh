#!/usr/bin/env bash
# Regenerates results/gradcheck/summary.json: every gradient check of the trainer,
# the negative control included; exits non-zero if any check fails.
set -euo pipefail
cd "$(dirname "$0")/../.."
mkdir -p results/gradcheck
build/experiments/gradcheck --output=results/gradcheck/summary.json | tee results/gradcheck/table.txt
