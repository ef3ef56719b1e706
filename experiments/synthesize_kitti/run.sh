#!/usr/bin/env bash
# Generates the default synthetic KITTI world into data/synthetic_kitti/ when it is absent
# (scripts/reproduce.sh runs this before the experiments that read the world), then draws
# results/synthetic_kitti/frames.png from it. A complete world is marked by its README.md,
# written last; a partial one (an interrupted run) is regenerated from scratch.
# Run from the repository root after the Release build.
set -euo pipefail
cd "$(dirname "$0")/../.."

source experiments/synthesize_kitti/make_world.sh
world=data/synthetic_kitti
make_world "$world" 0   # 0: all cores
build/experiments/synthesize_kitti --out "$world" --figure results/synthetic_kitti/frames.png
