#!/usr/bin/env bash
# Builds otvec with AddressSanitizer and UndefinedBehaviorSanitizer and runs the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DOTVEC_SANITIZE=ON >/dev/null
cmake --build build-asan -j2
# The property test runs a quarter of its inputs here (1500 runs; all 6000 in the normal suite).
OTVEC_PROPERTY_INPUTS=25 ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -j2
