# Tests for reports/forms/ (perch_report_forms).
perch_test(summary_report_test SOURCES summary_report_test.cc LIBS perch_reports GTest::gmock)
perch_test(sensitivity_report_test SOURCES sensitivity_report_test.cc LIBS perch_reports GTest::gmock)
perch_test(table_schema_test SOURCES table_schema_test.cc LIBS perch_reports GTest::gmock)
