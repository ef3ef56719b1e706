#!/usr/bin/env bash
# Per-layer roofline of DepthNet's convolutions, ours against the PyTorch peer's oneDNN, each
# pass separately (forward, backward-data, backward-weights), against the machine's fp32 FMA
# peak measured in the same run:
#   ours  build/benchmarks/layer_passes_benchmark (each layer's passes timed alone)
#   peer  one `train --loss mean` step of ../shared/bench/depthnet_torch.py under
#         ONEDNN_VERBOSE=1, whose log gives every convolution primitive's execution time
# Both at 512x256, batch 4, 2 threads, under the peer's allocator settings. Writes
# results/benchmarks/roofline.json and roofline.md.
#
#   benchmarks/roofline.sh        (needs python3-torch: scripts/setup.sh)
set -euo pipefail
cd "$(dirname "$0")/.."

peer=${PEER:-../shared/bench/depthnet_torch.py}
ours=build/benchmarks/layer_passes_benchmark
python=/usr/bin/python3
[[ -f "$peer" ]] || { echo "roofline.sh: the PyTorch peer '$peer' is missing (set PEER=...)" >&2; exit 1; }
"$python" -c "import torch" 2>/dev/null || { echo "roofline.sh: $python cannot import torch (scripts/setup.sh)" >&2; exit 1; }
[[ -x "$ours" ]] || { echo "roofline.sh: $ours not built; run scripts/build.sh" >&2; exit 1; }

alloc_env=(MALLOC_MMAP_THRESHOLD_=4294967296 MALLOC_TRIM_THRESHOLD_=68719476736 MALLOC_TOP_PAD_=1073741824)
cpu_model=$(benchmarks/cpu_model.sh)
peak=$(OMP_PROC_BIND=true build/benchmarks/fma_peak_benchmark --threads 2 --seconds 2)
echo "roofline.sh: CPU '$cpu_model', FMA peak: $peak"

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "roofline.sh: ours (every layer, 3 passes) ..."
env "${alloc_env[@]}" "$ours" --height 256 --width 512 --batch 4 --threads 2 --reps 3 >"$tmp/ours.jsonl"
echo "roofline.sh: peer (one step under ONEDNN_VERBOSE) ..."
env "${alloc_env[@]}" ONEDNN_VERBOSE=1 DNNL_VERBOSE=1 "$python" "$peer" train --h 256 --w 512 --batch 4 --loss mean \
  --warm 1 --reps 1 --threads 2 >"$tmp/peer.log"

mkdir -p results/benchmarks
"$python" - "$tmp/ours.jsonl" "$tmp/peer.log" "$cpu_model" "$peak" <<'PY'
import json, re, statistics, sys
ours = [json.loads(l) for l in open(sys.argv[1])]
peak = json.loads(sys.argv[4])["fp32_fma_peak_GFLOPs"]
desc = re.compile(r"mb(\d+)_ic(\d+)oc(\d+)_ih(\d+)oh\d+kh(\d+)sh(\d+)\S*?_iw(\d+)")
kinds = {"forward_training": "forward", "backward_data": "backward_data", "backward_weights": "backward_weights"}
peer, reorder_ms = {}, 0.0
for line in open(sys.argv[2]):
    f = line.strip().split(",")
    if len(f) < 6 or f[1] != "exec":
        continue
    if f[3] == "reorder":
        reorder_ms += float(f[-1]) / 2  # two steps logged (warm-up + timed)
        continue
    if f[3] != "convolution" or f[5] not in kinds:
        continue
    m = desc.search(line)
    key = tuple(int(x) for x in m.groups()) + (kinds[f[5]],)  # mb ic oc ih k s iw pass
    peer.setdefault(key, []).append(float(f[-1]))
rows, tot = [], {"ours": {}, "peer": {}}
for l in ours:
    row = {"layer": l["layer"], "shape": "%d->%d %dx%d k%d s%d" % (l["ic"], l["oc"], l["iw"], l["ih"], l["k"], l["s"]),
           "gmac": l["gmac"]}
    for p, ms in (("forward", l["forward_ms"]), ("backward_data", l["backward_data_ms"]),
                  ("backward_weights", l["backward_weights_ms"])):
        key = (l["mb"], l["ic"], l["oc"], l["ih"], l["k"], l["s"], l["iw"], p)
        # the first layer has no dL/din on either side
        if p == "backward_data" and l["layer"] == "enc1a":
            continue
        pm = statistics.median(peer[key]) if key in peer else None
        row[p] = {"ours_ms": round(ms, 3), "peer_ms": None if pm is None else round(pm, 3),
                  "ours_GFLOPs": round(2 * l["gmac"] / ms * 1e3, 1) if ms > 0 else None,
                  "peer_GFLOPs": None if not pm else round(2 * l["gmac"] / pm * 1e3, 1)}
        tot["ours"][p] = tot["ours"].get(p, 0.0) + ms
        if pm is not None:
            tot["peer"][p] = tot["peer"].get(p, 0.0) + pm
    rows.append(row)
out = {"cpu_model": sys.argv[3], "fma_peak": json.loads(sys.argv[4]), "size": "512x256", "batch": 4, "threads": 2,
       "layers": rows, "total_ms": tot, "peer_reorder_ms": round(reorder_ms, 1)}
json.dump(out, open("results/benchmarks/roofline.json", "w"), indent=1)
md = ["# DepthNet convolutions per pass, ours against oneDNN (`benchmarks/roofline.sh`)", "",
      "CPU: %s; fp32 FMA peak %.1f GFLOP/s (2 threads); 512x256, batch 4, 2 threads. GF/s = 2 x MACs / time per pass;"
      " %% = of the peak." % (sys.argv[3], peak), "",
      "| layer | shape (Ci->Co WxH k s) | GMAC | fwd ours | fwd peer | bwd-data ours | bwd-data peer | bwd-weights ours | bwd-weights peer |",
      "|---|---|---|---|---|---|---|---|---|"]
def cell(r, p, who):
    if p not in r or r[p][who + "_GFLOPs"] is None:
        return "-"
    g = r[p][who + "_GFLOPs"]
    return "%.0f (%.0f%%)" % (g, 100 * g / peak)
for r in rows:
    md.append("| %s | %s | %.3f | %s | %s | %s | %s | %s | %s |" % (
        r["layer"], r["shape"], r["gmac"], cell(r, "forward", "ours"), cell(r, "forward", "peer"),
        cell(r, "backward_data", "ours"), cell(r, "backward_data", "peer"),
        cell(r, "backward_weights", "ours"), cell(r, "backward_weights", "peer")))
md.append("")
md.append("Totals (ms): " + ", ".join("%s ours %.0f / peer %.0f" % (p, tot["ours"][p], tot["peer"].get(p, float("nan")))
                                     for p in ("forward", "backward_data", "backward_weights")) +
          "; the peer also spends %.0f ms per step in layout reorders around its convolutions." % reorder_ms)
open("results/benchmarks/roofline.md", "w").write("\n".join(md) + "\n")
print("\n".join(md))
print("wrote results/benchmarks/roofline.json, results/benchmarks/roofline.md")
PY
