#!/usr/bin/env bash
# The installed perch and its CMake package (issue 28; docs/install.md): `cmake --install` of this
# build into a temporary prefix, then
#   - the layout: bin/perch, lib/libperch.so*, the headers under include/perch/, share/perch/figures.py,
#     lib/cmake/perch/ (perchConfig, perchConfigVersion, perchTargets, perchPlugin);
#   - the installed perch runs: --version names the optimised SUNDIALS of lib/perch/ when the build
#     has it (and Debian's when LD_LIBRARY_PATH forces that one), its figures line points into the
#     prefix, `perch validate configs/paper_mc.yaml` exits 0;
#   - no RUNPATH of the installed binaries names the build tree, the source tree or .deps, and
#     bin/perch holds none of the libraries' code (one copy, in libperch.so);
#   - a project outside the tree (written here) configures with find_package(perch CONFIG REQUIRED),
#     builds a one-law plugin with perch_add_controller_plugin and a host that compiles every
#     installed header, dlopens the plugin, checks its API version and runs its entry point.
# Usage: package_install_test.sh BUILD_DIR SOURCE_DIR CMAKE_COMMAND SUNDIALS_OPTIMISED SANITIZE
# Exit 77 (skipped) in a sanitizer build: an ASan libperch cannot be loaded by an uninstrumented host.
set -euo pipefail
build=$(cd "$1" && pwd) source=$(cd "$2" && pwd) cmake=$3 optimised=$4 sanitize=$5
if [ "$sanitize" = ON ]; then
  echo "SKIP: a sanitizer build (PERCH_SANITIZE=ON) is not installed for use outside the tree"
  exit 77
fi
work=$(mktemp -d "${TMPDIR:-/tmp}/perch_install.XXXXXX")
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
fail() { echo "FAIL: $*"; exit 1; }

"$cmake" --install "$build" --prefix "$prefix" >"$work/install.log" || { cat "$work/install.log"; fail "cmake --install"; }
for file in bin/perch lib/libperch.so lib/libperch.so.0.1 include/perch/controllers/plugin.h \
            include/perch/engine/core/status.h share/perch/figures.py lib/cmake/perch/perchConfig.cmake \
            lib/cmake/perch/perchConfigVersion.cmake lib/cmake/perch/perchTargets.cmake lib/cmake/perch/perchPlugin.cmake; do
  [ -e "$prefix/$file" ] || fail "the install has no $file"
done
[ -e "$prefix/include/perch/engine/fixed_vector.h" ] && fail "the SUNDIALS-facing engine/fixed_vector.h is installed"

version=$("$prefix/bin/perch" --version)
echo "$version"
case "$version" in *"figures: $prefix/share/perch/figures.py (installed)"*) ;; *) fail "the figures line does not point into the prefix" ;; esac
if [ "$optimised" = ON ]; then
  case "$version" in *"SUNDIALS: optimised build, $prefix/lib/perch/libsundials_cvodes.so"*) ;;
    *) fail "the installed perch does not run the optimised SUNDIALS of $prefix/lib/perch" ;; esac
  debian_lib=$(dirname "$(readlink -f /usr/lib/*/libsundials_cvodes.so.6 2>/dev/null | head -n 1)" 2>/dev/null || true)
  if [ -n "$debian_lib" ] && [ -e "$debian_lib/libsundials_cvodes.so.6" ]; then
    forced=$(LD_LIBRARY_PATH=$debian_lib "$prefix/bin/perch" --version)
    case "$forced" in *"SUNDIALS: Debian binary, unoptimised, $debian_lib/"*) ;;
      *) echo "$forced"; fail "with LD_LIBRARY_PATH=$debian_lib, --version does not say Debian's copy runs" ;; esac
  fi
else
  case "$version" in *"SUNDIALS: Debian binary, unoptimised"*) ;; *) fail "--version does not name Debian's SUNDIALS" ;; esac
  [ -e "$prefix/lib/perch" ] && fail "a build on Debian's SUNDIALS installed a private copy"
fi
(cd "$source" && "$prefix/bin/perch" validate configs/paper_mc.yaml >/dev/null) || fail "the installed perch validate configs/paper_mc.yaml"

for binary in "$prefix/bin/perch" "$prefix"/lib/libperch.so.0.1 "$prefix"/lib/perch/*; do
  [ -L "$binary" ] || [ ! -e "$binary" ] && continue
  runpath=$(readelf -d "$binary" | sed -n 's/.*(\(RUNPATH\|RPATH\)).*\[\(.*\)\]/\2/p')
  case "$runpath" in *"$build"* | *"$source"* | *.deps*) fail "$binary's RUNPATH names the build: $runpath" ;; esac
done
# One copy of perch's code per process: the executable refers to the registry, libperch defines it.
nm -C --defined-only "$prefix/bin/perch" | grep -q 'perch::RegisterController' && fail "bin/perch holds a copy of the libraries"

project=$work/project
mkdir -p "$project"
cat >"$project/CMakeLists.txt" <<'EOF'
cmake_minimum_required(VERSION 3.25)
project(hold_plan_plugin LANGUAGES CXX)
find_package(perch CONFIG REQUIRED)
perch_add_controller_plugin(hold_plan SOURCES hold_plan.cc)
add_executable(host host.cc)
target_link_libraries(host PRIVATE perch::perch ${CMAKE_DL_LIBS})
file(GENERATE OUTPUT perch_executable.txt CONTENT "$<TARGET_FILE:perch::perch_executable>")
EOF
cat >"$project/hold_plan.cc" <<'EOF'
// A one-law plugin: the plan's feedforward, nothing else.
#include <memory>
#include "controllers/plugin.h"
namespace {
class HoldPlan : public perch::Controller {
 public:
  perch::ControlOutput Compute(double t_s, const perch::State&, const perch::Plan& plan) const override {
    perch::ControlOutput out;
    out.reference = plan.AtTime(t_s);
    out.pitch_command_rad = out.reference.pitch_rad;
    out.command.thrust_N = out.reference.thrust_N;
    return out;
  }
};
}  // namespace
PERCH_CONTROLLER_PLUGIN(registrar) {
  registrar.AddController("hold_plan", [](const perch::ControllerContext&, perch::ConfigMap&) {
    return std::unique_ptr<perch::Controller>(new HoldPlan());
  });
}
EOF
{
  echo '// Every installed header, so that each compiles against the prefix alone.'
  (cd "$prefix/include/perch" && find . -name '*.h' | sort | sed 's|^\./\(.*\)|#include "\1"|')
  cat <<'EOF'
#include <dlfcn.h>
#include <cstdio>
// Loads the plugin as perch will: the version symbol first, then the entry point.
int main(int, char** argv) {
  void* plugin = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
  if (plugin == nullptr) { std::printf("dlopen: %s\n", dlerror()); return 1; }
  auto* version = static_cast<const std::uint32_t*>(dlsym(plugin, PERCH_PLUGIN_API_VERSION_SYMBOL));
  auto* entry = reinterpret_cast<void (*)(perch::PluginRegistrar&)>(dlsym(plugin, PERCH_PLUGIN_REGISTER_SYMBOL));
  if (version == nullptr || *version != perch::kPluginApiVersion || entry == nullptr) return 2;
  perch::PluginRegistrar registrar;
  entry(registrar);
  if (registrar.added().size() != 1 || registrar.added()[0].first != "hold_plan") return 3;
  const auto shipped = perch::RegisteredControllerTypes();  // libperch's registry, filled at its load
  if (shipped.empty()) return 4;
  std::printf("plugin registered %s beside %zu shipped types\n", registrar.added()[0].first.c_str(), shipped.size());
  return 0;
}
EOF
} >"$project/host.cc"
"$cmake" -S "$project" -B "$project/build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_EXPORT_COMPILE_COMMANDS=ON >"$work/configure.log" || { cat "$work/configure.log"; fail "the project does not configure"; }
"$cmake" --build "$project/build" -j 2 >"$work/build.log" 2>&1 || { cat "$work/build.log"; fail "the project does not build"; }
plugin=$project/build/hold_plan.so
[ -f "$plugin" ] || fail "no hold_plan.so (perch_add_controller_plugin names its file TARGET.so)"
grep -q -- '-ffp-contract=off' "$project/build/compile_commands.json" || fail "the plugin is not compiled with -ffp-contract=off"
grep -q -- '-DJSON_DIAGNOSTICS=1' "$project/build/compile_commands.json" || fail "the plugin is not compiled with JSON_DIAGNOSTICS=1"
exported=$(nm -D --defined-only "$plugin" | awk '{print $3}' | grep -v '^_init$\|^_fini$' | sort | tr '\n' ' ')
[ "$exported" = "perch_plugin_api_version perch_plugin_register " ] || fail "the plugin exports more than its two symbols: $exported"
[ "$(cat "$project/build/perch_executable.txt")" = "$prefix/bin/perch" ] || fail "perch::perch_executable is not $prefix/bin/perch"
"$project/build/host" "$plugin" || fail "the host could not load the plugin (exit $?)"
echo "PASS: installed into $prefix, a plugin built and loaded against it"
