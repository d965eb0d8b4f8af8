# Tests for controllers/ (controllers/CMakeLists.txt), one binary per source file, plus the
# example user controller that docs/controllers.md points to. perch_engine brings the
# controllers whole-archive, so the built-in variants are registered in every binary.
set(PERCH_CONTROLLER_TEST_LIBS perch_engine GTest::gmock)

perch_test(registry_test SOURCES registry_test.cc LIBS ${PERCH_CONTROLLER_TEST_LIBS})
perch_test(mixer_test SOURCES mixer_test.cc LIBS ${PERCH_CONTROLLER_TEST_LIBS})
perch_test(tracking_test SOURCES tracking_test.cc LIBS ${PERCH_CONTROLLER_TEST_LIBS})
perch_test(reference_indexing_test SOURCES reference_indexing_test.cc LIBS ${PERCH_CONTROLLER_TEST_LIBS})
# A user's controller is just one more source file in the binary: its static registration runs
# before main, and a study can then name its type.
perch_test(example_controller_test SOURCES example_controller.cc example_controller_test.cc
           LIBS ${PERCH_CONTROLLER_TEST_LIBS})
perch_test(tvlqr_test SOURCES tvlqr_test.cc LIBS ${PERCH_CONTROLLER_TEST_LIBS})
perch_test(option_table_test SOURCES option_table_test.cc LIBS ${PERCH_CONTROLLER_TEST_LIBS})
