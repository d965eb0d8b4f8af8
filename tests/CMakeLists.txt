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
add_subdirectory(golden)
add_subdirectory(benchmarks)  # perch_benchmark: built, not registered with CTest
