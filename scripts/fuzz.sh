#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan) and runs each for a bounded time
# (default 30 s) from its seed corpus in fuzz/corpus/. A crash fails the script.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-30}"
CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DOTVEC_FUZZ=ON \
  -DOTVEC_BUILD_TESTS=OFF -DOTVEC_BUILD_TOOLS=OFF >/dev/null
cmake --build build-fuzz -j2
for target in point_set image engine; do
  work="build-fuzz/corpus-$target"
  mkdir -p "$work"
  echo "fuzzing $target for ${seconds}s"
  ASAN_OPTIONS=detect_leaks=0 "build-fuzz/fuzz/fuzz_$target" -max_total_time="$seconds" -timeout=20 \
    -rss_limit_mb=2048 -print_final_stats=1 "$work" "fuzz/corpus/$target" 2>&1 | tail -n 4
done
