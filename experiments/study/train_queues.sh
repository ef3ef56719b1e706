#!/usr/bin/env bash
# The training runs of a study's .conf on both cores: two train_runs.sh queues side by side,
# one training thread each (the .conf's THREADS), logs in $OUT/logs/<NAME>_{a,b}.log (NAME
# default 'queue'), appended to, so a resumed study keeps the logs of its earlier pieces. Each
# queue takes the next run nobody has claimed, so the two never train one run.
#   bash experiments/study/train_queues.sh experiments/study/full.conf [NAME]
# Exits non-zero, with the end of both logs, if a queue fails.
set -euo pipefail
cd "$(dirname "$0")/../.."
conf=$1
name=${2:-queue}
source "$conf"
mkdir -p "$OUT/logs"
log_a=$OUT/logs/${name}_a.log log_b=$OUT/logs/${name}_b.log
echo "== train_queues.sh $conf, started $(date -u +%FT%TZ)" | tee -a "$log_a" >> "$log_b"
bash experiments/study/train_runs.sh "$conf" >> "$log_a" 2>&1 &
pid_a=$!
sleep 1  # the first queue makes the world and the untrained run under their locks
bash experiments/study/train_runs.sh "$conf" >> "$log_b" 2>&1 &
pid_b=$!
status=0
wait "$pid_a" || status=$?
wait "$pid_b" || status=$?
if [[ $status -ne 0 ]]; then
  echo "train_queues: a training queue failed; the end of its log:" >&2
  tail -n 5 "$log_a" "$log_b" >&2
  exit 1
fi
