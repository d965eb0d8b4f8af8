cmake_minimum_required(VERSION 3.25)
project(perch VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# Results must be bit-identical across machines: no -march=native, no -ffast-math, and no
# fused multiply-add contraction (which would change rounding depending on the target).
add_compile_options(-ffp-contract=off -fno-fast-math -Wall -Wextra)

option(PERCH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(PERCH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# libFuzzer on the config loader (clang only): every object is instrumented for coverage and
# checked by ASan and UBSan; the target is tests/fuzz/config_fuzz (.ci/fuzz.sh runs it).
option(PERCH_FUZZ "Build the libFuzzer target tests/fuzz/config_fuzz (needs clang)" OFF)
if(PERCH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "PERCH_FUZZ=ON needs clang (CC=clang CXX=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Prefer the optimised SUNDIALS that setup.sh builds from Debian's source package.
set(PERCH_SUNDIALS_PREFIX "${CMAKE_SOURCE_DIR}/.deps/sundials" CACHE PATH "Project-local SUNDIALS build")
# Looked for afresh at every configure: a SUNDIALS_DIR cached by an earlier one (Debian's, from
# before the optimised copy was built) would otherwise win over PATHS, and perch would link the
# -O0 library for good while calling itself optimised.
unset(SUNDIALS_DIR CACHE)
if(EXISTS "${PERCH_SUNDIALS_PREFIX}/.perch-built-arkode")
  find_package(SUNDIALS REQUIRED CONFIG PATHS "${PERCH_SUNDIALS_PREFIX}" NO_DEFAULT_PATH)
  set(PERCH_SUNDIALS_OPTIMISED ON)
else()
  find_package(SUNDIALS REQUIRED CONFIG)
  set(PERCH_SUNDIALS_OPTIMISED OFF)
  message(WARNING "perch: using Debian's binary SUNDIALS, which is compiled without optimisation "
                  "(about 2.5x slower per run). Run setup.sh to build the optimised copy.")
endif()
message(STATUS "perch: SUNDIALS ${SUNDIALS_VERSION} from ${SUNDIALS_DIR} (optimised: ${PERCH_SUNDIALS_OPTIMISED})")

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(TBB REQUIRED)
find_package(Boost REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
# zstd for records.csv.zst (Debian's libzstd-dev), through pkg-config.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)

include_directories(${CMAKE_SOURCE_DIR})
# nlohmann's exceptions name the JSON pointer of the value (/variants/0/successes), so that a
# hand-edited JSON file is refused naming its key. It changes nlohmann::json's layout: every target
# must see the same setting, hence here, for all.
add_compile_definitions(JSON_DIAGNOSTICS=1)
# GCC 12 reports -Warray-bounds inside nlohmann's diagnostic parent pointers (libstdc++'s
# _Rb_tree) in every file that builds a json object: false positives, 63 of them in one build.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-array-bounds)
endif()

add_subdirectory(engine)
add_subdirectory(controllers)
add_subdirectory(sweeps)
add_subdirectory(reports)
add_subdirectory(cli)

# The Python module (python/, build/python/perch), for Debian's /usr/bin/python3 (pybind11-dev,
# python3-dev): built when both are found, skipped with a message otherwise.
option(PERCH_BUILD_PYTHON "Build the Python module into build/python (needs pybind11-dev and python3-dev)" ON)
if(PERCH_BUILD_PYTHON)
  set(PERCH_PYTHON_EXECUTABLE "/usr/bin/python3" CACHE FILEPATH "The interpreter the Python module is built for")
  set(Python_EXECUTABLE "${PERCH_PYTHON_EXECUTABLE}")
  find_package(Python COMPONENTS Interpreter Development.Module)
  if(Python_FOUND)
    find_package(pybind11 CONFIG)
  endif()
  if(Python_FOUND AND pybind11_FOUND)
    add_subdirectory(python)
    # The static libraries go into a shared module, so they are position-independent code. Debian's
    # GCC builds position-independent executables by default (-fPIE): -fPIC adds symbol
    # interposition, which -fno-semantic-interposition turns off again (docs/python.md, "Build").
    foreach(library perch_core perch_ode perch_sampling perch_controllers perch_study perch_engine perch_report_forms perch_report_files perch_report_gate perch_report_pages perch_reports perch_sweeps)
      set_target_properties(${library} PROPERTIES POSITION_INDEPENDENT_CODE ON)
      if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
        target_compile_options(${library} PRIVATE -fno-semantic-interposition)
      endif()
    endforeach()
    message(STATUS "perch: Python module for ${Python_EXECUTABLE} (Python ${Python_VERSION}, pybind11 ${pybind11_VERSION})")
  else()
    message(STATUS "perch: Python module NOT built: needs ${PERCH_PYTHON_EXECUTABLE} with its headers (python3-dev) "
                   "and pybind11 (pybind11-dev); bash setup.sh build installs both")
  endif()
endif()

if(PERCH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

option(PERCH_BUILD_TESTS "Build the test suite" ON)
if(PERCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
