add_library(perch_reports STATIC
  statistics.cc
  output_files.cc
  case_report.cc
  trace_csv.cc
  records_csv.cc
  mc_summary.cc
  progress.cc
  mc_run.cc
)
target_link_libraries(perch_reports PUBLIC perch_simulation nlohmann_json::nlohmann_json Boost::boost)
