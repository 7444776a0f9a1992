#!/usr/bin/env bash
# Builds otvec with AddressSanitizer and UndefinedBehaviorSanitizer and runs the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
# Line tables only (-g1): readable stack traces for less compile time than full debug info; -O1,
# as the sanitizers' documentation suggests (against -O2: the build 369 -> 218 s on two cores,
# the suite but for its CGAL comparison 83 -> 89 s); the benchmark is not built (no test uses it).
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DOTVEC_SANITIZE=ON -DOTVEC_BUILD_BENCH=OFF >/dev/null
cmake --build build-asan -j2
# The property test runs a quarter of its inputs here (1500 runs; all 6000 in the normal suite).
# CgalAgreement.CostNoWorseThanCgal leaves out the exhaustive queues here (CGAL's is quadratic:
# 125 s of the suite's 185 under the sanitizers; all of it runs in the normal suite).
OTVEC_PROPERTY_INPUTS=25 ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -j2
