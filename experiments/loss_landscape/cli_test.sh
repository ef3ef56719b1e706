#!/usr/bin/env bash
# One command-line test of the loss_landscape program (registered with CTest by
# CMakeLists.txt, run from the repository root).
#   cli_test.sh fails  <binary> <pattern> [flags...]   exit != 0 and output matches pattern
#   cli_test.sh writes <binary> <dir> <file> [flags...] exit 0 and <dir>/<file> not empty
set -uo pipefail
mode=$1 binary=$2
shift 2
case "$mode" in
  fails)
    pattern=$1
    shift
    output=$("$binary" "$@" 2>&1)
    rc=$?
    if [[ $rc -eq 0 ]]; then
      printf 'expected a failure, got exit 0:\n%s\n' "$output"
      exit 1
    fi
    if ! grep -qE -- "$pattern" <<<"$output"; then
      printf 'exit %d, but the output does not match "%s":\n%s\n' "$rc" "$pattern" "$output"
      exit 1
    fi
    printf 'exit %d: %s\n' "$rc" "$output"
    ;;
  writes)
    dir=$1 file=$2
    shift 2
    rm -rf "$dir"
    "$binary" "$@" --out "$dir" || { echo "exit $?"; exit 1; }
    [[ -s "$dir/$file" ]] || { echo "no $dir/$file"; exit 1; }
    ;;
  *)
    echo "usage: cli_test.sh fails|writes ..." >&2
    exit 2
    ;;
esac
