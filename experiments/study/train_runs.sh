#!/usr/bin/env bash
# Study stage 1: the worlds and the training runs of the .conf's RUNS_FILE (default
# experiments/study/runs.txt), each into $OUT/runs/<name>/.
# Resumable: a run with a 'done' marker of the .conf's STEPS and a checkpoint is skipped, a
# run with a checkpoint of the same budget continues with --resume, so rerunning after an
# interruption loses at most SAVE_EVERY steps per run.
#   bash experiments/study/train_runs.sh experiments/study/full.conf [NAME...]
# With NAMEs only those runs. Several queues may run side by side (study.sh starts two, one
# training thread each: on 2 cores that is as fast as one run on 2 threads and, unlike
# OpenMP's barriers, does not collapse when anything else takes a core): each run is
# claimed with a lock, so a queue skips the run another queue is training and takes the next.
# Checkpoints stay in $OUT/runs/<name>/checkpoints/ (git-ignored).
set -euo pipefail
cd "$(dirname "$0")/../.."
conf=$1; shift
source "$conf"
only=("$@")
source experiments/study/run_markers.sh
bin=build/experiments

source experiments/synthesize_kitti/make_world.sh

# One line per (resumed) piece of a run, written as it starts (a piece that a session's end
# kills keeps its line): the commit, how many files of what the step computes differed from
# it (0: a clean tree), the train binary's hash (the same hash: the same code, whatever the
# commit), the CPU and the threads.
provenance() {  # run_dir
  local commit tree binary cpu
  commit=$(git rev-parse --short=12 HEAD 2>/dev/null || echo unknown)
  tree=$(git status --porcelain -- src cost_functions experiments/train CMakeLists.txt 2>/dev/null | wc -l)
  binary=$(sha256sum "$bin/train" | cut -c1-16)
  cpu=$(bash benchmarks/cpu_model.sh 2>/dev/null | head -n 1 || echo unknown)
  [[ -f $1/provenance.tsv ]] ||
    printf 'commit\tchanged_source_files\ttrain_sha256\tcpu\tthreads\tstarted\n' > "$1/provenance.tsv"
  printf '%s\t%s\t%s\t%s\t%s\t%s\n' "$commit" "$tree" "$binary" "$cpu" "$THREADS" "$(date -u +%FT%TZ)" \
    >> "$1/provenance.tsv"
}

# wall_seconds: a line per piece, "seconds start" (start as in provenance.tsv). A piece that a
# kill ended (a session's end, a clean stop) has no line; when its run resumes, it is timed
# from its start to the last write of log.csv, which is at most LOG_EVERY steps before the kill.
# (Lines of a bare number are from before pieces carried their start; a piece without a line
# before that stays untimed, and the report marks the run's wall time as a lower bound.)
time_killed_piece() {  # run_dir
  local run=$1 started
  [[ -f $run/provenance.tsv && -f $run/log.csv ]] || return 0
  started=$(tail -n 1 "$run/provenance.tsv" | cut -f6)
  [[ $started == started ]] && return 0
  if [[ ! -f $run/wall_seconds ]] || ! grep -q " $started\$" "$run/wall_seconds"; then
    echo "$(( $(stat -c %Y "$run/log.csv") - $(date -d "$started" +%s) )) $started" >> "$run/wall_seconds"
  fi
}

# A run is trained when its done marker holds the .conf's STEPS and either its checkpoint is
# there or its evaluation at that budget is (evaluate_runs.sh's eval/<name>/evaluated, which
# train_one writes as soon as the run finishes): a fresh clone keeps the committed, evaluated
# runs and trains only the others. The budget a run was started with is in its 'budget' file; a run started with
# another budget (or before the file existed) is trained again from step 0, because the
# paper's schedule decays the learning rate at half of the steps: resuming it with a larger
# --max_steps would not be the schedule of a run of that budget.
trained() {  # run_dir
  [[ -f $1/done && $(cat "$1/done") == "$STEPS" ]] && { [[ -f $1/checkpoints/latest.ckpt ]] || evaluated "$OUT" "$(basename "$1")"; }
}
same_budget() { [[ -f $1/budget && $(cat "$1/budget") == "$STEPS" ]]; }

train_one() {  # name loss world seed
  local name=$1 loss=$2 world=$3 seed=$4 out=$OUT/runs/$1
  if trained "$out" && evaluated "$OUT" "$name"; then echo "== $name: done, skipped"; return; fi
  exec {claim}> "$OUT/runs/$name.lock"
  if ! flock -n "$claim"; then echo "== $name: another queue trains it, skipped"; return; fi
  if trained "$out"; then  # trained, and its evaluation was interrupted
    evaluated "$OUT" "$name" || bash experiments/study/evaluate_runs.sh "$conf" "$name"
    flock -u "$claim"; return
  fi
  local args=(--data_path "$world" --filenames_file "$world/splits/train_files.txt"
              --val_filenames_file "$world/splits/val_files.txt" --loss "$loss" --net "$NET"
              --input_width "$INPUT_WIDTH" --input_height "$INPUT_HEIGHT" --batch_size "$BATCH"
              --seed "$seed" --threads "$THREADS" --learning_rate "$LEARNING_RATE" --max_steps "$STEPS" --save_every_steps "$SAVE_EVERY"
              --val_every_steps "$VAL_EVERY" --log_every_steps "$LOG_EVERY" --out "$out"
              ${TRAIN_FLAGS[@]+"${TRAIN_FLAGS[@]}"}  # the .conf's extra flags of every run (bf16.conf)
              --keep_every_steps "${KEEP_EVERY:-0}")  # checkpoints kept at several budgets (depth_hints_supervised_long.conf)
  if [[ -f $out/checkpoints/latest.ckpt ]] && same_budget "$out"; then
    echo "== $name: resuming"; args+=(--resume)
    time_killed_piece "$out"
  else
    [[ -d $out ]] && echo "== $name: was started with $(cat "$out/budget" 2>/dev/null || echo another number of) steps, not $STEPS: training again from step 0"
    rm -rf "$out"; mkdir -p "$out"
    echo "$STEPS" > "$out/budget"
  fi
  local start=$(date +%s) status=0
  provenance "$out"
  "$bin/train" "${args[@]}" || status=$?
  echo "$(( $(date +%s) - start )) $(tail -n 1 "$out/provenance.tsv" | cut -f6)" >> "$out/wall_seconds"
  [[ $status -eq 0 ]] || { echo "== $name: train failed ($status)" >&2; exit "$status"; }
  echo "$STEPS" > "$out/done"
  # Evaluated now, so that a session's end or a new machine loses no finished run.
  bash experiments/study/evaluate_runs.sh "$conf" "$name"
  flock -u "$claim"
}

untrained() {  # the reference point: --max_steps 0 with seed 1, the same net
  local out=$OUT/runs/untrained
  mkdir -p "$OUT/runs"
  exec {lock}> "$OUT/runs/untrained.lock"
  flock "$lock"
  if [[ -f $out/done && -f $out/checkpoints/latest.ckpt ]]; then flock -u "$lock"; return; fi
  rm -rf "$out"
  "$bin/train" --data_path "$WORLD_DEFAULT" --filenames_file "$WORLD_DEFAULT/splits/train_files.txt" \
    --net "$NET" --input_width "$INPUT_WIDTH" --input_height "$INPUT_HEIGHT" --batch_size "$BATCH" \
    --seed 1 --learning_rate "$LEARNING_RATE" --max_steps 0 --threads "$THREADS" --out "$out"
  touch "$out/done"
  flock -u "$lock"
}

mkdir -p "$OUT/runs"
make_world "$WORLD_DEFAULT" "$THREADS" "${WORLD_FLAGS[@]}"
untrained
while read -r name loss world seed; do
  [[ -z $name || $name == \#* ]] && continue
  if [[ ${#only[@]} -gt 0 && ! " ${only[*]} " == *" $name "* ]]; then continue; fi
  case $world in
    default) dir=$WORLD_DEFAULT ;;
    camera) make_world "$WORLD_CAMERA" "$THREADS" "${WORLD_FLAGS[@]}" "${CAMERA_EFFECTS[@]}"; dir=$WORLD_CAMERA ;;
    *) echo "runs.txt: unknown world '$world'" >&2; exit 1 ;;
  esac
  train_one "$name" "$loss" "$dir" "$seed"
done < "${RUNS_FILE:-experiments/study/runs.txt}"
echo "== training runs complete: $OUT/runs"
