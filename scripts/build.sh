#!/usr/bin/env bash
# Configures and builds one tree.
#   scripts/build.sh            Release tree in build/
#   scripts/build.sh sanitize   ASan + UBSan tree in build-sanitize/
set -euo pipefail
cd "$(dirname "$0")/.."

jobs=$(nproc)
case "${1:-release}" in
  release)
    cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
    cmake --build build -j "$jobs"
    ;;
  sanitize)
    # Without MPI: this tree is also the check that the project builds and trains without it
    # (ZDEPTH_MPI=OFF); OpenMPI's own allocations would otherwise fill LeakSanitizer's report.
    cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DZDEPTH_SANITIZE=ON \
          -DZDEPTH_BUILD_BENCHMARKS=OFF -DZDEPTH_MPI=OFF >/dev/null
    cmake --build build-sanitize -j "$jobs"
    ;;
  *)
    echo "usage: scripts/build.sh [release|sanitize]" >&2
    exit 2
    ;;
esac
