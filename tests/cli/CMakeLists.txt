# Tests for cli/ (cli/CMakeLists.txt): the commands in process, through perch_cli.
perch_test(mc_command_test SOURCES mc_command_test.cc LIBS perch_cli)
perch_test(gate_command_test SOURCES gate_command_test.cc LIBS perch_cli GTest::gmock)
# perch validate's warnings for dispersions that can leave no physical plant (issue 13).
add_test(NAME validate_warning_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/validate_warning_test.sh $<TARGET_FILE:perch> ${CMAKE_SOURCE_DIR})
