#!/usr/bin/env bash
# The training runs of a study's .conf on both cores: two train_runs.sh queues side by side,
# one training thread each (the .conf's THREADS), logs in $OUT/logs/<NAME>_{a,b}.log (NAME
# default 'queue'). Each queue takes the next run nobody has claimed, so the two never train
# one run.
#   bash experiments/study/train_queues.sh experiments/study/full.conf [NAME]
# Exits non-zero, with the end of both logs, if a queue fails.
set -euo pipefail
cd "$(dirname "$0")/../.."
conf=$1
name=${2:-queue}
source "$conf"
mkdir -p "$OUT/logs"
bash experiments/study/train_runs.sh "$conf" > "$OUT/logs/${name}_a.log" 2>&1 &
pid_a=$!
sleep 1  # the first queue makes the world and the untrained run under their locks
bash experiments/study/train_runs.sh "$conf" > "$OUT/logs/${name}_b.log" 2>&1 &
pid_b=$!
status=0
wait "$pid_a" || status=$?
wait "$pid_b" || status=$?
if [[ $status -ne 0 ]]; then
  echo "train_queues: a training queue failed; the end of its log:" >&2
  tail -n 5 "$OUT/logs/${name}_a.log" "$OUT/logs/${name}_b.log" >&2
  exit 1
fi
