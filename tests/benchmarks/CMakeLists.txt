# perch's speed benchmark: built with the project, never run by CTest (timings are not tests).
#   bash setup.sh build && build/perch_benchmark        (docs/performance.md)
add_executable(perch_benchmark perch_benchmark.cc)
target_link_libraries(perch_benchmark PRIVATE perch_reports Boost::boost)
target_compile_definitions(perch_benchmark PRIVATE
  PERCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  PERCH_NAIVE_CVODE_PATH="$<TARGET_FILE:perch_naive_cvode>")
set_target_properties(perch_benchmark PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}")
add_dependencies(perch_benchmark perch_naive_cvode)

# The baselines on Debian's own libsundials (compiled without optimisation). One process cannot
# hold both SUNDIALS copies (same symbols, same sonames), so this executable never links a target
# that brings the optimised one: perch's simulation sources, and those of the controllers and of
# perch_ode (which use CVODES too), are compiled into it against the system headers, and the
# system libraries are linked by path.
set(PERCH_SYSTEM_LIBDIR "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}")
set(PERCH_NAIVE_SOURCES naive_cvode.cc
  ${CMAKE_SOURCE_DIR}/engine/simulator.cc ${CMAKE_SOURCE_DIR}/engine/fixed_vector.cc ${CMAKE_SOURCE_DIR}/engine/run_memory.cc
  ${CMAKE_SOURCE_DIR}/engine/closed_loop.cc ${CMAKE_SOURCE_DIR}/engine/simulation_options.cc
  ${CMAKE_SOURCE_DIR}/engine/run.cc ${CMAKE_SOURCE_DIR}/engine/success.cc)
# The study's sources (engine/study/, an object library's list) are compiled in with the rest.
get_target_property(PERCH_STUDY_SOURCES perch_study SOURCES)
foreach(source ${PERCH_STUDY_SOURCES})
  list(APPEND PERCH_NAIVE_SOURCES "${CMAKE_SOURCE_DIR}/engine/study/${source}")
endforeach()
foreach(library perch_controllers perch_ode)
  if(TARGET ${library})
    get_target_property(library_dir ${library} SOURCE_DIR)
    get_target_property(library_sources ${library} SOURCES)
    foreach(source ${library_sources})
      list(APPEND PERCH_NAIVE_SOURCES "${library_dir}/${source}")
    endforeach()
  endif()
endforeach()
add_executable(perch_naive_cvode ${PERCH_NAIVE_SOURCES})
target_include_directories(perch_naive_cvode PRIVATE /usr/include/suitesparse)
target_link_libraries(perch_naive_cvode PRIVATE perch_core perch_sampling
  ${PERCH_SYSTEM_LIBDIR}/libsundials_cvodes.so ${PERCH_SYSTEM_LIBDIR}/libsundials_arkode.so
  ${PERCH_SYSTEM_LIBDIR}/libsundials_nvecserial.so
  ${PERCH_SYSTEM_LIBDIR}/libsundials_sunlinsoldense.so ${PERCH_SYSTEM_LIBDIR}/libsundials_sunmatrixdense.so
  ${PERCH_SYSTEM_LIBDIR}/libsundials_sunnonlinsolfixedpoint.so ${PERCH_SYSTEM_LIBDIR}/libsundials_sunlinsolklu.so
  ${PERCH_SYSTEM_LIBDIR}/libsundials_sunmatrixsparse.so)
set_target_properties(perch_naive_cvode PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}")

# Issue 15's 10^6 and 10^7-sample GTC+Mod runs: wall time and max RSS (tests/benchmarks/scale_benchmark.sh).
# Opt-in (`cmake --build build --target benchmark_scale`), never in CTest: about 12 minutes on 2 cores.
add_custom_target(benchmark_scale
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scale_benchmark.sh $<TARGET_FILE:perch>
  DEPENDS perch
  USES_TERMINAL
  COMMENT "perch mc at 10^6 and 10^7 samples (GTC+Mod): wall time and max RSS")
