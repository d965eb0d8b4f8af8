#!/usr/bin/env bash
# perch set-up: installs Debian packages when missing, builds an optimised SUNDIALS from Debian's
# own source package (Debian's binary build is compiled without -O2), builds perch, then runs
# the requested job.
#   bash setup.sh run [ARGS...]   install the run-time packages, build perch alone, run `perch ARGS...`
#                                 (no ARGS: the embedded default study)
#   bash setup.sh test            install everything, build everything, run the whole test suite (CTest)
#   bash setup.sh build           install everything and build everything (tests, benchmarks, MPI, the
#                                 Python module: PYTHONPATH=build/python /usr/bin/python3 -c "import perch")
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
mode=${1:-build}
[ $# -gt 0 ] && shift
build_dir=${PERCH_BUILD_DIR:-$here/build}
deps_dir=${PERCH_DEPS_DIR:-$here/.deps}
jobs=$(nproc 2>/dev/null || echo 2)

say() { printf 'setup: %s\n' "$*" >&2; }
as_root() { if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi; }

# What each mode needs. `run` installs only what builds and runs `perch` (the report's figures
# included); `test` and `build` add the test suite, the benchmarks and MPI.
# libnlopt-cxx-dev: perch tune's optimiser (NLopt). pybind11-dev, python3-dev: the Python module
# (build/python/); python3-yaml, python3-jsonschema: the study-schema test.
# libzstd-dev: records.csv.zst (perch mc --records csv.zst); python3-zstandard: the report's figures
# of a records.csv.zst; python3-pandas: tests/reports/files/csv_readers_test.py only; zstd: the resume test.
# python3-numba: Python laws compiled to C function pointers (perch.CompiledController), their tests and benchmark.
run_packages=(build-essential cmake pkg-config ca-certificates dpkg-dev xz-utils
  libeigen3-dev libsuitesparse-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libtbb-dev
  libboost-dev librandom123-dev libzstd-dev libnlopt-cxx-dev python3 python3-numpy python3-matplotlib python3-zstandard)
test_packages=(libgtest-dev libgmock-dev libbenchmark-dev libsundials-dev libopenmpi-dev openmpi-bin
  python3-pandas zstd pybind11-dev python3-dev python3-yaml python3-jsonschema python3-numba)
case "$mode" in
  run) packages=("${run_packages[@]}") ;;
  test | build) packages=("${run_packages[@]}" "${test_packages[@]}") ;;
  *) say "unknown mode '$mode' (expected run, test or build)"; exit 2 ;;
esac
[ -n "${PERCH_EXTRA_PACKAGES:-}" ] && read -r -a extra <<<"$PERCH_EXTRA_PACKAGES" && packages+=("${extra[@]}")

installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q 'install ok installed'; }
install_missing() {
  local missing=() p
  for p in "$@"; do installed "$p" || missing+=("$p"); done
  [ ${#missing[@]} -eq 0 ] && return 0
  say "installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  as_root apt-get update -qq
  as_root apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

# Each phase says how long it took, so a slow first set-up shows where the time went.
phase_start=$SECONDS
phase_done() { say "$1: $((SECONDS - phase_start)) s"; phase_start=$SECONDS; }

install_missing "${packages[@]}"
phase_done "packages"

# Optimised SUNDIALS (see README, "Why perch builds its own SUNDIALS").
sundials_prefix=$deps_dir/sundials
if [ ! -f "$sundials_prefix/.perch-built-arkode" ]; then
  if bash "$here/engine/build_sundials.sh" "$deps_dir" "$jobs"; then
    say "optimised SUNDIALS installed in $sundials_prefix"
  else
    say "WARNING: could not build SUNDIALS from Debian's source package; falling back to Debian's"
    say "WARNING: binary libsundials, which is built without optimisation (about 2.5x slower per run)."
    install_missing libsundials-dev
  fi
  phase_done "SUNDIALS build"
fi

# `run` builds the perch executable alone; a build folder that already has the tests keeps them.
# MPI is looked for again when an earlier `run` configured the folder without OpenMPI installed.
configure=(-DCMAKE_BUILD_TYPE=Release -DPERCH_SUNDIALS_PREFIX="$sundials_prefix")
cache=$build_dir/CMakeCache.txt
# A developer's machine with ccache rebuilds a second worktree from the cache; CI has none.
command -v ccache >/dev/null && configure+=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
if [ "$mode" = run ]; then
  [ -f "$cache" ] || configure+=(-DPERCH_BUILD_TESTS=OFF)
  targets=(--target perch)
else
  configure+=(-DPERCH_BUILD_TESTS=ON)
  [ -f "$cache" ] && grep -q '^PERCH_HAVE_MPI:INTERNAL=OFF' "$cache" && configure+=(-U 'MPI_*')
  targets=()
fi
cmake -S "$here" -B "$build_dir" "${configure[@]}" >/dev/null
cmake --build "$build_dir" -j "$jobs" "${targets[@]}"
phase_done "perch build"

case "$mode" in
  run) exec "$build_dir/perch" "$@" ;;
  test) cd "$build_dir" && exec ctest --output-on-failure -j "$jobs" "$@" ;;
  build) ;;
esac
