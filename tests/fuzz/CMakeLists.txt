# The config-loader fuzz targets (PERCH_FUZZ=ON, clang only; see .ci/fuzz.sh): config_fuzz from the
# shipped and hostile studies, plugins_fuzz from studies with `plugins:` (the same loader; its
# corpus differs), set_fuzz with --set arguments on a fixed study. None calls dlopen
# (fuzz_plugin_opener.h).
foreach(target config_fuzz plugins_fuzz)
  add_executable(${target} config_fuzz.cc)
endforeach()
add_executable(set_fuzz set_fuzz.cc)
foreach(target config_fuzz plugins_fuzz set_fuzz)
  target_link_libraries(${target} PRIVATE perch_engine)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
