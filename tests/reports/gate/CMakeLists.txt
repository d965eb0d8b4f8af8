# Tests for reports/gate/ (perch_report_gate).
perch_test(baseline_test SOURCES baseline_test.cc LIBS perch_reports GTest::gmock)
perch_test(gate_test SOURCES gate_test.cc LIBS perch_reports GTest::gmock)
perch_test(gate_record_test SOURCES gate_record_test.cc LIBS perch_reports GTest::gmock)
