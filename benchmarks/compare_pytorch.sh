#!/usr/bin/env bash
# Our CPU trainer against the PyTorch peer (../shared/bench/depthnet_torch.py, same
# architecture, oneDNN AVX-512 kernels), like for like as the peer's README pairs them,
# measured alternately in one run:
#   forward_512x256_b1       DepthNet inference, batch 1                 (peer: fwd)
#   forward_conf_512x256_b1  DepthNet + ConfidenceNet inference, batch 1 (peer: fwdc)
#   network_512x256_b4       DepthNet fwd + bwd of the mean + Adam       (peer: train --loss mean)
#   step_512x256_b4          full training step: both networks, Eq. 2 at 4 scales and both
#                            views, Eq. 9, Adam on both                  (peer: train --loss paper --with-conf)
#   step_256x128_b4          the same at 256 x 128
# Both sides run under the same allocator environment, the peer's best (its README).
# Each round runs every configuration once for us and once for the peer, one process per
# measurement (so peak RSS belongs to it), each reporting the median of its timed steps; the
# figures are the medians over the rounds. Prints the ratios ours / peer and writes
# results/benchmarks/trainer.json (and trainer_runs.json with every run and the load).
#
#   benchmarks/compare_pytorch.sh [rounds]      (default 5; needs python3-torch:
#                                                 scripts/setup.sh --bench)
# The peer is ../shared/bench/depthnet_torch.py relative to the repository root (the shared
# material beside the clone); PEER=/path/to/depthnet_torch.py points at another copy.
set -euo pipefail
cd "$(dirname "$0")/.."

rounds=${1:-5}
peer=${PEER:-../shared/bench/depthnet_torch.py}
ours=build/benchmarks/trainer_benchmark
python=/usr/bin/python3

if [[ ! -f "$peer" ]]; then
  echo "compare_pytorch.sh: the PyTorch peer '$peer' is missing (set PEER=/path/to/depthnet_torch.py)" >&2
  exit 1
fi
if ! "$python" -c "import torch" 2>/dev/null; then
  echo "compare_pytorch.sh: $python cannot import torch; install it with scripts/setup.sh --bench" >&2
  exit 1
fi
if [[ ! -x "$ours" ]]; then
  echo "compare_pytorch.sh: $ours not built; run scripts/build.sh" >&2
  exit 1
fi
if ! [[ "$rounds" =~ ^[1-9][0-9]*$ ]]; then
  echo "compare_pytorch.sh: rounds must be a positive integer, got '$rounds'" >&2
  exit 2
fi

# The peer's best allocator settings (its README: about 4x faster for batch 4 at 512 x 256),
# applied to both programs.
alloc_env=(MALLOC_MMAP_THRESHOLD_=4294967296 MALLOC_TRIM_THRESHOLD_=68719476736 MALLOC_TOP_PAD_=1073741824)

configs=(
  "forward_512x256_b1|--mode fwd --height 256 --width 512 --batch 1 --warm 3 --reps 9|fwd --h 256 --w 512 --batch 1 --warm 3 --reps 9"
  "forward_conf_512x256_b1|--mode fwdc --height 256 --width 512 --batch 1 --warm 3 --reps 9|fwdc --h 256 --w 512 --batch 1 --warm 3 --reps 9"
  "network_512x256_b4|--mode train --height 256 --width 512 --batch 4 --warm 2 --reps 5|train --h 256 --w 512 --batch 4 --loss mean --warm 2 --reps 5"
  "step_512x256_b4|--mode step --height 256 --width 512 --batch 4 --warm 2 --reps 5|train --h 256 --w 512 --batch 4 --loss paper --with-conf --warm 2 --reps 5"
  "step_256x128_b4|--mode step --height 128 --width 256 --batch 4 --warm 2 --reps 7|train --h 128 --w 256 --batch 4 --loss paper --with-conf --warm 2 --reps 7"
)
names="forward_512x256_b1 forward_conf_512x256_b1 network_512x256_b4 step_512x256_b4 step_256x128_b4"

cpu_model=$(benchmarks/cpu_model.sh)
peak=$(OMP_PROC_BIND=true build/benchmarks/fma_peak_benchmark --threads 2 --seconds 2)  # pinned: unpinned threads can share a core
echo "compare_pytorch.sh: CPU '$cpu_model', FMA peak: $peak"

runs=$(mktemp)
trap 'rm -f "$runs"' EXIT
echo "compare_pytorch.sh: $rounds rounds, load before: $(cut -d' ' -f1-3 /proc/loadavg)"
for ((r = 1; r <= rounds; ++r)); do
  for entry in "${configs[@]}"; do
    IFS='|' read -r name our_args peer_args <<<"$entry"
    load=$(cut -d' ' -f1 /proc/loadavg)
    # shellcheck disable=SC2086
    line=$(env "${alloc_env[@]}" "$ours" $our_args --threads 2)
    echo "{\"round\": $r, \"config\": \"$name\", \"who\": \"ours\", \"load1\": $load, \"result\": $line}" >>"$runs"
    echo "  round $r $name ours: $(echo "$line" | "$python" -c 'import json,sys; d=json.load(sys.stdin); print(d["median_s"], "s, other cores busy", d["other_cores"])')"
    load=$(cut -d' ' -f1 /proc/loadavg)
    # shellcheck disable=SC2086
    line=$(env "${alloc_env[@]}" "$python" "$peer" $peer_args --threads 2 | tail -n 1)
    echo "{\"round\": $r, \"config\": \"$name\", \"who\": \"peer\", \"load1\": $load, \"result\": $line}" >>"$runs"
    echo "  round $r $name peer: $(echo "$line" | "$python" -c 'import json,sys; d=json.load(sys.stdin); print(d["median_s"], "s, other cores busy", d["other_cores"])')"
  done
done
echo "compare_pytorch.sh: load after: $(cut -d' ' -f1-3 /proc/loadavg)"

mkdir -p results/benchmarks
"$python" - "$runs" "$names" "$cpu_model" "$peak" <<'PY'
import json, statistics, sys
runs = [json.loads(l) for l in open(sys.argv[1])]
names = sys.argv[2].split()
out, table = {"cpu_model": sys.argv[3], "fma_peak": json.loads(sys.argv[4]),
              "allocator_env_both_sides": "MALLOC_MMAP_THRESHOLD_=4294967296 MALLOC_TRIM_THRESHOLD_=68719476736 MALLOC_TOP_PAD_=1073741824",
              "rounds": max(r["round"] for r in runs)}, []
for name in names:
    ours = [r["result"]["median_s"] for r in runs if r["config"] == name and r["who"] == "ours"]
    peer = [r["result"]["median_s"] for r in runs if r["config"] == name and r["who"] == "peer"]
    o, p = statistics.median(ours), statistics.median(peer)
    per_round = [round(a / b, 3) for a, b in zip(ours, peer)]
    out[name] = {"ours_s": round(o, 4), "peer_s": round(p, 4), "ratio": round(o / p, 3), "ratio_per_round": per_round}
    table.append((name, o, p, o / p))
big = "step_512x256_b4"
out["peak_rss_mb"] = {
    "ours": max(r["result"]["peak_rss_MB"] for r in runs if r["config"] == big and r["who"] == "ours"),
    "peer": max(r["result"]["peak_rss_MB"] for r in runs if r["config"] == big and r["who"] == "peer"),
}
json.dump(out, open("results/benchmarks/trainer.json", "w"), indent=2)
json.dump(runs, open("results/benchmarks/trainer_runs.json", "w"), indent=1)
print("%-20s %10s %10s %8s" % ("config", "ours_s", "peer_s", "ratio"))
for name, o, p, q in table:
    print("%-20s %10.4f %10.4f %8.3f" % (name, o, p, q))
print("peak RSS (512x256 b4 step): ours %.0f MB, peer %.0f MB" % (out["peak_rss_mb"]["ours"], out["peak_rss_mb"]["peer"]))
print("wrote results/benchmarks/trainer.json, results/benchmarks/trainer_runs.json")
PY
