#!/usr/bin/env bash
# The core, geometry, quality and planner libraries compile for aarch64 (Debian's cross compiler,
# the host's arch-independent headers for Eigen, FCL, OMPL and the rest): no x86-only intrinsic,
# header or attribute outside the GRASPSYNTH_X86_SIMD guards of core/simd.hpp. Every source is
# parsed; those with function multiversioning or intrinsics are compiled to code, where an
# attribute only x86 knows fails. Exit 77 (CTest: skipped) without the cross compiler, and under
# the sanitizer run (the Release run has checked the same sources).
# Usage: bash scripts/check-aarch64.sh SOURCE_DIR
set -euo pipefail
src=${1:?usage: check-aarch64.sh SOURCE_DIR}
cxx=aarch64-linux-gnu-g++
if [ "${GRASPSYNTH_SANITIZED:-}" = 1 ]; then echo "skipped under the sanitizers"; exit 77; fi
if ! command -v "$cxx" >/dev/null; then
  echo "skipped: $cxx not found (bash scripts/setup.sh --test installs g++-aarch64-linux-gnu)"
  exit 77
fi
flags=(-std=c++17 -Wall -Wextra -Werror -DGRASPSYNTH_VERSION='"check"')
for d in "$src"/*/include; do flags+=(-I"$d"); done
flags+=(-I"$src/geometry/src" -I"$src/quality/src" -I"$src/planner/src" -isystem /usr/include/eigen3)
for d in /usr/include/ompl-*; do [ -d "$d" ] && flags+=(-idirafter "$d"); done
flags+=(-idirafter /usr/include)  # after the cross compiler's own C and C++ headers
export CHECK_CXX="$cxx" CHECK_SRC="$src"
export CHECK_FLAGS="$(printf '%q ' "${flags[@]}")"
# One source: parsed, or compiled to code where it has multiversioning or intrinsics; prints the
# first errors and fails when it does not compile.
check_one() {
  local f=$1 mode
  eval "local flags=($CHECK_FLAGS)"
  if grep -qE 'GRASPSYNTH_AVX2_CLONES|GRASPSYNTH_X86_SIMD|target_clones|__attribute__\(\(target|intrin\.h' "$f"; then
    mode=(-c -O0 -o /dev/null)
  else
    mode=(-fsyntax-only)
  fi
  local out
  if ! out=$("$CHECK_CXX" "${flags[@]}" "${mode[@]}" "$f" 2>&1); then
    echo "FAILED for aarch64: ${f#"$CHECK_SRC"/}"
    echo "$out" | grep -E 'error' | head -5
    return 1
  fi
}
export -f check_one
sources=("$src"/{core,geometry,quality,planner}/src/*.cpp)
if ! printf '%s\0' "${sources[@]}" | xargs -0 -n 1 -P "$(nproc)" bash -c 'check_one "$0"'; then
  echo "check-aarch64: some of the ${#sources[@]} sources do not compile for aarch64 (above)"
  exit 1
fi
echo "check-aarch64: all ${#sources[@]} sources of core, geometry, quality and planner compile for aarch64"
