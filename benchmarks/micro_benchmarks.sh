#!/usr/bin/env bash
# The two Google Benchmark micro-benchmarks, into results/benchmarks/ with the CPU named:
#   conv_benchmark         single convolutions with DepthNet's layer shapes, each pass
#                          (one thread: OMP_NUM_THREADS=1, as the benchmark's header asks)
#   stereo_loss_benchmark  the trainer's stereo losses per batch, every term, both
#                          appearance losses (OMP_NUM_THREADS=2)
# Each writes Google Benchmark's JSON (its "context" holds the date, the host and the
# caches); a figure from it is a time on this CPU, to compare within one run, never across
# machines. Run nothing else meanwhile.
#   benchmarks/micro_benchmarks.sh [--benchmark_filter=REGEX]
set -euo pipefail
cd "$(dirname "$0")/.."
for b in conv_benchmark stereo_loss_benchmark; do
  [[ -x build/benchmarks/$b ]] || { echo "micro_benchmarks.sh: build/benchmarks/$b not built (scripts/build.sh)" >&2; exit 1; }
done
cpu=$(bash benchmarks/cpu_model.sh)
echo "micro_benchmarks.sh: $cpu"
mkdir -p results/benchmarks
OMP_NUM_THREADS=1 build/benchmarks/conv_benchmark --benchmark_out=results/benchmarks/conv_benchmark.json \
  --benchmark_out_format=json --benchmark_context=cpu_model="$cpu" "$@"
OMP_NUM_THREADS=2 build/benchmarks/stereo_loss_benchmark --benchmark_out=results/benchmarks/stereo_loss_benchmark.json \
  --benchmark_out_format=json --benchmark_context=cpu_model="$cpu" "$@"
echo "micro_benchmarks.sh: wrote results/benchmarks/{conv_benchmark,stereo_loss_benchmark}.json"
