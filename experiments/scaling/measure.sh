#!/usr/bin/env bash
# Issue 14, measured here: the same training steps as 1 process x 2 OpenMP threads and as
# 2 MPI ranks x 1 thread (global batch 4 both ways), their mean step time and, for the ranks,
# the time a step waits for communication. Writes results/scaling/measured.json and
# measured.md; experiments/scaling/run.sh then models larger jobs from it.
#   bash experiments/scaling/measure.sh [WORLD] [NET] [STEPS]
set -euo pipefail
cd "$(dirname "$0")/../.."
world=${1:-}
net=${2:-half}
steps=${3:-20}
out=results/scaling
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
if [[ -z $world ]]; then
  # The default: the quick study's small world (quick.conf), made here when absent, so that
  # scripts/reproduce.sh --experiments needs no earlier --smoke.
  source experiments/study/quick.conf
  source experiments/synthesize_kitti/make_world.sh
  world=$WORLD_DEFAULT
  make_world "$world" 2 "${WORLD_FLAGS[@]}"
fi
[[ -f $world/splits/train_files.txt ]] || { echo "measure.sh: no world at '$world' (make one with synthesize_kitti)" >&2; exit 1; }
command -v mpirun > /dev/null || { echo "measure.sh: mpirun not found (scripts/setup.sh installs openmpi-bin)" >&2; exit 1; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl_vader_single_copy_mechanism=none
mkdir -p "$out"
common=(--data_path "$world" --filenames_file "$world/splits/train_files.txt" --net "$net" --input_width 256
        --input_height 128 --max_steps "$steps" --log_every_steps 5 --save_every_steps 100000 --seed 1)

echo "== 1 process x 2 threads, batch 4"
OMP_NUM_THREADS=2 build/experiments/train "${common[@]}" --threads 2 --batch_size 4 --out "$tmp/one" | tee "$tmp/one.log" | tail -n 2
echo "== 2 ranks x 1 thread, batch 2 each"
mpirun -np 2 --oversubscribe -x OMP_NUM_THREADS=1 build/experiments/train "${common[@]}" --threads 1 --batch_size 2 \
  --out "$tmp/two" | tee "$tmp/two.log" | tail -n 2

# "mean step 1.234 s, of which 0.001 s waiting for data[ and 0.123 s waiting for communication (2 ranks)]"
one_step=$(sed -n 's/^mean step \([0-9.]*\) s.*/\1/p' "$tmp/one.log")
two_step=$(sed -n 's/^mean step \([0-9.]*\) s.*/\1/p' "$tmp/two.log")
two_comm=$(sed -n 's/.* and \([0-9.]*\) s waiting for communication.*/\1/p' "$tmp/two.log")
[[ -n $one_step && -n $two_step && -n $two_comm ]] || { echo "measure.sh: no step times in the logs ($tmp)" >&2; exit 1; }
cpu=$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -n 1)
cat > "$out/measured.json" << JSON
{"cpu": "$cpu", "net": "$net", "input": "256x128", "global_batch": 4, "steps": $steps,
 "one_process_two_threads": {"step_s": $one_step},
 "two_ranks_one_thread": {"step_s": $two_step, "comm_wait_s": $two_comm}}
JSON
cat > "$out/measured.md" << MD
# Measured: 1 process x 2 threads against 2 MPI ranks x 1 thread

\`bash experiments/scaling/measure.sh $world $net $steps\` on $cpu (2 cores): the $net net at
256x128, global batch 4, $steps steps each; the mean step over all steps (\`train\`'s last line).

| configuration | step s | communication wait s | share |
|---|---:|---:|---:|
| 1 process x 2 threads, batch 4 | $one_step | - | - |
| 2 ranks x 1 thread, batch 2 each | $two_step | $two_comm | $(awk -v c="$two_comm" -v s="$two_step" 'BEGIN{printf "%.1f %%", 100*c/s}') |

The communication wait is what a step spends in collectives after its backward (the buckets
the backward did not hide) plus the losses' allreduce; on one machine the ranks share memory,
so it is mostly the two ranks waiting for each other (load imbalance), not bandwidth.
MD
cat "$out/measured.md"
