# Tests for cli/ (cli/CMakeLists.txt): the commands in process, through perch_cli.
perch_test(gate_command_test SOURCES gate_command_test.cc LIBS perch_cli GTest::gmock)
# perch replay RUN_DIR against the records of every kind of folder (tests/cli/replay_test.py).
add_test(NAME replay_test COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/replay_test.py $<TARGET_FILE:perch> ${CMAKE_SOURCE_DIR})
set_tests_properties(replay_test PROPERTIES TIMEOUT 180)
# Every subcommand's --help shows one example it accepts (issue 17).
add_test(NAME help_examples_test
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/help_examples_test.py $<TARGET_FILE:perch> ${CMAKE_SOURCE_DIR})
# perch validate's warnings for dispersions that can leave no physical plant (issue 13).
add_test(NAME validate_warning_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/validate_warning_test.sh $<TARGET_FILE:perch> ${CMAKE_SOURCE_DIR})
# Without --out, every command writes its own sub-folder of perch-out/<study> (issue 26, item 8).
add_test(NAME default_folders_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/default_folders_test.sh $<TARGET_FILE:perch> ${CMAKE_SOURCE_DIR})
# perch ablate: files, the study it ran against perch mc, bad controllers, a foreign folder, Ctrl-C.
add_test(NAME ablate_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ablate_test.sh $<TARGET_FILE:perch> ${CMAKE_SOURCE_DIR})
set_tests_properties(ablate_test PROPERTIES TIMEOUT 120)
# Files, numbers and JSON that must be refused: FIFOs, devices, oversized files, an edited cases file
# on resume, malformed shard.json/summary.json/baseline values, numeric options (issue 14).
add_test(NAME bad_inputs_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs_test.sh $<TARGET_FILE:perch> ${CMAKE_SOURCE_DIR})
set_tests_properties(bad_inputs_test PROPERTIES TIMEOUT 300)
# The output-folder rules of every writing command: lock, manifest, --force, special files, outputs
# onto inputs, SIGTERM (tests/cli/output_folder_test.py, issue 14).
add_test(NAME output_folder_rules_test
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/output_folder_test.py $<TARGET_FILE:perch> ${CMAKE_SOURCE_DIR})
set_tests_properties(output_folder_rules_test PROPERTIES TIMEOUT 600)
# Every subcommand against a table of hostile paths: directory, FIFO, device, symlink loop, dangling
# symlink, read-only mount, a file not perch's, an input used as output (issue 14).
add_test(NAME hostile_paths_test
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/hostile_paths_test.py $<TARGET_FILE:perch> ${CMAKE_SOURCE_DIR})
set_tests_properties(hostile_paths_test PROPERTIES TIMEOUT 900)
# Outputs of one kind never replace another kind's, and no two outputs share a name (issue 25, 9-10).
add_test(NAME output_kinds_test
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/output_kinds_test.py $<TARGET_FILE:perch> ${CMAKE_SOURCE_DIR})
set_tests_properties(output_kinds_test PROPERTIES TIMEOUT 300)

# A build configured with setup.sh's optimised SUNDIALS must also run it: once, a SUNDIALS_DIR
# cached from before that copy existed linked Debian's -O0 library while --version said optimised.
if(PERCH_SUNDIALS_OPTIMISED)
  add_test(NAME optimised_sundials_loaded_test
           COMMAND sh -c "out=$(\"$1\" --version) && echo \"$out\" && case \"$out\" in *'SUNDIALS: optimised build'*) ;; *) exit 1 ;; esac"
                   _ $<TARGET_FILE:perch>)
endif()
# perch tune through the binary: tuned.yaml runs, the held-out rates are a plain perch mc's with the
# validation seed, bad input, Ctrl-C (tests/cli/tune_test.py, issue 16).
add_test(NAME tune_test COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tune_test.py $<TARGET_FILE:perch> ${CMAKE_SOURCE_DIR})
set_tests_properties(tune_test PROPERTIES TIMEOUT 300)
# The exit code of every subcommand on bad input (2) and on a run-time failure (3): the one table of
# cli/cli_support.cc (ExitCodeOf) over the libraries' Status (tests/cli/exit_codes_test.sh, issue 24).
add_test(NAME exit_codes_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/exit_codes_test.sh $<TARGET_FILE:perch> ${CMAKE_SOURCE_DIR})
set_tests_properties(exit_codes_test PROPERTIES TIMEOUT 300)
# perch sweep refuses a grid that cannot fit the machine's memory up front, and answers SIGTERM on
# a 2049 x 2049 grid within 2 s (issue 25 item 4).
add_test(NAME sweep_memory_test
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/sweep_memory_test.py $<TARGET_FILE:perch> ${CMAKE_SOURCE_DIR})
# Alone: the SIGTERM latency it measures is wall time.
set_tests_properties(sweep_memory_test PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)
# The installed perch and its CMake package: cmake --install into a temporary prefix, the installed
# perch runs its own SUNDIALS and figures, and a project outside the tree builds and loads a plugin
# against it (tests/cli/package_install_test.sh, issue 28; docs/install.md). Skipped (77) under ASan.
add_test(NAME package_install_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package_install_test.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}
                 ${CMAKE_COMMAND} $<IF:$<BOOL:${PERCH_SUNDIALS_OPTIMISED}>,ON,OFF> $<IF:$<BOOL:${PERCH_SANITIZE}>,ON,OFF>)
set_tests_properties(package_install_test PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)
# A plugin is one of a run's inputs: resume, replay and merge refuse a changed one, the gate names
# both builds, a refused plugin writes nothing (tests/cli/plugin_identity_test.py, issue 28).
add_test(NAME plugin_identity_test
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plugin_identity_test.py $<TARGET_FILE:perch> $<TARGET_FILE:test_hold>)
set_tests_properties(plugin_identity_test PROPERTIES TIMEOUT 180)
# --set KEY=VALUE on every subcommand that takes a study (tests/cli/set_option_test.sh, issue 29).
add_test(NAME set_option_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/set_option_test.sh $<TARGET_FILE:perch> ${CMAKE_SOURCE_DIR})
set_tests_properties(set_option_test PROPERTIES TIMEOUT 180)
