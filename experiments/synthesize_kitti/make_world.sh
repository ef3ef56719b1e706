# make_world DIR THREADS [generator flags...]: the synthetic world in DIR, generated when
# absent. A complete world is marked by its README.md, written last, so a partial one (an
# interrupted run) is regenerated from scratch; a lock (DIR.lock) keeps two processes, e.g. the
# study's two queues, from writing one world. Sourced by the scripts that need a world.
make_world() {
  local dir=$1 threads=$2 lock
  shift 2
  mkdir -p "$(dirname "$dir")"
  exec {lock}> "$dir.lock"
  flock "$lock"
  if [[ ! -f $dir/README.md ]]; then
    echo "== world $dir ($*)"
    rm -rf "$dir"
    local start=$(date +%s)
    build/experiments/synthesize_kitti --out "$dir" "$@" --threads "$threads"
    echo "== world $dir: $(( $(date +%s) - start )) s"
  fi
  flock -u "$lock"
  exec {lock}>&-
}
