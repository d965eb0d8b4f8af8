# Byte identity of every output of every shipped config (tests/golden/golden_test.sh); run_info.json
# aside. A change that alters outputs on purpose updates hashes.sha256 in the same commit.
add_test(NAME golden_output_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/golden_test.sh $<TARGET_FILE:perch> ${CMAKE_SOURCE_DIR})
set_tests_properties(golden_output_test PROPERTIES TIMEOUT 300)
