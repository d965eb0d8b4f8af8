# Tests for engine/ (engine/CMakeLists.txt), one binary per source file. Every test links
# perch_engine, which brings perch_core and, whole-archive, perch_controllers; gmock is
# linked for its string matchers (HasSubstr) only.
set(PERCH_ENGINE_TEST_LIBS perch_engine GTest::gmock)
add_subdirectory(core)
add_subdirectory(sampling)
add_subdirectory(study)

perch_test(simulator_test SOURCES simulator_test.cc LIBS ${PERCH_ENGINE_TEST_LIBS})
perch_test(closed_loop_test SOURCES closed_loop_test.cc LIBS ${PERCH_ENGINE_TEST_LIBS})
perch_test(controller_memory_test SOURCES controller_memory_test.cc LIBS ${PERCH_ENGINE_TEST_LIBS})
perch_test(simulation_options_test SOURCES simulation_options_test.cc LIBS ${PERCH_ENGINE_TEST_LIBS})
# Compares the fixed vector with SUNDIALS' serial one directly, so it sees SUNDIALS itself.
perch_test(fixed_vector_test SOURCES fixed_vector_test.cc
           LIBS ${PERCH_ENGINE_TEST_LIBS} SUNDIALS::nvecserial_shared SUNDIALS::generic_shared)
# Interposes malloc for its own binary to count allocations on the per-sample path.
# It replaces malloc for its own binary, which cannot coexist with AddressSanitizer's allocator.
if(NOT PERCH_SANITIZE)
  perch_test(run_allocation_test SOURCES run_allocation_test.cc LIBS ${PERCH_ENGINE_TEST_LIBS})
endif()
perch_test(success_test SOURCES success_test.cc LIBS ${PERCH_ENGINE_TEST_LIBS})
perch_test(study_overrides_test SOURCES study_overrides_test.cc LIBS ${PERCH_ENGINE_TEST_LIBS})
perch_test(run_test SOURCES run_test.cc LIBS ${PERCH_ENGINE_TEST_LIBS})
perch_test(sensitivity_test SOURCES sensitivity_test.cc LIBS perch_engine)
# The hostile-config corpus (tests/configs/hostile), in process and through the perch binary.
perch_test(hostile_configs_test SOURCES hostile_configs_test.cc LIBS ${PERCH_ENGINE_TEST_LIBS})
add_dependencies(hostile_configs_test perch)
perch_test(rare_event_test SOURCES rare_event_test.cc LIBS perch_engine)
