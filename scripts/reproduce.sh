#!/usr/bin/env bash
# Fresh Debian 12 -> packages, Release build, every experiment on the data shipped in
# data/, results written under results/. Each experiment is experiments/<name>/run.sh,
# run from the repository root in name order; the first failure stops the script.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/setup.sh
scripts/build.sh release

shopt -s nullglob
runs=(experiments/*/run.sh)
if [[ ${#runs[@]} -eq 0 ]]; then
  echo "reproduce.sh: no experiments yet"
  exit 0
fi
for run in "${runs[@]}"; do
  echo "== ${run%/run.sh} =="
  start=$(date +%s)
  bash "$run"
  echo "== ${run%/run.sh}: $(( $(date +%s) - start )) s =="
done
echo "reproduce.sh: results in results/"
