#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Installs the Debian 12 packages exofit needs (skipping those already present), then
# configures and builds. Idempotent; runs as root or through sudo.
#
#   scripts/setup.sh [--build-dir DIR] [--sanitize] [--werror] [--debug] [--no-build]
# (--sanitize: Debug (assertions on) at -O1 -g1 with ASan+UBSan, the level ASan is made for:
#  CGAL and Eigen at -O0 run the suite several times slower; benchmarks and slow tests not built)
set -euo pipefail

cd "$(dirname "$0")/.."
build_dir=build
cmake_args=()
build=1
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build-dir) build_dir="$2"; shift 2 ;;
    --sanitize) cmake_args+=(-DEXOFIT_SANITIZE=ON -DCMAKE_BUILD_TYPE=Debug -DEXOFIT_BUILD_BENCH=OFF
                             -DEXOFIT_BUILD_SLOW_TESTS=OFF
                             "-DCMAKE_CXX_FLAGS_DEBUG=-O1 -g1" "-DCMAKE_C_FLAGS_DEBUG=-O1 -g1"); shift ;;
    --werror) cmake_args+=(-DEXOFIT_WERROR=ON); shift ;;
    --debug) cmake_args+=(-DCMAKE_BUILD_TYPE=Debug); shift ;;
    --no-build) build=0; shift ;;
    -h|--help) sed -n '3,8p' "$0"; exit 0 ;;
    *) echo "setup.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done

packages=(
  # toolchain
  cmake ninja-build g++ pkg-config ccache git
  # libraries (design card)
  libeigen3-dev libpcl-dev libcgal-dev libgmp-dev libmpfr-dev libassimp-dev libopencv-dev
  libopenvdb-dev libtbb-dev lib3mf-dev libboost-dev libopenmpi-dev zlib1g-dev libzip-dev libssl-dev
  nlohmann-json3-dev libcli11-dev libfmt-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev python3-numpy python3-scipy
  # the report's browser test (headless Chromium, driven by playwright-core)
  chromium
)
# The report viewer is bundled at build time with Node.js tools from the npm registry. A machine
# that already has node and npm (e.g. from NodeSource) keeps them; otherwise Debian's packages.
command -v node >/dev/null 2>&1 || packages+=(nodejs)
command -v npm >/dev/null 2>&1 || packages+=(npm)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [[ ${#missing[@]} -gt 0 ]]; then
  echo "setup: installing ${#missing[@]} Debian packages: ${missing[*]}" >&2
  if [[ $(id -u) -eq 0 ]]; then sudo=(); else sudo=(sudo); fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo[@]}" apt-get update -qq
  "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

[[ $build -eq 1 ]] || exit 0
export CCACHE_DIR="${CCACHE_DIR:-$HOME/.cache/exofit-ccache}"
export CCACHE_BASEDIR="$PWD"
if [[ ! -f "$build_dir/build.ninja" ]]; then
  cmake -S . -B "$build_dir" -G Ninja "${cmake_args[@]}" >/dev/null
elif [[ ${#cmake_args[@]} -gt 0 ]]; then
  cmake -S . -B "$build_dir" "${cmake_args[@]}" >/dev/null
fi
cmake --build "$build_dir" -j2
