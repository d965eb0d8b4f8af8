# Tests for reports/pages/ (perch_report_pages).
perch_test(html_report_test SOURCES html_report_test.cc LIBS perch_sweeps)
add_dependencies(html_report_test perch)  # the wind study runs through the binary
# perch report on tampered summary.json and sweep.json (issue 25 item 3).
add_test(NAME report_inputs_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report_inputs_test.sh $<TARGET_FILE:perch> ${CMAKE_SOURCE_DIR})
# The headline ranks every perturbation target by a screened, non-monotone effect; captions carry no
# raw mathtext; the failure map's legend is off the data (issue 26 items 1 and 9).
add_test(NAME headline_ranking_test
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/headline_ranking_test.py $<TARGET_FILE:perch> ${CMAKE_SOURCE_DIR})
set_tests_properties(headline_ranking_test PROPERTIES TIMEOUT 300)
