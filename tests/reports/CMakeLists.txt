# Tests for the reports/ rooms (reports/CMakeLists.txt), one sub-folder per room.
add_subdirectory(forms)
add_subdirectory(files)
add_subdirectory(gate)
add_subdirectory(pages)

# The study format (reports/study_schema.h): the schema agrees with the loader's tables, and
# docs/study.schema.json and docs/study-format.md are what `perch schema` prints now.
perch_test(study_schema_test SOURCES study_schema_test.cc LIBS perch_reports GTest::gmock)
add_test(NAME study_format_docs_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/study_format_docs_test.sh $<TARGET_FILE:perch> ${CMAKE_SOURCE_DIR})
