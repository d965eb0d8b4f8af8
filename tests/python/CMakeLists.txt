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
