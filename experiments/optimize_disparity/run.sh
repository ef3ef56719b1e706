#!/usr/bin/env bash
# Regenerates results/optimize_disparity/: the paper's objective (Eq. 2) minimised per image
# with Ceres on the shipped Aloe pair at scale 0.5, against OpenCV's SGBM, SGBM + WLS and BM
# (summary.json, summary.md, pictures, Ceres reports), then one run per design choice with
# that choice switched off or swapped (ablations/, summarised in ablations.md).
# Run from the repository root after the Release build (scripts/reproduce.sh does both).
set -euo pipefail
cd "$(dirname "$0")/../.."

bin=build/experiments/optimize_disparity
out=results/optimize_disparity
rm -rf "$out"
mkdir -p "$out/ablations"

echo "== main run (defaults)"
"$bin" --out "$out"

# name | flags (one choice changed from the defaults)
variants=(
  "discrete_only|--refine=false"
  "no_occlusion_fill|--fill_occlusions=false"
  "no_propagation|--propagation_sweeps=0"
  "pixel_unit|--disparity_unit=pixel"
  "lbfgs_levels_3_2|--finest_refined_level=2"
  "lm_levels_3_2|--solver=lm --finest_refined_level=2"
  "iterations_100|--max_iterations=100"
)
for v in "${variants[@]}"; do
  name=${v%%|*}
  flags=${v#*|}
  echo "== ablation $name: $flags"
  # shellcheck disable=SC2086
  "$bin" --out "$out/ablations/$name" --baselines=false --pictures=false $flags
done

# ablations.md from the runs' metrics.csv and levels.csv.
row() {  # $1 = name, $2 = flags, $3 = folder
  awk -F, -v name="$1" -v flags="$2" '
    $1 == "ceres" && $2 == "all" { b1 = $3; b2 = $4; b4 = $5; avg = $6; sec = $10 }
    $1 == "ceres" && $2 == "nonocc" { nb2 = $4 }
    END { printf "| %s | `%s` | %.2f | %.2f | %.2f | %.2f | %.2f | %.1f |\n", name, flags, b1, b2, b4, nb2, avg, sec }' "$3/metrics.csv"
}
{
  echo "# optimize_disparity ablations (Aloe, scale 0.5)"
  echo
  echo "Each row changes one choice of the default run (\`bash experiments/optimize_disparity/run.sh\`);"
  echo "ours only, same evaluator. bad_t in %, over all GT-valid pixels unless marked nonocc."
  echo
  echo "| variant | flags | bad1 | bad2 | bad4 | bad2 nonocc | avgerr px | seconds |"
  echo "|---|---|---|---|---|---|---|---|"
  row "defaults" "" "$out"
  for v in "${variants[@]}"; do row "${v%%|*}" "${v#*|}" "$out/ablations/${v%%|*}"; done
  echo
  echo "## Solver comparison on levels 3 and 2 (L_total of Eq. 2 after each level's solve)"
  echo
  echo "| solver | level | size | L_total after search | L_total after Ceres | iterations (2 rounds) | Ceres seconds |"
  echo "|---|---|---|---|---|---|---|"
  for s in lbfgs lm; do
    awk -F, -v s="$s" 'NR > 1 && $7 != "" { printf "| %s | %s | %sx%s | %s | %s | %s | %s |\n", s, $1, $2, $3, $6, $7, $12, $15 }' \
      "$out/ablations/${s}_levels_3_2/levels.csv"
  done
} > "$out/ablations.md"
echo "wrote $out/ablations.md"

# The same defaults at another resolution (a different disparity range and image size).
echo "== Aloe at scale 0.25, defaults"
"$bin" --out "$out/scale_0.25" --scale 0.25 --pictures=false
