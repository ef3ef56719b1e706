#!/usr/bin/env bash
# Our CPU trainer against PyTorch, like for like, measured alternately in one run. The peer is
# the project's PyTorch twin (python/zdepth/bench.py: zdepth.model and zdepth.loss, the step
# whose gradient python/tests checks against ours); a second peer with the same command line,
# by default the earlier one (../shared/bench/depthnet_torch.py relative to the repository
# root, same architecture, its own loss code), is measured beside it when its file is there,
# so that the change of reference is visible in one table. The rows:
#   forward_512x256_b1       DepthNet inference, batch 1                 (peer: fwd)
#   forward_conf_512x256_b1  DepthNet + ConfidenceNet inference, batch 1 (peer: fwdc)
#   network_512x256_b4       DepthNet fwd + bwd of the mean + Adam       (peer: train --loss mean)
#   step_512x256_b4          full training step: both networks, Eq. 2 at 4 scales and both
#                            views, Eq. 9, Adam on both                  (peer: train --loss paper --with-conf)
#   step_256x128_b4          the same at 256 x 128
# Every program runs under the same allocator environment, the earlier peer's best (its
# README). Each round runs every configuration once per program, one process per measurement
# (so peak RSS belongs to it), each reporting the median of its timed steps; the figures are
# the medians over the rounds. Prints the ratios ours / twin (and ours / other peer) and writes
# results/benchmarks/trainer.json (and trainer_runs.json with every run and the load).
#
#   benchmarks/compare_pytorch.sh [rounds]      (default 5; needs python3-torch: scripts/setup.sh)
#   PEER=/path/to/peer.py benchmarks/compare_pytorch.sh    another second peer
#   PEER=none benchmarks/compare_pytorch.sh                the twin alone
set -euo pipefail
cd "$(dirname "$0")/.."

rounds=${1:-5}
ours=build/benchmarks/trainer_benchmark
python=/usr/bin/python3
twin=("$python" -m zdepth.bench)
export PYTHONPATH=python${PYTHONPATH:+:$PYTHONPATH}
other=${PEER:-../shared/bench/depthnet_torch.py}
if [[ $other == none ]]; then
  other=""
elif [[ ! -f $other ]]; then
  [[ -n ${PEER:-} ]] && { echo "compare_pytorch.sh: PEER '$other' does not exist" >&2; exit 1; }
  echo "compare_pytorch.sh: no second peer ($other is not there): the twin alone"
  other=""
fi
if ! "$python" -c "import torch" 2>/dev/null; then
  echo "compare_pytorch.sh: $python cannot import torch; install it with scripts/setup.sh" >&2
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
    line=$(env "${alloc_env[@]}" "${twin[@]}" $peer_args --threads 2 | tail -n 1)
    echo "{\"round\": $r, \"config\": \"$name\", \"who\": \"twin\", \"load1\": $load, \"result\": $line}" >>"$runs"
    echo "  round $r $name twin: $(echo "$line" | "$python" -c 'import json,sys; d=json.load(sys.stdin); print(d["median_s"], "s, other cores busy", d["other_cores"])')"
    [[ -n $other ]] || continue
    load=$(cut -d' ' -f1 /proc/loadavg)
    # shellcheck disable=SC2086
    line=$(env "${alloc_env[@]}" "$python" "$other" $peer_args --threads 2 | tail -n 1)
    echo "{\"round\": $r, \"config\": \"$name\", \"who\": \"other\", \"load1\": $load, \"result\": $line}" >>"$runs"
    echo "  round $r $name other peer: $(echo "$line" | "$python" -c 'import json,sys; d=json.load(sys.stdin); print(d["median_s"], "s, other cores busy", d["other_cores"])')"
  done
done
echo "compare_pytorch.sh: load after: $(cut -d' ' -f1-3 /proc/loadavg)"

mkdir -p results/benchmarks
"$python" - "$runs" "$names" "$cpu_model" "$peak" "$other" <<'PY'
import json, statistics, sys
runs = [json.loads(l) for l in open(sys.argv[1])]
names, other = sys.argv[2].split(), sys.argv[5]
peers = ["twin"] + (["other"] if other else [])
out = {"cpu_model": sys.argv[3], "fma_peak": json.loads(sys.argv[4]),
       "peers": {"twin": "python3 -m zdepth.bench (python/zdepth)", **({"other": other} if other else {})},
       "allocator_env_all_programs": "MALLOC_MMAP_THRESHOLD_=4294967296 MALLOC_TRIM_THRESHOLD_=68719476736 MALLOC_TOP_PAD_=1073741824",
       "rounds": max(r["round"] for r in runs)}
def medians(name, who):
    return [r["result"]["median_s"] for r in runs if r["config"] == name and r["who"] == who]
table = []
for name in names:
    ours = medians(name, "ours")
    row = {"ours_s": round(statistics.median(ours), 4)}
    for who in peers:
        theirs = medians(name, who)
        row[who + "_s"] = round(statistics.median(theirs), 4)
        row["ratio_" + who] = round(statistics.median(ours) / statistics.median(theirs), 3)
        row["ratio_" + who + "_per_round"] = [round(a / b, 3) for a, b in zip(ours, theirs)]
    out[name] = row
    table.append((name, row))
big = "step_512x256_b4"
out["peak_rss_mb"] = {who: max(r["result"]["peak_rss_MB"] for r in runs if r["config"] == big and r["who"] == who)
                      for who in ["ours"] + peers}
json.dump(out, open("results/benchmarks/trainer.json", "w"), indent=2)
json.dump(runs, open("results/benchmarks/trainer_runs.json", "w"), indent=1)
header = "%-24s %9s" % ("config", "ours_s") + "".join(" %9s %12s" % (w + "_s", "ours/" + w) for w in peers)
print(header)
for name, row in table:
    print("%-24s %9.4f" % (name, row["ours_s"]) +
          "".join(" %9.4f %12.3f" % (row[w + "_s"], row["ratio_" + w]) for w in peers))
print("peak RSS (512x256 b4 step), MB: " + ", ".join("%s %.0f" % kv for kv in out["peak_rss_mb"].items()))
print("wrote results/benchmarks/trainer.json, results/benchmarks/trainer_runs.json")
PY
