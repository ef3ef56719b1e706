#!/usr/bin/env bash
# Fresh Debian 12 -> packages, Release and sanitizer builds, the whole test suite on both.
# Exits non-zero if anything fails.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/setup.sh
scripts/build.sh release
scripts/build.sh sanitize

jobs=$(nproc)
echo "== tests: Release =="
ctest --test-dir build --output-on-failure -j "$jobs"
echo "== tests: ASan + UBSan =="
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-sanitize --output-on-failure -j "$jobs"
echo "test.sh: all tests passed (Release and sanitizer builds)"
