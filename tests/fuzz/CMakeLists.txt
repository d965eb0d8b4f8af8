# The config-loader fuzz target (PERCH_FUZZ=ON, clang only; see .ci/fuzz.sh).
add_executable(config_fuzz config_fuzz.cc)
target_link_libraries(config_fuzz PRIVATE perch_engine)
target_link_options(config_fuzz PRIVATE -fsanitize=fuzzer)
