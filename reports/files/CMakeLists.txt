# reports/files/: the on-disk run format: the output folder of every writing command, record and
# trace CSV, the records checkpoint with its zstd frames, contacts.bin and failures.csv, the perch mc
# run folder (resume), shard.json and merge, and checked reads of user-editable JSON.
add_library(perch_report_files STATIC
  output_files.cc
  streamed_file.cc
  output_folder.cc
  trace_csv.cc
  records_csv.cc
  records_checkpoint.cc
  run_folder.cc
  run_info.cc
  contact_spill.cc
  shard_info.cc
  json_fields.cc
  mc_merge.cc
  rare_folder.cc
  folder_identity.cc
  zstd_frames.cc
)
target_link_libraries(perch_report_files PUBLIC perch_report_forms PRIVATE PkgConfig::ZSTD)
