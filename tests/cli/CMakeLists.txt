# Tests for cli/ (cli/CMakeLists.txt): the commands in process, through perch_cli.
perch_test(mc_command_test SOURCES mc_command_test.cc LIBS perch_cli)
perch_test(gate_command_test SOURCES gate_command_test.cc LIBS perch_cli GTest::gmock)
