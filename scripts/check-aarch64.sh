#!/usr/bin/env bash
# The core, geometry, quality and planner libraries compile for aarch64 (Debian's cross compiler,
# the host's arch-independent headers for Eigen, FCL, OMPL and the rest): no x86-only intrinsic,
# header or attribute outside the GRASPSYNTH_X86_SIMD guards of core/simd.hpp. Every source is
# parsed; those with function multiversioning or intrinsics are compiled to code, where an
# attribute only x86 knows fails. Exit 77 (CTest: skipped) without the cross compiler.
# Usage: bash scripts/check-aarch64.sh SOURCE_DIR
set -euo pipefail
src=${1:?usage: check-aarch64.sh SOURCE_DIR}
cxx=aarch64-linux-gnu-g++
if ! command -v "$cxx" >/dev/null; then
  echo "skipped: $cxx not found (bash scripts/setup.sh --test installs g++-aarch64-linux-gnu)"
  exit 77
fi
flags=(-std=c++17 -Wall -Wextra -Werror -DGRASPSYNTH_VERSION='"check"')
for d in "$src"/*/include; do flags+=(-I"$d"); done
flags+=(-I"$src/geometry/src" -I"$src/quality/src" -I"$src/planner/src" -isystem /usr/include/eigen3)
for d in /usr/include/ompl-*; do [ -d "$d" ] && flags+=(-idirafter "$d"); done
flags+=(-idirafter /usr/include)  # after the cross compiler's own C and C++ headers
sources=("$src"/{core,geometry,quality,planner}/src/*.cpp)
simd='GRASPSYNTH_AVX2_CLONES|GRASPSYNTH_X86_SIMD|target_clones|__attribute__\(\(target|intrin\.h'
# Each set's sources on every core; xargs fails when any compilation does (the compiler's
# errors name the file).
each() { xargs -0 -r -n 1 -P "$(nproc)" "$cxx" "${flags[@]}" "$@"; }
ok=1
grep -lZE "$simd" "${sources[@]}" | each -c -O0 -o /dev/null || ok=0
grep -LZE "$simd" "${sources[@]}" | each -fsyntax-only || ok=0
if [ "$ok" = 0 ]; then
  echo "check-aarch64: some of the ${#sources[@]} sources do not compile for aarch64 (above)"
  exit 1
fi
echo "check-aarch64: all ${#sources[@]} sources of core, geometry, quality and planner compile for aarch64"
