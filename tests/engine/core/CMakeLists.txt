# Tests for engine/core/ (engine/core/CMakeLists.txt), one binary per source file. The model tests
# link perch_engine for the tight-tolerance reference runs; gmock is for its string matchers.
set(PERCH_CORE_TEST_LIBS perch_engine GTest::gmock)

perch_test(format_test SOURCES format_test.cc LIBS ${PERCH_CORE_TEST_LIBS})
perch_test(vehicle_test SOURCES vehicle_test.cc LIBS ${PERCH_CORE_TEST_LIBS})
perch_test(model_test SOURCES model_test.cc LIBS ${PERCH_CORE_TEST_LIBS})
perch_test(wind_test SOURCES wind_test.cc LIBS ${PERCH_CORE_TEST_LIBS})
perch_test(flight_computer_test SOURCES flight_computer_test.cc LIBS ${PERCH_CORE_TEST_LIBS})
# The plan is checked against Gauss-Kronrod quadrature from Boost (header-only).
perch_test(plan_test SOURCES plan_test.cc LIBS ${PERCH_CORE_TEST_LIBS} Boost::boost)
perch_test(perturbation_test SOURCES perturbation_test.cc LIBS ${PERCH_CORE_TEST_LIBS})
perch_test(config_reader_test SOURCES config_reader_test.cc LIBS ${PERCH_CORE_TEST_LIBS})
perch_test(statistics_test SOURCES statistics_test.cc LIBS perch_core)
perch_test(hash_test SOURCES hash_test.cc LIBS perch_core)
perch_test(text_file_test SOURCES text_file_test.cc LIBS perch_core)
