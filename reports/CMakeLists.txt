# reports/: what perch makes of a run, in four rooms, lowest first (tests/architecture/include_rules.py):
#   forms/  the text and JSON forms of results (summary.json, case tables, rare.json, sensitivity.json,
#           the Table Schema of every CSV): values in, text out, no files;
#   files/  the on-disk run format: the output folder, record and trace CSV, the records checkpoint,
#           contacts.bin, shard.json, merge, checked reads of user-editable JSON;
#   gate/   baselines, the gate and its record (a driver that runs samples and compares);
#   pages/  the HTML report, its assets and figures.py (run as a child process).
add_subdirectory(forms)
add_subdirectory(files)
add_subdirectory(gate)
add_subdirectory(pages)

# The study format's schema (reports/study_schema.h) and the one target the layers above link.
add_library(perch_reports STATIC
  study_schema.cc
)
target_link_libraries(perch_reports PUBLIC perch_report_pages perch_report_gate perch_report_files perch_report_forms)
