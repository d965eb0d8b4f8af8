# reports/forms/: the text and JSON forms of results: summary.json and the printed summary, the case
# table, rare.json, sensitivity.json and the Table Schema every CSV's sidecar is written from.
add_library(perch_report_forms STATIC
  summary_report.cc
  case_report.cc
  rare_report.cc
  sensitivity_report.cc
  table_schema.cc
  run_result_fields.cc
  controller_state_fields.cc
)
target_link_libraries(perch_report_forms PUBLIC perch_engine nlohmann_json::nlohmann_json Boost::boost)
