find_package(GTest REQUIRED)
include(GoogleTest)

# perch_test(NAME SOURCES... LIBS libs...): one GoogleTest binary registered with CTest.
function(perch_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE PERCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                             PERCH_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

add_subdirectory(engine)
add_subdirectory(controllers)
add_subdirectory(sweeps)
add_subdirectory(reports)
add_subdirectory(cli)
add_subdirectory(golden)
# The Python module's tests: only where it was built, and never under ASan (.ci/sanitize.sh).
if(TARGET perch_python AND NOT PERCH_SANITIZE)
  add_subdirectory(python)
endif()
add_subdirectory(benchmarks)  # perch_benchmark: built, not registered with CTest

# The architecture rules (tests/architecture/include_rules.py): layer order of every #include,
# printing and CLI11 only in cli/, CMake targets per folder, third-party headers where they belong;
# the self-test plants an engine -> reports include in a copy of the tree and must see it refused.
add_test(NAME include_rules_test
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/architecture/include_rules.py --self-test ${CMAKE_SOURCE_DIR})
# The size rules (tests/architecture/size_rules.py): no production file over 800 lines, no function
# body over 100 (issue 24); the self-test plants a long function and checks it is caught.
add_test(NAME size_rules_test
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/architecture/size_rules.py --self-test ${CMAKE_SOURCE_DIR})
