# Tests for reports/files/ (perch_report_files): the on-disk run format.
perch_test(json_fields_test SOURCES json_fields_test.cc LIBS perch_reports GTest::gmock)
perch_test(output_folder_test SOURCES output_folder_test.cc LIBS perch_reports)
perch_test(folder_identity_test SOURCES folder_identity_test.cc LIBS perch_reports)
perch_test(streamed_file_test SOURCES streamed_file_test.cc LIBS perch_reports)
perch_test(contact_spill_test SOURCES contact_spill_test.cc LIBS perch_reports GTest::gmock)
perch_test(records_checkpoint_test SOURCES records_checkpoint_test.cc LIBS perch_reports GTest::gmock)
perch_test(records_csv_test SOURCES records_csv_test.cc LIBS perch_reports)
# perch mc through the CLI: kill -9 and --resume, a changed study, a non-empty folder, a full disk
# (tests/reports/files/mc_interrupt_test.sh); mpirun -np 2 and --shard + merge against the threaded run.
add_test(NAME mc_interrupt_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mc_interrupt_test.sh $<TARGET_FILE:perch> ${CMAKE_SOURCE_DIR})
set_tests_properties(mc_interrupt_test PROPERTIES TIMEOUT 120)
# The same with --records csv.zst: a kill leaves a torn zstd frame, cut off like a torn CSV line.
add_test(NAME mc_interrupt_zst_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mc_interrupt_test.sh $<TARGET_FILE:perch> ${CMAKE_SOURCE_DIR} csv.zst)
set_tests_properties(mc_interrupt_zst_test PROPERTIES TIMEOUT 120)
# The same for a study whose controllers have memory (issue 27): records.csv with the optional
# controller_<state> columns, continuous and discrete, identical after kill -9 and --resume.
set(PERCH_STATEFUL_STUDY ${CMAKE_SOURCE_DIR}/tests/configs/stateful/stateful_mc.yaml)
add_test(NAME mc_interrupt_stateful_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mc_interrupt_test.sh $<TARGET_FILE:perch>
         ${CMAKE_SOURCE_DIR} csv ${PERCH_STATEFUL_STUDY} 8000)
set_tests_properties(mc_interrupt_stateful_test PROPERTIES TIMEOUT 120)
if(PERCH_HAVE_MPI)
  add_test(NAME mpi_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_test.sh $<TARGET_FILE:perch> ${CMAKE_SOURCE_DIR})
  set_tests_properties(mpi_test PROPERTIES TIMEOUT 120)
  # And with memory: --threads 1 = 2 = mpirun -np 2 = 3 shards merged, the 2 state columns in the header.
  add_test(NAME mpi_stateful_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_test.sh $<TARGET_FILE:perch> ${CMAKE_SOURCE_DIR}
           ${PERCH_STATEFUL_STUDY} 3000 2)
  set_tests_properties(mpi_stateful_test PROPERTIES TIMEOUT 120)
endif()
# perch merge on every shipped Monte Carlo study against the single run, byte for byte
# (tests/reports/files/mc_merge_test.sh).
add_test(NAME mc_merge_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mc_merge_test.sh $<TARGET_FILE:perch> ${CMAKE_SOURCE_DIR})
set_tests_properties(mc_merge_test PROPERTIES TIMEOUT 120)
# Memory independent of N: max RSS (run_info.json) at 200k samples within 8 MiB of 20k, summary.json
# without per-sample content (tests/reports/files/mc_memory_test.sh; about 30 s on 2 cores).
# Not under the sanitizers: ASan's shadow memory and quarantine are resident memory of their own.
if(NOT PERCH_SANITIZE)
  add_test(NAME mc_memory_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mc_memory_test.sh $<TARGET_FILE:perch> ${CMAKE_SOURCE_DIR})
  set_tests_properties(mc_memory_test PROPERTIES TIMEOUT 180)
endif()
# Every CSV perch writes through pandas, csv.DictReader and numpy.genfromtxt with no other arguments,
# against its Table Schema sidecar; --records csv.zst, failures and none (tests/reports/files/csv_readers_test.py).
add_test(NAME csv_readers_test COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/csv_readers_test.py $<TARGET_FILE:perch> ${CMAKE_SOURCE_DIR})
set_tests_properties(csv_readers_test PROPERTIES TIMEOUT 300)
# The Monte Carlo run into a folder (reports/files/run_folder.h), the library entry point of perch mc.
perch_test(run_folder_test SOURCES run_folder_test.cc LIBS perch_reports)
# The messages of perch merge and mc --resume (issue 25 item 12): shards of another seed or sample
# count, a full disk while merging, --resume on a merged folder, --until-halfwidth, --max-samples and
# --records changed on --resume (tests/reports/files/run_messages_test.sh).
add_test(NAME run_messages_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_messages_test.sh $<TARGET_FILE:perch> ${CMAKE_SOURCE_DIR})
set_tests_properties(run_messages_test PROPERTIES TIMEOUT 120)
# A study with a plugin law (tests/controllers/plugins/test_hold.cc, its absolute path written into
# the generated study): --threads 1 = 2 = mpirun -np 2 = 3 shards merged (issue 28).
file(GENERATE OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/plugin_mc.yaml"
     CONTENT "name: plugin_mc\nplugins: [$<TARGET_FILE:test_hold>]\ncontrollers:\n  - name: Hold\n    type: test_hold\n  - name: Mod\n    type: mod\nmonte_carlo:\n  seed: 11\n  perturbations:\n    u0_mps: !Uniform {min: -0.3, max: 0.3}\n    z0_m: !Uniform {min: -0.03, max: 0.03}\n")
if(PERCH_HAVE_MPI)
  add_test(NAME mpi_plugin_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_test.sh $<TARGET_FILE:perch> ${CMAKE_SOURCE_DIR}
           ${CMAKE_CURRENT_BINARY_DIR}/plugin_mc.yaml 3000)
  set_tests_properties(mpi_plugin_test PROPERTIES TIMEOUT 120)
endif()
