# Sourced by evaluate_runs.sh and thin_structures.sh (not run on its own): the per-image Ceres
# optimiser of Eq. 2 (optimize_disparity) on the .conf's KITTI 2015 frames, as a prediction
# stack the evaluations read. Needs $bin, $lists, $OUT and $WORLD_DEFAULT.
#   optimizer_stack NAME SCALE [optimize_disparity flags]
# writes $OUT/NAME/<id>/ (its text files and disp_ceres.png; its other pictures are deleted)
# and $OUT/predictions/NAME/kitti2015/disparities.npy (width fractions). A frame with a
# disp_ceres.png is not optimised again.
optimizer_stack() {
  local name=$1 scale=$2 o=$OUT/$1 pngs=() id left right
  shift 2
  mkdir -p "$o"
  while read -r left right; do
    id=$(basename "$left" .png)
    if [[ ! -f $o/$id/disp_ceres.png ]]; then
      echo "== optimize_disparity $name $id"
      "$bin/optimize_disparity" --left "$WORLD_DEFAULT/kitti2015/$left" --right "$WORLD_DEFAULT/kitti2015/$right" \
        --gt "$WORLD_DEFAULT/kitti2015/training/disp_noc_0/$id.png" --gt_scale 256 --scale "$scale" --threads 2 \
        "$@" --out "$o/$id" > "$o.$id.log" 2>&1 || { cat "$o.$id.log" >&2; return 1; }
      rm -f "$o.$id.log"
      find "$o/$id" -name '*.png' ! -name disp_ceres.png -delete
    fi
    pngs+=("$o/$id/disp_ceres.png")
  done < "$lists/kitti2015_files.txt"
  mkdir -p "$OUT/predictions/$name/kitti2015"
  "$bin/study_references" --mode stack --pngs "$(IFS=,; echo "${pngs[*]}")" \
    --out "$OUT/predictions/$name/kitti2015/disparities.npy" > /dev/null
}
