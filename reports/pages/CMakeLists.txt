# reports/pages/: the HTML report (html_report), the ablation page, the report's assets (the data
# files and figures.py, run as a child process).
add_library(perch_report_pages STATIC
  html_report.cc
  report_inputs.cc
  ablation_report.cc
  report_assets.cc
  child_process.cc
)
target_link_libraries(perch_report_pages PUBLIC perch_report_files)
# The report runs figures.py from an installed perch's share/perch, else from the build tree's copy
# (made here, at configure time: an installed perch has no source tree; LocateFiguresScript).
set(PERCH_BUILD_FIGURES_SCRIPT "${CMAKE_BINARY_DIR}/share/perch/figures.py")
configure_file(figures.py "${PERCH_BUILD_FIGURES_SCRIPT}" COPYONLY)
set_source_files_properties(report_assets.cc PROPERTIES
                            COMPILE_DEFINITIONS PERCH_BUILD_FIGURES_SCRIPT="${PERCH_BUILD_FIGURES_SCRIPT}")
install(FILES figures.py DESTINATION share/perch)
