# The Python module's tests, with Debian's interpreter (the one the module is built for). Not in the
# sanitizer build (tests/CMakeLists.txt): ASan does not load into an unsanitized interpreter.
add_test(NAME python_module_test
         COMMAND ${PERCH_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/perch_module_test.py
                 ${CMAKE_BINARY_DIR}/python $<TARGET_FILE:perch> ${CMAKE_SOURCE_DIR})
set_tests_properties(python_module_test PROPERTIES TIMEOUT 600)
add_test(NAME python_module_limits_test
         COMMAND ${PERCH_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/perch_module_limits_test.py
                 ${CMAKE_BINARY_DIR}/python $<TARGET_FILE:perch> ${CMAKE_SOURCE_DIR})
set_tests_properties(python_module_limits_test PROPERTIES TIMEOUT 600)
# Python laws against the example plugin's, built here from controllers/examples/pid/ (issue 29).
perch_add_controller_plugin(python_test_example_pid SOURCES ${CMAKE_SOURCE_DIR}/controllers/examples/pid/example_controllers.cc)
add_test(NAME python_law_test
         COMMAND ${PERCH_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python_law_test.py
                 ${CMAKE_BINARY_DIR}/python $<TARGET_FILE:python_test_example_pid>)
set_tests_properties(python_law_test PROPERTIES TIMEOUT 300)
