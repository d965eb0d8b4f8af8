#!/usr/bin/env bash
# perch set-up: installs Debian packages when missing, builds an optimised SUNDIALS from Debian's
# own source package (Debian's binary build is compiled without -O2), builds perch, then runs
# the requested job.
#   bash setup.sh run [ARGS...]   set up, build, run `perch ARGS...` (no ARGS: the embedded default study)
#   bash setup.sh test            set up, build, run the whole test suite through CTest
#   bash setup.sh build           set up and build only
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
mode=${1:-build}
[ $# -gt 0 ] && shift
build_dir=${PERCH_BUILD_DIR:-$here/build}
deps_dir=${PERCH_DEPS_DIR:-$here/.deps}
jobs=$(nproc 2>/dev/null || echo 2)

say() { printf 'setup: %s\n' "$*" >&2; }
as_root() { if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi; }

packages=(build-essential cmake pkg-config ca-certificates dpkg-dev xz-utils
  libeigen3-dev libsundials-dev libsuitesparse-dev libyaml-cpp-dev libcli11-dev
  nlohmann-json3-dev libtbb-dev libboost-dev librandom123-dev libgtest-dev libgmock-dev
  libbenchmark-dev libopenmpi-dev openmpi-bin python3 python3-numpy python3-matplotlib
  libzstd-dev python3-zstandard python3-pandas)
# libzstd-dev: records.csv.zst (perch mc --records csv.zst); python3-zstandard: the report's figures
# of a records.csv.zst and the tests; python3-pandas: tests/reports/csv_readers_test.py only.
[ -n "${PERCH_EXTRA_PACKAGES:-}" ] && read -r -a extra <<<"$PERCH_EXTRA_PACKAGES" && packages+=("${extra[@]}")

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  say "installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  as_root apt-get update -qq
  as_root apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# Optimised SUNDIALS (see README, "Why perch builds its own SUNDIALS").
sundials_prefix=$deps_dir/sundials
if [ ! -f "$sundials_prefix/.perch-built" ]; then
  if bash "$here/engine/build_sundials.sh" "$deps_dir" "$jobs"; then
    say "optimised SUNDIALS installed in $sundials_prefix"
  else
    say "WARNING: could not build SUNDIALS from Debian's source package; falling back to Debian's"
    say "WARNING: binary libsundials, which is built without optimisation (about 2.5x slower per run)."
  fi
fi

cmake -S "$here" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DPERCH_SUNDIALS_PREFIX="$sundials_prefix" >/dev/null
cmake --build "$build_dir" -j "$jobs"

case "$mode" in
  run) exec "$build_dir/perch" "$@" ;;
  test) cd "$build_dir" && exec ctest --output-on-failure -j "$jobs" "$@" ;;
  build) ;;
  *) say "unknown mode '$mode' (expected run, test or build)"; exit 2 ;;
esac
