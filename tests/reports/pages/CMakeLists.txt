# Tests for reports/pages/ (perch_report_pages).
perch_test(html_report_test SOURCES html_report_test.cc LIBS perch_sweeps)
add_dependencies(html_report_test perch)  # the wind study runs through the binary
