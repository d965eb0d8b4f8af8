# Tests for engine/study/ (the study, its reader and its sections), one binary per source file.
perch_test(study_test SOURCES study_test.cc LIBS ${PERCH_ENGINE_TEST_LIBS})
# The section tables against the loader: keys, defaults, ranges and enum names.
perch_test(study_reader_test SOURCES study_reader_test.cc LIBS ${PERCH_ENGINE_TEST_LIBS})
perch_test(cases_file_test SOURCES cases_file_test.cc LIBS ${PERCH_ENGINE_TEST_LIBS} GTest::gmock)
perch_test(gate_spec_test SOURCES gate_spec_test.cc LIBS ${PERCH_ENGINE_TEST_LIBS})
perch_test(tune_spec_test SOURCES tune_spec_test.cc LIBS ${PERCH_ENGINE_TEST_LIBS})
perch_test(sweep_spec_test SOURCES sweep_spec_test.cc LIBS perch_sweeps)
# The plausibility refusals and warnings of a perching quadrotor (issue 26, item 5).
perch_test(plausibility_test SOURCES plausibility_test.cc LIBS ${PERCH_ENGINE_TEST_LIBS})
# The JSON Schema of `perch schema` against the loader, with Debian's python3-yaml and python3-jsonschema:
# every shipped config valid, every hostile one refused (or breaking a rule only perch checks).
add_test(NAME study_schema_py_test COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/study_schema_test.py $<TARGET_FILE:perch> ${CMAKE_SOURCE_DIR})
# Every key, one study each: the keys the schema describes are the loader's at every map, and a study
# giving one key is accepted by perch validate and by the schema (issue 26, item 6).
# The third argument: a plugin for the top-level `plugins:` key (tests/controllers/plugins/test_hold.cc).
add_test(NAME study_schema_keys_py_test COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/study_schema_keys_test.py $<TARGET_FILE:perch> ${CMAKE_SOURCE_DIR} $<TARGET_FILE:test_hold>)
