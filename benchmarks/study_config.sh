#!/usr/bin/env bash
# The study's training step (experiments/study/full.conf: the `half` net at 256x128, batch 4)
# on this machine: its time with the measured kernel choice and with the fixed rules, at the
# two thread counts the study uses (one run with 2 threads, or two runs side by side with 1
# each), its share of the fp32 FMA peak, and where the time goes (the per-layer table of
# `trainer_benchmark --profile`; what the layers do not cover is the loss, the pyramids and
# Adam). Writes results/benchmarks/study_config.json and study_config_profile.txt.
#
#   benchmarks/study_config.sh [reps]      (default 15 timed steps per process)
set -euo pipefail
cd "$(dirname "$0")/.."

reps=${1:-15}
[[ "$reps" =~ ^[1-9][0-9]*$ ]] || { echo "study_config.sh: reps must be a positive integer, got '$reps'" >&2; exit 2; }
for p in build/benchmarks/trainer_benchmark build/benchmarks/fma_peak_benchmark; do
  [[ -x "$p" ]] || { echo "study_config.sh: $p not built; run scripts/build.sh" >&2; exit 1; }
done
export MALLOC_MMAP_THRESHOLD_=4294967296 MALLOC_TRIM_THRESHOLD_=68719476736 MALLOC_TOP_PAD_=1073741824

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cpu_model=$(benchmarks/cpu_model.sh)
OMP_PROC_BIND=true build/benchmarks/fma_peak_benchmark --threads 2 --seconds 2 >"$work/peak.json"
step=(build/benchmarks/trainer_benchmark --mode step --net half --height 128 --width 256 --batch 4
      --warm 3 --reps "$reps")
for threads in 2 1; do
  for policy in measured rules; do
    echo "study_config.sh: $policy kernels, $threads thread(s)" >&2
    ZDEPTH_CONV_KERNELS=$policy "${step[@]}" --threads "$threads" | head -n 1 >"$work/${policy}_$threads.json"
  done
done
# The profile's own timers cost a little: its table is for shares, the figures above for time.
ZDEPTH_CONV_KERNELS=measured "${step[@]}" --threads 2 --profile >"$work/profile.txt"
mkdir -p results/benchmarks
tail -n +2 "$work/profile.txt" >results/benchmarks/study_config_profile.txt
/usr/bin/python3 - "$work" "$cpu_model" <<'PY'
import json, sys
work, cpu = sys.argv[1], sys.argv[2]
peak = json.loads(open(f"{work}/peak.json").readline())["fp32_fma_peak_GFLOPs"]
out = {"cpu_model": cpu, "fp32_fma_peak_GFLOPs_2_threads": round(peak, 1),
       "step": "trainer_benchmark --mode step --net half --height 128 --width 256 --batch 4",
       "runs": []}
for threads in (2, 1):
    for policy in ("measured", "rules"):
        r = json.loads(open(f"{work}/{policy}_{threads}.json").readline())
        out["runs"].append({"policy": policy, "threads": threads, "median_s": round(r["median_s"], 4),
                            "GFLOPs_per_s": round(r["GFLOPs_per_s"], 1),
                            # the FMA peak scales with the cores used: threads / 2 of the 2-thread peak
                            "share_of_peak": round(r["GFLOPs_per_s"] / (peak * threads / 2), 3),
                            "kernel_tuning_s": round(r["kernel_tuning_s"], 1),
                            "peak_rss_MB": round(r["peak_rss_MB"]), "kernels": r["kernels"]})
# Per-step milliseconds of the layers in the profile, against the profiled step's median.
layers = {"depth": 0.0, "conf": 0.0}
lines = open(f"{work}/profile.txt").read().splitlines()
profiled = json.loads(lines[0])["median_s"] * 1e3
for line in lines[1:]:
    f = line.split()
    if len(f) != 7 or f[0] == "layer":
        continue
    layers["conf" if f[0].startswith("conf.") else "depth"] += float(f[2]) + float(f[3])
out["profile_2_threads_ms"] = {"step": round(profiled, 1), "depthnet_layers": round(layers["depth"], 1),
                               "confidencenet_layers": round(layers["conf"], 1),
                               "rest_loss_pyramids_adam": round(profiled - layers["depth"] - layers["conf"], 1)}
json.dump(out, open("results/benchmarks/study_config.json", "w"), indent=1)
for r in out["runs"]:
    print(f'{r["policy"]:9s} {r["threads"]} thread(s): {r["median_s"]:.4f} s, {r["GFLOPs_per_s"]} GF/s, '
          f'{100 * r["share_of_peak"]:.0f} % of the FMA peak of {r["threads"]} core(s) ({peak * r["threads"] / 2:.0f} GF/s)')
print("profile (ms per step):", out["profile_2_threads_ms"])
print("wrote results/benchmarks/study_config.json, study_config_profile.txt")
PY
