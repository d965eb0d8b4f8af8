# Tests for the perch_reports library (reports/CMakeLists.txt).
perch_test(statistics_test SOURCES statistics_test.cc LIBS perch_reports)
perch_test(mc_run_test SOURCES mc_run_test.cc LIBS perch_reports)
