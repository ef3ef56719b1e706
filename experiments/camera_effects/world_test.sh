#!/usr/bin/env bash
# CTest: camera_effects on two tiny worlds that differ only in vignetting. The lenses'
# fall-off is a smooth gain that differs between the cameras: it must raise the GT pair's L1
# clearly and not raise its ZNCC cost (invariant to a gain that is constant over a patch;
# the gradient of the fall-off across a patch may move it either way), as measured at the
# real-camera world's strength in results/camera_effects/ (+13 % against -0.4 %).
#   world_test.sh <synthesize_kitti> <camera_effects> <scratch dir>
set -euo pipefail
synth=$1 measure=$2 dir=$3
rm -rf "$dir"
for v in 0 0.5; do
  "$synth" --out "$dir/v$v" --drives 2 --test_drives 1 --frames 3 --stereo_frames 3 --width 621 --height 188 \
    --vignetting "$v" > /dev/null
done
"$measure" --worlds "none=$dir/v0,vignetting=$dir/v0.5" --pairs 3 --stride 2 --out "$dir/out"
csv=$dir/out/effects.csv
[[ $(wc -l < "$csv") -eq 3 ]] || { echo "expected a header and 2 rows in $csv"; cat "$csv"; exit 1; }
# Columns: world,pairs,pixels,l1_at_gt,zncc_ms_at_gt,l1_change_pct,zncc_ms_change_pct,...
awk -F, 'NR == 3 {
  if (!($6 > 5)) { print "vignetting changed L1 by " $6 " %, expected > 5 %"; exit 1 }
  if (!($7 < 2)) { print "vignetting raised the ZNCC cost by " $7 " %, expected < 2 %"; exit 1 }
  print "vignetting: L1 " $6 " %, ZNCC " $7 " %" }' "$csv"
[[ -s $dir/out/effects.png && -s $dir/out/summary.md ]] || { echo "no picture or summary"; exit 1; }
