#!/usr/bin/env bash
# Builds CVODES and ARKODE (and only what perch links) from Debian's own SUNDIALS source package with -O2
# into DEPS_DIR/sundials. Debian's binary package passes -DCMAKE_C_FLAGS=-fcommon, which drops
# dpkg-buildflags' -O2: its library runs at -O0.
#   build_sundials.sh DEPS_DIR JOBS
set -euo pipefail
deps_dir=$1
jobs=${2:-2}
prefix=$deps_dir/sundials
src_root=$deps_dir/src
as_root() { if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi; }
mkdir -p "$src_root"

if ! apt-get source --print-uris sundials >/dev/null 2>&1; then
  # No deb-src entry: add one for the archive the machine already uses.
  list=/etc/apt/sources.list.d/perch-deb-src.sources
  if [ -f /etc/apt/sources.list.d/debian.sources ]; then
    sed 's/^Types: deb$/Types: deb-src/' /etc/apt/sources.list.d/debian.sources | as_root tee "$list" >/dev/null
  elif [ -f /etc/apt/sources.list ]; then
    grep '^deb ' /etc/apt/sources.list | sed 's/^deb /deb-src /' | as_root tee /etc/apt/sources.list.d/perch-deb-src.list >/dev/null
  fi
  as_root apt-get update -qq
fi

cd "$src_root"
src_dir=$(find . -maxdepth 1 -type d -name 'sundials-*' | head -n 1)
if [ -z "$src_dir" ]; then
  apt-get source -qq --download-only sundials >/dev/null
  dpkg-source -x --no-check ./sundials_*.dsc >/dev/null
  src_dir=$(find . -maxdepth 1 -type d -name 'sundials-*' | head -n 1)
fi
[ -n "$src_dir" ] || { echo "build_sundials: no source tree" >&2; exit 1; }

cmake -S "$src_dir" -B "$src_root/build" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_C_FLAGS="-O2 -fcommon -ffp-contract=off" -DCMAKE_C_FLAGS_RELEASE="-O2" \
  -DCMAKE_INSTALL_PREFIX="$prefix" -DCMAKE_INSTALL_LIBDIR=lib \
  -DBUILD_SHARED_LIBS=ON -DBUILD_STATIC_LIBS=OFF \
  -DBUILD_ARKODE=ON -DBUILD_CVODE=OFF -DBUILD_CVODES=ON -DBUILD_IDA=OFF -DBUILD_IDAS=OFF -DBUILD_KINSOL=OFF \
  -DEXAMPLES_ENABLE_C=OFF -DEXAMPLES_ENABLE_CXX=OFF -DEXAMPLES_INSTALL=OFF \
  -DENABLE_KLU=ON -DKLU_INCLUDE_DIR=/usr/include/suitesparse -DKLU_LIBRARY_DIR=/usr/lib/$(gcc -print-multiarch) \
  -DSUNDIALS_INDEX_SIZE=64 >/dev/null
cmake --build "$src_root/build" -j "$jobs" >/dev/null
cmake --install "$src_root/build" >/dev/null
# The marker names what this copy holds: setup.sh and CMakeLists.txt rebuild one that lacks ARKODE.
touch "$prefix/.perch-built-arkode"
