#!/usr/bin/env bash
# Installs what is missing, builds (Release) and runs every test through CTest.
# With SPATIALCOT_SANITIZE_TESTS=1 it then also builds the unit tests with ASan + UBSan in
# build-asan and runs them.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
start=$(date +%s)
scripts/build.sh
ctest --test-dir build -j"$(nproc)" --output-on-failure --timeout 900
echo "build + tests: $(( $(date +%s) - start )) s"
if [[ "${SPATIALCOT_SANITIZE_TESTS:-0}" == "1" ]]; then
  start=$(date +%s)
  BUILD_DIR=build-asan scripts/build.sh -DSPATIALCOT_SANITIZE=ON -DSPATIALCOT_BUILD_BENCHMARKS=OFF
  ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir build-asan -j"$(nproc)" -L unit --output-on-failure --timeout 1800
  echo "sanitizer build + unit tests: $(( $(date +%s) - start )) s"
fi
