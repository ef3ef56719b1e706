#!/usr/bin/env bash
# The bf16 convolutions against fp32 (issue 28, item 4; src/nn/conv_precision.h): the same
# trainer_benchmark configurations with --precision fp32 and --precision bf16, alternately
# in one run (one process per measurement, each reporting the median of its timed steps),
# 2 threads, the allocator settings of compare_pytorch.sh. The rows: the full training step
# of the paper net at 512x256 and of the study's half net at 256x128, both batch 4, and the
# network alone (DepthNet forward + backward + Adam) at 512x256. The figure is bf16 / fp32
# of the medians over the rounds. Writes results/benchmarks/bf16.json (and bf16_runs.json).
#
#   benchmarks/bf16_speed.sh [rounds]      (default 3)
set -euo pipefail
cd "$(dirname "$0")/.."

rounds=${1:-3}
ours=build/benchmarks/trainer_benchmark
python=/usr/bin/python3
[[ "$rounds" =~ ^[1-9][0-9]*$ ]] || { echo "bf16_speed.sh: rounds must be a positive integer, got '$rounds'" >&2; exit 2; }
[[ -x $ours ]] || { echo "bf16_speed.sh: $ours not built; run scripts/build.sh" >&2; exit 1; }
alloc_env=(MALLOC_MMAP_THRESHOLD_=4294967296 MALLOC_TRIM_THRESHOLD_=68719476736 MALLOC_TOP_PAD_=1073741824)
configs=(
  "step_paper_512x256_b4|--mode step --net paper --height 256 --width 512 --batch 4 --warm 2 --reps 5"
  "network_paper_512x256_b4|--mode train --net paper --height 256 --width 512 --batch 4 --warm 2 --reps 5"
  "step_half_256x128_b4|--mode step --net half --height 128 --width 256 --batch 4 --warm 3 --reps 15"
)
cpu_model=$(benchmarks/cpu_model.sh)
echo "bf16_speed.sh: CPU '$cpu_model', $rounds rounds"
runs=$(mktemp)
trap 'rm -f "$runs"' EXIT
for ((r = 1; r <= rounds; ++r)); do
  for entry in "${configs[@]}"; do
    IFS='|' read -r name args <<<"$entry"
    for precision in fp32 bf16; do
      # shellcheck disable=SC2086
      line=$(env "${alloc_env[@]}" "$ours" $args --precision "$precision" --threads 2 | head -n 1)
      echo "{\"round\": $r, \"config\": \"$name\", \"precision\": \"$precision\", \"result\": $line}" >>"$runs"
      echo "  round $r $name $precision: $(echo "$line" | "$python" -c 'import json,sys; d=json.load(sys.stdin); print(d["median_s"], "s")')"
    done
  done
done
mkdir -p results/benchmarks
"$python" - "$runs" "$cpu_model" <<'PY'
import json, statistics, sys
runs = [json.loads(l) for l in open(sys.argv[1])]
out = {"cpu_model": sys.argv[2], "rounds": max(r["round"] for r in runs),
       "bf16_native": runs[0]["result"]["bf16_native"],
       "allocator_env_both": "MALLOC_MMAP_THRESHOLD_=4294967296 MALLOC_TRIM_THRESHOLD_=68719476736 MALLOC_TOP_PAD_=1073741824"}
print("%-26s %9s %9s %11s" % ("config", "fp32_s", "bf16_s", "bf16/fp32"))
for name in dict.fromkeys(r["config"] for r in runs):
    t = {p: [r["result"]["median_s"] for r in runs if r["config"] == name and r["precision"] == p] for p in ("fp32", "bf16")}
    row = {"fp32_s": round(statistics.median(t["fp32"]), 4), "bf16_s": round(statistics.median(t["bf16"]), 4),
           "ratio": round(statistics.median(t["bf16"]) / statistics.median(t["fp32"]), 3),
           "ratio_per_round": [round(b / a, 3) for a, b in zip(t["fp32"], t["bf16"])]}
    out[name] = row
    print("%-26s %9.4f %9.4f %11.3f" % (name, row["fp32_s"], row["bf16_s"], row["ratio"]))
json.dump(out, open("results/benchmarks/bf16.json", "w"), indent=2)
json.dump(runs, open("results/benchmarks/bf16_runs.json", "w"), indent=1)
print("wrote results/benchmarks/bf16.json, results/benchmarks/bf16_runs.json")
PY
