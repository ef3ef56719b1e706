#!/usr/bin/env bash
# Step times of build/experiments/train for the paper and half nets at 512x256 and 256x128
# (batch 4, 2 threads), each with the prefetch thread (--prefetch_batches 2) and with loading
# on the training thread (--prefetch_batches 0). Per configuration one run of STEPS steps,
# every step logged; the table gives the median over steps 2..STEPS of the step time
# (batch / images_per_s) and of the time the step waited for its batch.
#   bash experiments/train/step_times.sh DATA_PATH FILE_LIST [STEPS] > table.md
set -euo pipefail
cd "$(dirname "$0")/../.."
data=$1 list=$2 steps=${3:-8}
bin=build/experiments/train
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# log.csv's column NAME over the rows after step 1, found by its header (the columns grow).
column_of() {  # name file
  awk -F, -v name="$1" 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == name) c = i
                                  if (!c) { print "step_times: no column " name > "/dev/stderr"; exit 1 }; next }
                        NR > 2 { print $c }' "$2"
}
median() { sort -g | awk '{ v[NR] = $1 } END { if (NR % 2) print v[(NR + 1) / 2]; else print (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
echo "| net | input | prefetch | step s (median) | waiting for data s (median) |"
echo "|---|---|---|---:|---:|"
for net in paper half; do
  for size in 512x256 256x128; do
    for prefetch in 2 0; do
      out=$tmp/$net-$size-$prefetch
      "$bin" --data_path "$data" --filenames_file "$list" --net "$net" --input_width "${size%x*}" \
        --input_height "${size#*x}" --batch_size 4 --max_steps "$steps" --log_every_steps 1 \
        --save_every_steps 100000 --threads 2 --prefetch_batches "$prefetch" --out "$out" > "$out.log"
      step=$(column_of images_per_s "$out/log.csv" | awk '{ print 4 / $1 }' | median)
      wait=$(column_of load_wait_s "$out/log.csv" | median)
      printf '| %s | %s | %s | %.3f | %.3f |\n' "$net" "$size" "$prefetch" "$step" "$wait"
    done
  done
done
