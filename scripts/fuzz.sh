#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan) and runs each for a bounded time
# (default 30 s) from its seed corpus in fuzz/corpus/. A crash fails the script, after printing
# the fuzzer's report and the failing input (base64), so that a CI log is enough to reproduce it.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-30}"
CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DOTVEC_FUZZ=ON \
  -DOTVEC_BUILD_TESTS=OFF -DOTVEC_BUILD_TOOLS=OFF >/dev/null
cmake --build build-fuzz -j2
status=0
for target in point_set image engine tidy svg cli; do
  work="build-fuzz/corpus-$target"
  art="build-fuzz/artifacts-$target/"
  log="build-fuzz/fuzz-$target.log"
  rm -rf "$art"
  mkdir -p "$work" "$art"
  echo "fuzzing $target for ${seconds}s"
  rc=0
  # OpenCV's own pixel limit at the target's max_pixels: a format whose header otvec does not read
  # must not allocate past the fuzzer's memory limit either.
  OPENCV_IO_MAX_IMAGE_PIXELS=1048576 ASAN_OPTIONS=detect_leaks=0 "build-fuzz/fuzz/fuzz_$target" -max_total_time="$seconds" -timeout=20 \
    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$art" "$work" "fuzz/corpus/$target" \
    >"$log" 2>&1 || rc=$?
  if [ "$rc" -eq 0 ]; then
    tail -n 4 "$log"
    continue
  fi
  echo "fuzz_$target failed (exit $rc); its report:"
  report='^==[0-9]+==|ERROR: libFuzzer|runtime error|Test unit written'
  if grep -a -q -E "$report" "$log"; then
    grep -a -n -A 40 -E "$report" "$log" | head -n 120 || true
  else
    tail -n 60 "$log"
  fi
  for f in "$art"*; do
    [ -f "$f" ] || continue
    echo "failing input $f ($(stat -c %s "$f") bytes), base64:"
    base64 -w 100 "$f" | head -n 200
  done
  status=1
done
exit "$status"
