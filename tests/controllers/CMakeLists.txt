# Tests for controllers/ (controllers/CMakeLists.txt), one binary per source file, plus the
# example controller plugin that docs/controllers.md walks through. perch_engine brings the
# controllers whole-archive, so the built-in variants are registered in every binary.
set(PERCH_CONTROLLER_TEST_LIBS perch_engine GTest::gmock)

perch_test(registry_test SOURCES registry_test.cc LIBS ${PERCH_CONTROLLER_TEST_LIBS})
perch_test(mixer_test SOURCES mixer_test.cc LIBS ${PERCH_CONTROLLER_TEST_LIBS})
perch_test(tracking_test SOURCES tracking_test.cc LIBS ${PERCH_CONTROLLER_TEST_LIBS})
perch_test(reference_indexing_test SOURCES reference_indexing_test.cc LIBS ${PERCH_CONTROLLER_TEST_LIBS})
# The example controller plugin (controllers/examples/pid/, built out of tree by its own CMake
# project) compiled into the test binary: the test calls its entry point as the loader does.
perch_test(example_controller_test
           SOURCES ${PROJECT_SOURCE_DIR}/controllers/examples/pid/example_controllers.cc example_controller_test.cc
           LIBS ${PERCH_CONTROLLER_TEST_LIBS})
perch_test(tvlqr_test SOURCES tvlqr_test.cc LIBS ${PERCH_CONTROLLER_TEST_LIBS})
perch_test(option_table_test SOURCES option_table_test.cc LIBS ${PERCH_CONTROLLER_TEST_LIBS})
# The same example as a user builds it: perch installed into a temporary prefix, the example built
# out of tree against it, and the README's commands run with the installed perch (issue 28).
add_test(NAME plugin_example_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plugin_example_test.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}
                 ${CMAKE_COMMAND} ${CMAKE_CXX_COMPILER})
set_tests_properties(plugin_example_test PROPERTIES TIMEOUT 600)
