# perch's Python module: the extension perch._perch (perch_module.cc) and the package beside it
# (perch/__init__.py), both into ${CMAKE_BINARY_DIR}/python/perch, so that
# `PYTHONPATH=build/python /usr/bin/python3 -c "import perch"` works. A layer beside cli/: it links
# the libraries and nothing links it.
# NO_EXTRAS: no link-time optimisation of the module (the libraries it links are built without it).
pybind11_add_module(perch_python MODULE NO_EXTRAS perch_module.cc python_law.cc)
# libperch.so, as the perch executable and a loaded plugin: one controller registry per process.
target_link_libraries(perch_python PRIVATE perch_library)
target_compile_definitions(perch_python PRIVATE PERCH_VERSION="${PROJECT_VERSION}")
set_target_properties(perch_python PROPERTIES OUTPUT_NAME _perch
                                              LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/python/perch")
# The pure-Python part, copied at every build (a changed __init__.py is picked up without configuring).
add_custom_command(TARGET perch_python POST_BUILD
                   COMMAND ${CMAKE_COMMAND} -E copy_if_different "${CMAKE_CURRENT_SOURCE_DIR}/perch/__init__.py"
                           "${CMAKE_BINARY_DIR}/python/perch/__init__.py")

