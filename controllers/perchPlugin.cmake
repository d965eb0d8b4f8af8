# perch_add_controller_plugin(TARGET [SOURCES] source...): a controller plugin, the shared library a
# study names under `plugins:` (controllers/plugin.h). One definition for both users: the installed
# package (lib/cmake/perch/perchConfig.cmake includes this file after perchTargets.cmake) and perch's
# own tree (the top CMakeLists.txt includes it after defining the alias perch::perch for its
# libperch), so an in-tree test plugin is built exactly as a user's.
#
# It is a MODULE library (loaded with dlopen, never linked against) that links perch::perch, which
# brings the include directory and the compile settings results depend on (-ffp-contract=off,
# -fno-fast-math, C++20, JSON_DIAGNOSTICS=1). Its file is TARGET.so, without the "lib" prefix, so
# that `plugins: [build/pid.so]` names what the target is called. Its symbols are hidden
# (-fvisibility=hidden, -fvisibility-inlines-hidden) but for the two that PERCH_CONTROLLER_PLUGIN
# marks visible (perch_plugin_api_version, perch_plugin_register): a plugin's own helpers never
# clash with another plugin's or with perch's. With GCC it is linked with --no-undefined, so a
# symbol libperch does not export is an error at build time, not at the study's dlopen.
function(perch_add_controller_plugin target)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "" "SOURCES")
  set(sources ${ARG_UNPARSED_ARGUMENTS} ${ARG_SOURCES})
  if(NOT sources)
    message(FATAL_ERROR "perch_add_controller_plugin(${target}): no source files. "
                        "Usage: perch_add_controller_plugin(TARGET [SOURCES] source.cc...)")
  endif()
  add_library(${target} MODULE ${sources})
  target_link_libraries(${target} PRIVATE perch::perch)
  set_target_properties(${target} PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_link_options(${target} PRIVATE "LINKER:--no-undefined")
  endif()
endfunction()
