# Tests for engine/ (engine/CMakeLists.txt), one binary per source file. Every test links
# perch_engine, which brings perch_core and, whole-archive, perch_controllers; gmock is
# linked for its string matchers (HasSubstr) only.
set(PERCH_ENGINE_TEST_LIBS perch_engine GTest::gmock)
add_subdirectory(core)
add_subdirectory(sampling)

perch_test(simulator_test SOURCES simulator_test.cc LIBS ${PERCH_ENGINE_TEST_LIBS})
perch_test(closed_loop_test SOURCES closed_loop_test.cc LIBS ${PERCH_ENGINE_TEST_LIBS})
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
perch_test(study_test SOURCES study_test.cc LIBS ${PERCH_ENGINE_TEST_LIBS})
# The section tables against the loader: keys, defaults, ranges and enum names.
perch_test(study_reader_test SOURCES study_reader_test.cc LIBS ${PERCH_ENGINE_TEST_LIBS})
perch_test(study_overrides_test SOURCES study_overrides_test.cc LIBS ${PERCH_ENGINE_TEST_LIBS})
perch_test(gate_spec_test SOURCES gate_spec_test.cc LIBS ${PERCH_ENGINE_TEST_LIBS})
perch_test(tune_spec_test SOURCES tune_spec_test.cc LIBS ${PERCH_ENGINE_TEST_LIBS})
perch_test(run_test SOURCES run_test.cc LIBS ${PERCH_ENGINE_TEST_LIBS})
perch_test(sensitivity_test SOURCES sensitivity_test.cc LIBS perch_engine)
# The hostile-config corpus (tests/configs/hostile), in process and through the perch binary.
perch_test(hostile_configs_test SOURCES hostile_configs_test.cc LIBS ${PERCH_ENGINE_TEST_LIBS})
add_dependencies(hostile_configs_test perch)
# The JSON Schema of `perch schema` against the loader, with Debian's python3-yaml and python3-jsonschema:
# every shipped config valid, every hostile one refused (or breaking a rule only perch checks).
add_test(NAME study_schema_py_test COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/study_schema_test.py $<TARGET_FILE:perch> ${CMAKE_SOURCE_DIR})
perch_test(sweep_spec_test SOURCES sweep_spec_test.cc LIBS perch_sweeps)
perch_test(rare_event_test SOURCES rare_event_test.cc LIBS perch_engine)
