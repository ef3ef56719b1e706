#!/usr/bin/env bash
# Fresh Debian 12 -> packages, Release build, then:
#   scripts/reproduce.sh          the paper working end to end (experiments/quick/run.sh): the
#                                 Aloe landscape and Ceres solve, one zncc training of the half
#                                 net, its evaluation and confidence figure -> results/quick/
#   scripts/reproduce.sh --full   the study of issue 25 -> results/study/ (hours; resumable:
#                                 run it again after an interruption)
#   scripts/reproduce.sh --smoke  every stage of the study on a small world with the tiny net,
#                                 a few hundred steps per run (a check, not a result)
#                                 -> results/study/quick/
#   scripts/reproduce.sh --experiments   every other experiment (experiments/*/run.sh)
set -euo pipefail
cd "$(dirname "$0")/.."

mode=${1:-main}
case $mode in
  main) conf=main ;;
  --smoke) conf=experiments/study/quick.conf ;;
  --full) conf=experiments/study/full.conf ;;
  --experiments) conf="" ;;
  *) echo "usage: scripts/reproduce.sh [--full | --smoke | --experiments]" >&2; exit 2 ;;
esac

scripts/setup.sh
scripts/build.sh release
start=$(date +%s)
if [[ $conf == main ]]; then
  bash experiments/quick/run.sh
  echo "reproduce.sh: results/quick/summary.md in $(( $(date +%s) - start )) s"
  exit 0
fi
if [[ -n $conf ]]; then
  bash experiments/study/study.sh "$conf"
  echo "reproduce.sh: study ($conf) in $(( $(date +%s) - start )) s"
  exit 0
fi

# Every experiment's run.sh, from the repository root in name order, except that the
# synthetic world (synthesize_kitti) comes first and predict after train, which it reads.
runs=()
first=experiments/synthesize_kitti/run.sh last=experiments/predict/run.sh
[[ -f $first ]] && runs+=("$first")
for run in experiments/*/run.sh; do
  [[ $run == "$first" || $run == "$last" ]] || runs+=("$run")
done
[[ -f $last ]] && runs+=("$last")
for run in "${runs[@]}"; do
  echo "== ${run%/run.sh} =="
  begin=$(date +%s)
  bash "$run"
  echo "== ${run%/run.sh}: $(( $(date +%s) - begin )) s =="
done
echo "reproduce.sh: results in results/ ($(( $(date +%s) - start )) s)"
