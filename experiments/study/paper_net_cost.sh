#!/usr/bin/env bash
# Issue 25, item 5: what training the paper's net (`--net paper`, 512x256, batch 4) for the
# study would cost on this machine. Measures the step of the study's training command with
# the paper net, alone on the machine with 2 threads, and writes
# $OUT/paper_net_cost.md: the median step, and the wall time of 10 epochs of the default
# world's training pairs per run and for `zncc` + `l1` (1 seed each).
#   bash experiments/study/paper_net_cost.sh experiments/study/full.conf [STEPS]
# STEPS (default 40) steps are logged every 5; the median is over the intervals after the
# first (which holds the start-up and the first batch's load).
set -euo pipefail
cd "$(dirname "$0")/../.."
conf=$1
steps=${2:-40}
source "$conf"
bin=build/experiments
world=$WORLD_DEFAULT
[[ -f $world/splits/train_files.txt ]] || { echo "paper_net_cost: no world in $world (run train_runs.sh first)" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

echo "== paper net, 512x256, batch $BATCH, 2 threads, $steps steps"
"$bin/train" --data_path "$world" --filenames_file "$world/splits/train_files.txt" --loss zncc --net paper \
  --input_width 512 --input_height 256 --batch_size "$BATCH" --seed 1 --threads 2 \
  --learning_rate "$LEARNING_RATE" --max_steps "$steps" --save_every_steps "$steps" --log_every_steps 5 \
  --out "$tmp/run" > "$tmp/train.log"

pairs=$(grep -c . "$world/splits/train_files.txt")
cpu=$(bash benchmarks/cpu_model.sh)
commit=$(git rev-parse --short=12 HEAD 2>/dev/null || echo unknown)
# log.csv: images_per_s is the mean over the logged interval; a step is BATCH images. Rows 1-2
# (step 1 and the first interval) hold the start-up; mawk has no sort, so sort(1) orders.
awk -F, -v batch="$BATCH" 'NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i; next }
  NR > 3 { print batch / $(col["images_per_s"]) }' "$tmp/run/log.csv" | sort -g > "$tmp/steps.txt"
awk -v batch="$BATCH" -v pairs="$pairs" -v cpu="$cpu" -v commit="$commit" -v steps="$steps" '
  { t[++n] = $1 }
  END {
    if (n == 0) { print "paper_net_cost: too few logged intervals" > "/dev/stderr"; exit 1 }
    median = (n % 2) ? t[(n + 1) / 2] : (t[n / 2] + t[n / 2 + 1]) / 2
    per_epoch = int(pairs / batch); run_steps = 10 * per_epoch   # train drops the last partial batch
    printf "# The paper net: what its study runs would cost\n\n"
    printf "Made by `bash experiments/study/paper_net_cost.sh experiments/study/full.conf %d` at commit %s on %s, alone on the machine.\n\n", steps, commit, cpu
    printf "`train --net paper --input_width 512 --input_height 256 --batch_size %d --loss zncc --threads 2` (ConfidenceNet trained too), %d steps on the default world, logged every 5 steps:\n\n", batch, steps
    printf "| quantity | value |\n|---|---:|\n"
    printf "| median step (s), over %d logged intervals after the first | %.3f |\n", n, median
    printf "| steps of 10 epochs (%d pairs, %d steps per epoch) | %d |\n", pairs, per_epoch, run_steps
    printf "| one run of 10 epochs (h) | %.2f |\n", run_steps * median / 3600
    printf "| `zncc` and `l1`, 1 seed each, one after the other (h) | %.2f |\n", 2 * run_steps * median / 3600
  }' "$tmp/steps.txt" > "$OUT/paper_net_cost.md"
cat "$OUT/paper_net_cost.md"
