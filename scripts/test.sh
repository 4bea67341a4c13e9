#!/usr/bin/env bash
# Sets up, builds and runs the whole test suite: the Release build, then the
# dataset's Slurm test (scripts/test-slurm.sh), then the AddressSanitizer +
# UndefinedBehaviorSanitizer build of the same tests.
# Usage: bash scripts/test.sh [--no-sanitize]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --test
JOBS=$(nproc)
ctest --test-dir build --output-on-failure -j "$JOBS"
# The dataset on a real single-node Slurm cluster (skips, saying why, without root).
bash scripts/test-slurm.sh build

if [ "${1:-}" != "--no-sanitize" ]; then
  cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
        -DGRASPSYNTH_SANITIZE=ON -DGRASPSYNTH_BUILD_BENCHMARKS=OFF >/dev/null
  cmake --build build-asan -j "$JOBS"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    LSAN_OPTIONS=suppressions=$PWD/scripts/lsan.supp:print_suppressions=0 \
    GRASPSYNTH_SANITIZED=1 ctest --test-dir build-asan --output-on-failure -j "$JOBS"
fi
