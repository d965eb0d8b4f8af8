#!/usr/bin/env bash
# CI stage: libFuzzer on the study loader for a bounded time (PERCH_FUZZ_SECONDS, default 60),
# starting from a seed corpus of the shipped studies and the hostile-config corpus. A crash,
# sanitizer report, leak or hang fails the stage and leaves the input in build-fuzz/artifacts/.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
seconds=${PERCH_FUZZ_SECONDS:-60}
bash setup.sh build  # packages and the optimised SUNDIALS
if ! command -v clang++ >/dev/null || ! dpkg-query -W -f='${Status}' libclang-rt-14-dev 2>/dev/null | grep -q 'ok installed'; then
  export DEBIAN_FRONTEND=noninteractive
  if [ "$(id -u)" -eq 0 ]; then apt-get update -qq && apt-get install -y -qq --no-install-recommends clang libclang-rt-14-dev >/dev/null
  else sudo apt-get update -qq && sudo apt-get install -y -qq --no-install-recommends clang libclang-rt-14-dev >/dev/null; fi
fi
# A developer's ccache, where there is one (CI has none).
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
build=build-fuzz
CC=clang CXX=clang++ cmake -S . -B "$build" "${launcher[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPERCH_FUZZ=ON -DPERCH_BUILD_TESTS=OFF \
  -DPERCH_MPI=OFF -DPERCH_SUNDIALS_PREFIX="$PWD/.deps/sundials" >/dev/null
cmake --build "$build" -j "$(nproc 2>/dev/null || echo 2)" --target config_fuzz plugins_fuzz set_fuzz
mkdir -p "$build/corpus" "$build/seeds" "$build/artifacts" "$build/plugin_corpus" "$build/plugin_seeds" \
  "$build/set_corpus" "$build/set_seeds"
cp configs/*.yaml tests/configs/hostile/*.yaml "$build/seeds/"
cp tests/configs/plugins/*.yaml "$build/plugin_seeds/"
cp tests/configs/set/*.txt "$build/set_seeds/"
# -timeout: one input may take at most 10 s; -rss_limit_mb bounds memory; leaks are reported.
"$build/tests/fuzz/config_fuzz" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
  -artifact_prefix="$build/artifacts/" "$build/corpus" "$build/seeds"
# The `plugins:` key and plugin laws' entries, a third of the time (never dlopen: fuzz_plugin_opener.h).
"$build/tests/fuzz/plugins_fuzz" -max_total_time="$(( (seconds + 2) / 3 ))" -timeout=10 -rss_limit_mb=2048 \
  -print_final_stats=1 -artifact_prefix="$build/artifacts/" "$build/plugin_corpus" "$build/plugin_seeds"
# --set arguments through the loader (one per line), a third of the time.
"$build/tests/fuzz/set_fuzz" -max_total_time="$(( (seconds + 2) / 3 ))" -timeout=10 -rss_limit_mb=2048 \
  -print_final_stats=1 -artifact_prefix="$build/artifacts/" "$build/set_corpus" "$build/set_seeds"
