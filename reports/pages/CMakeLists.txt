# reports/pages/: the HTML report (html_report), the ablation page, the report's assets (the data
# files and figures.py, run as a child process).
add_library(perch_report_pages STATIC
  html_report.cc
  ablation_report.cc
  report_assets.cc
  child_process.cc
)
target_link_libraries(perch_report_pages PUBLIC perch_report_files)
# The report runs reports/pages/figures.py from the source tree.
set_source_files_properties(report_assets.cc PROPERTIES COMPILE_DEFINITIONS PERCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
