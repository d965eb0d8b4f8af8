# reports/gate/: baselines (a driver that runs samples), the gate's comparison and its record.
add_library(perch_report_gate STATIC
  baseline.cc
  gate.cc
  gate_record.cc
)
target_link_libraries(perch_report_gate PUBLIC perch_report_files)
