# reports/: what perch writes and reads back: record and trace CSV, summary.json, the mc run folder
# (records checkpoint, resume, shard description and merge), case tables, baselines and the gate,
# and the HTML report with reports/figures.py.
add_library(perch_reports STATIC
  output_files.cc
  output_folder.cc
  case_report.cc
  child_process.cc
  trace_csv.cc
  records_csv.cc
  records_checkpoint.cc
  summary_report.cc
  run_folder.cc
  contact_spill.cc
  shard_info.cc
  json_fields.cc
  mc_merge.cc
  baseline.cc
  gate.cc
  gate_record.cc
  html_report.cc
  ablation_report.cc
  report_assets.cc
  sensitivity_report.cc
  rare_report.cc
  table_schema.cc
  study_schema.cc
  zstd_frames.cc
)
target_link_libraries(perch_reports PUBLIC perch_engine nlohmann_json::nlohmann_json Boost::boost PRIVATE PkgConfig::ZSTD)
# The report runs reports/figures.py from the source tree.
set_source_files_properties(report_assets.cc PROPERTIES COMPILE_DEFINITIONS PERCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
