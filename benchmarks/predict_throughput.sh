#!/usr/bin/env bash
# End-to-end `predict` throughput of the paper's networks at 512x256 on the synthetic KITTI
# test frames: decode, resize, DepthNet + ConfidenceNet on each image and its mirror,
# post-processing, writing every output (the .npy arrays and the per-image PNGs). The
# weights are an untrained paper-size checkpoint (`train --max_steps 0`): the time does not
# depend on their values. Writes results/benchmarks/predict.json.
#
#   benchmarks/predict_throughput.sh [frames]      (default 40; needs data/synthetic_kitti,
#                                                   made by experiments/synthesize_kitti/run.sh)
set -euo pipefail
cd "$(dirname "$0")/.."

frames=${1:-40}
data=data/synthetic_kitti
[[ "$frames" =~ ^[1-9][0-9]*$ ]] || { echo "predict_throughput.sh: frames must be a positive integer, got '$frames'" >&2; exit 2; }
[[ -f "$data/splits/test_files.txt" ]] || { echo "predict_throughput.sh: $data/splits/test_files.txt missing (experiments/synthesize_kitti/run.sh)" >&2; exit 1; }
for p in build/experiments/train build/experiments/predict; do
  [[ -x "$p" ]] || { echo "predict_throughput.sh: $p not built; run scripts/build.sh" >&2; exit 1; }
done

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
head -n "$frames" "$data/splits/test_files.txt" >"$work/frames.txt"
build/experiments/train --data_path "$data" --filenames_file "$data/splits/train_files.txt" --net paper \
  --input_width 512 --input_height 256 --max_steps 0 --out "$work/run" >"$work/train.log" 2>&1
cpu_model=$(benchmarks/cpu_model.sh)
start=$(date +%s.%N)
build/experiments/predict --checkpoint "$work/run/checkpoints/latest.ckpt" --data_path "$data" \
  --filenames_file "$work/frames.txt" --kitti_calibration --threads 2 --out "$work/pred" >"$work/predict.log" 2>&1
end=$(date +%s.%N)
count=$(wc -l <"$work/frames.txt")
mkdir -p results/benchmarks
/usr/bin/python3 - "$start" "$end" "$count" "$cpu_model" <<'PY'
import json, sys
start, end, n, cpu = float(sys.argv[1]), float(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
out = {"cpu_model": cpu, "net": "paper", "size": "512x256", "threads": 2, "frames": n,
       "wall_s": round(end - start, 2), "images_per_s": round(n / (end - start), 3),
       "what": "predict end to end: decode, resize, DepthNet + ConfidenceNet on image and mirror, "
               "post-processing, .npy and per-image PNGs written"}
json.dump(out, open("results/benchmarks/predict.json", "w"), indent=1)
print(json.dumps(out))
PY
