# cli/: the perch executable. The only layer that parses options (CLI11), prints, or knows exit
# codes: one file per subcommand (cli/commands.h), the shared helpers, the progress bar and the
# embedded default study. perch_cli holds all but main.cc, so that tests can drive the commands.
set(PERCH_DEFAULT_STUDY "${CMAKE_SOURCE_DIR}/configs/paper_mc.yaml")
get_filename_component(PERCH_DEFAULT_STUDY_NAME "${PERCH_DEFAULT_STUDY}" NAME)
file(READ "${PERCH_DEFAULT_STUDY}" PERCH_DEFAULT_STUDY_TEXT)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${PERCH_DEFAULT_STUDY}")
configure_file(embedded_config.cc.in "${CMAKE_CURRENT_BINARY_DIR}/embedded_config.cc" @ONLY)

add_library(perch_cli STATIC
  cli_support.cc
  progress.cc
  unknown_options.cc
  cases_command.cc
  simulate_command.cc
  validate_command.cc
  schema_command.cc
  mc_command.cc
  replay_command.cc
  merge_command.cc
  sweep_command.cc
  ablate_command.cc
  report_command.cc
  gate_command.cc
  sensitivity_command.cc
  rare_command.cc
  tune_command.cc
  "${CMAKE_CURRENT_BINARY_DIR}/embedded_config.cc"
)
# The libraries come as libperch.so (perch_library, the top CMakeLists.txt), which a plugin the
# study loads links too: one copy of perch's code and of its controller registry per process.
target_link_libraries(perch_cli PUBLIC perch_library CLI11::CLI11)

add_executable(perch main.cc)
# PERCH_PRIVATE_LIBDIR: where the install puts the optimised SUNDIALS, relative to the prefix, which
# the installed libperch.so finds through its $ORIGIN-relative RUNPATH and --version recognises
# (main.cc, OptimisedSundialsFolder). The installed perch finds libperch.so beside it the same way.
target_compile_definitions(perch PRIVATE PERCH_VERSION="${PROJECT_VERSION}"
                                         PERCH_SUNDIALS_PREFIX="${PERCH_SUNDIALS_PREFIX}"
                                         PERCH_PRIVATE_LIBDIR="${PERCH_PRIVATE_LIBDIR}"
                                         PERCH_SUNDIALS_INSTALLED=$<BOOL:${PERCH_SUNDIALS_OPTIMISED}>)
target_link_libraries(perch PRIVATE perch_cli)
set_target_properties(perch PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}"
                                       EXPORT_NAME perch_executable
                                       INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
