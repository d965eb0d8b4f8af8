#!/usr/bin/env bash
# CI stage: the whole test suite under AddressSanitizer and UndefinedBehaviorSanitizer
# (PERCH_SANITIZE=ON) in its own build folder, bounded per test (PERCH_SANITIZE_TIMEOUT, default
# 600 s) and for the stage (PERCH_SANITIZE_STAGE_TIMEOUT, default 3600 s).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash setup.sh build  # packages and the optimised SUNDIALS
# A developer's ccache, where there is one (CI has none).
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
build=build-sanitize
jobs=$(nproc 2>/dev/null || echo 2)
# MPI off: OpenMPI's own allocations at MPI_Finalize would read as leaks; tests/reports/files/mpi_test.sh
# runs in the normal suite. The Python module off, and its test (python_module_test) not registered:
# ASan does not load into an unsanitized interpreter (/usr/bin/python3); it runs in the normal suite.
cmake -S . -B "$build" "${launcher[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPERCH_SANITIZE=ON -DPERCH_MPI=OFF -DPERCH_BUILD_PYTHON=OFF \
  -DPERCH_SUNDIALS_PREFIX="$PWD/.deps/sundials" >/dev/null
cmake --build "$build" -j "$jobs"
# Leak checking stays on; a UBSan report aborts (-fno-sanitize-recover), so it fails its test.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
cd "$build"
timeout "${PERCH_SANITIZE_STAGE_TIMEOUT:-3600}" ctest --output-on-failure -j "$jobs" --timeout "${PERCH_SANITIZE_TIMEOUT:-600}"
