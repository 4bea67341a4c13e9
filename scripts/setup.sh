#!/usr/bin/env bash
# Installs every Debian package graspsynth needs (idempotent) and builds it into build/.
# Usage: bash scripts/setup.sh [--no-build | --fuzz | --test]
#   --fuzz: also the clang-16 toolchain of scripts/fuzz.sh (libFuzzer), no build
#   --test: also what only the tests use (Debian's aarch64 cross compiler, for
#           scripts/check-aarch64.sh), then the build (scripts/test.sh passes it)
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  cmake g++ ninja-build pkg-config
  libeigen3-dev libqhull-dev nlohmann-json3-dev libcli11-dev
  libfcl-dev libccd-dev libassimp-dev
  libompl-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev libode-dev
  liburdfdom-dev libtbb-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libmujoco-dev
  libjs-three chromium zlib1g-dev libhdf5-dev
  python3 python3-yaml python3-numpy python3-h5py
  python3-dev python3-pytest pybind11-dev python3-pybind11 python3-setuptools python3-pip python3-venv
)
[ "${1:-}" = "--fuzz" ] && PACKAGES+=(clang-16 libclang-rt-16-dev)
[ "${1:-}" = "--test" ] && PACKAGES+=(g++-aarch64-linux-gnu)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  echo "setup: installing ${missing[*]}" >&2
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q "${PACKAGES[@]}"
fi

case "${1:-}" in --no-build | --fuzz) exit 0 ;; esac

JOBS=$(nproc)
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$JOBS"
