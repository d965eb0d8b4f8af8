# Tests for the perch_reports library (reports/CMakeLists.txt).

perch_test(baseline_test SOURCES baseline_test.cc LIBS perch_reports GTest::gmock)
perch_test(gate_test SOURCES gate_test.cc LIBS perch_reports GTest::gmock)
perch_test(gate_record_test SOURCES gate_record_test.cc LIBS perch_reports GTest::gmock)
perch_test(json_fields_test SOURCES json_fields_test.cc LIBS perch_reports GTest::gmock)
# The study format (reports/study_schema.h): the schema agrees with the loader's tables, and
# docs/study.schema.json and docs/study-format.md are what `perch schema` prints now.
perch_test(study_schema_test SOURCES study_schema_test.cc LIBS perch_reports GTest::gmock)
add_test(NAME study_format_docs_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/study_format_docs_test.sh $<TARGET_FILE:perch> ${CMAKE_SOURCE_DIR})
# perch mc through the CLI: kill -9 and --resume, a changed study, a non-empty folder, a full disk
# (tests/reports/mc_interrupt_test.sh); mpirun -np 2 and --shard + merge against the threaded run.
add_test(NAME mc_interrupt_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mc_interrupt_test.sh $<TARGET_FILE:perch> ${CMAKE_SOURCE_DIR})
set_tests_properties(mc_interrupt_test PROPERTIES TIMEOUT 120)
# The same with --records csv.zst: a kill leaves a torn zstd frame, cut off like a torn CSV line.
add_test(NAME mc_interrupt_zst_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mc_interrupt_test.sh $<TARGET_FILE:perch> ${CMAKE_SOURCE_DIR} csv.zst)
set_tests_properties(mc_interrupt_zst_test PROPERTIES TIMEOUT 120)
if(PERCH_HAVE_MPI)
  add_test(NAME mpi_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_test.sh $<TARGET_FILE:perch> ${CMAKE_SOURCE_DIR})
  set_tests_properties(mpi_test PROPERTIES TIMEOUT 120)
endif()
perch_test(output_folder_test SOURCES output_folder_test.cc LIBS perch_reports)
# The Monte Carlo run into a folder (reports/run_folder.h), the library entry point of perch mc.
perch_test(run_folder_test SOURCES run_folder_test.cc LIBS perch_reports)
perch_test(html_report_test SOURCES html_report_test.cc LIBS perch_sweeps)
add_dependencies(html_report_test perch)  # the wind study runs through the binary
perch_test(sensitivity_report_test SOURCES sensitivity_report_test.cc LIBS perch_reports GTest::gmock)
# perch merge on every shipped Monte Carlo study against the single run, byte for byte
# (tests/reports/mc_merge_test.sh).
add_test(NAME mc_merge_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mc_merge_test.sh $<TARGET_FILE:perch> ${CMAKE_SOURCE_DIR})
set_tests_properties(mc_merge_test PROPERTIES TIMEOUT 120)
perch_test(summary_report_test SOURCES summary_report_test.cc LIBS perch_reports GTest::gmock)
perch_test(contact_spill_test SOURCES contact_spill_test.cc LIBS perch_reports GTest::gmock)
# Memory independent of N: max RSS (run_info.json) at 200k samples within 8 MiB of 20k, summary.json
# without per-sample content (tests/reports/mc_memory_test.sh; about 30 s on 2 cores).
# Not under the sanitizers: ASan's shadow memory and quarantine are resident memory of their own.
if(NOT PERCH_SANITIZE)
  add_test(NAME mc_memory_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mc_memory_test.sh $<TARGET_FILE:perch> ${CMAKE_SOURCE_DIR})
  set_tests_properties(mc_memory_test PROPERTIES TIMEOUT 180)
endif()
# Every CSV perch writes through pandas, csv.DictReader and numpy.genfromtxt with no other arguments,
# against its Table Schema sidecar; --records csv.zst, failures and none (tests/reports/csv_readers_test.py).
add_test(NAME csv_readers_test COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/csv_readers_test.py $<TARGET_FILE:perch> ${CMAKE_SOURCE_DIR})
set_tests_properties(csv_readers_test PROPERTIES TIMEOUT 300)
perch_test(table_schema_test SOURCES table_schema_test.cc LIBS perch_reports GTest::gmock)
perch_test(records_checkpoint_test SOURCES records_checkpoint_test.cc LIBS perch_reports GTest::gmock)
