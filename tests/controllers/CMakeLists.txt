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
# Skipped (77) in a sanitizer build, which is not installed for use outside the tree (as
# package_install_test); plugin_loader_test runs the loader under the sanitizers.
add_test(NAME plugin_example_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plugin_example_test.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}
                 ${CMAKE_COMMAND} ${CMAKE_CXX_COMPILER} $<IF:$<BOOL:${PERCH_SANITIZE}>,ON,OFF>)
set_tests_properties(plugin_example_test PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)

# The plugin loader's test, on plugins built here as a user builds one (perch_add_controller_plugin,
# controllers/perchPlugin.cmake, against the in-tree libperch): one well-formed
# (tests/controllers/plugins/test_hold.cc) and one per refusal (refused_plugins.cc, once per
# PERCH_TEST_PLUGIN_KIND). The test links libperch (perch::perch), never the static libraries: a
# process with both would hold two controller registries.
set(PERCH_TEST_PLUGIN_DIR "${CMAKE_CURRENT_BINARY_DIR}/plugins")
perch_add_controller_plugin(test_hold SOURCES plugins/test_hold.cc)
set(PERCH_TEST_PLUGINS test_hold)
foreach(kind api_version not_a_plugin no_entry registers_nothing clash_shipped clash_plugin static_registration
             entry_throws twice)
  perch_add_controller_plugin(plugin_${kind} SOURCES plugins/refused_plugins.cc)
  target_compile_definitions(plugin_${kind} PRIVATE PERCH_TEST_PLUGIN_KIND=${kind})
  list(APPEND PERCH_TEST_PLUGINS plugin_${kind})
endforeach()
set_target_properties(${PERCH_TEST_PLUGINS} PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${PERCH_TEST_PLUGIN_DIR}")
perch_test(plugin_loader_test SOURCES plugin_loader_test.cc LIBS perch::perch GTest::gmock)
target_compile_definitions(plugin_loader_test PRIVATE PERCH_TEST_PLUGIN_DIR="${PERCH_TEST_PLUGIN_DIR}")
add_dependencies(plugin_loader_test ${PERCH_TEST_PLUGINS})
perch_test(fuzz_plugin_opener_test SOURCES fuzz_plugin_opener_test.cc LIBS ${PERCH_CONTROLLER_TEST_LIBS})
