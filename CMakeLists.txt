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

include(GNUInstallDirs)
# Where `cmake --install` puts the optimised SUNDIALS, beside libperch (the package section below).
set(PERCH_PRIVATE_LIBDIR "${CMAKE_INSTALL_LIBDIR}/perch")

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

# The SUNDIALS libraries perch links (engine/CMakeLists.txt); the install copies the optimised ones
# beside libperch (the package section below).
set(PERCH_SUNDIALS_LIBRARIES SUNDIALS::cvodes_shared SUNDIALS::arkode_shared SUNDIALS::nvecserial_shared
    SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared SUNDIALS::sunnonlinsolfixedpoint_shared
    SUNDIALS::sunlinsolklu_shared SUNDIALS::sunmatrixsparse_shared)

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

# libperch.so: every perch library in one shared object, which the perch executable, the Python
# module and every controller plugin (perch_add_controller_plugin) link, so that all of them run the
# same code and see one controller registry (controllers/registry.cc). Each library stays a static
# target (the unit tests link those); their objects are compiled position-independent and taken
# whole into libperch ($<TARGET_OBJECTS>, so every registration is in it once), and perch_sweeps,
# which reaches the others, is linked only for the third-party libraries and usage requirements:
# with every symbol already defined by the objects, no archive member is pulled in again. No
# binary links both libperch and a static perch library.
set(PERCH_LIBRARIES perch_core perch_ode perch_sampling perch_controllers perch_study perch_engine
    perch_report_forms perch_report_files perch_report_gate perch_report_pages perch_reports perch_sweeps)
set(PERCH_LIBRARY_OBJECTS)
foreach(library ${PERCH_LIBRARIES})
  set_target_properties(${library} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  # -fPIC alone lets every call between perch's own functions be interposed at load time (through
  # the PLT, never inlined across): -fno-semantic-interposition takes that back (GCC; clang does it
  # by default). Measured in docs/install.md.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${library} PRIVATE -fno-semantic-interposition)
  endif()
  list(APPEND PERCH_LIBRARY_OBJECTS $<TARGET_OBJECTS:${library}>)
endforeach()
add_library(perch_library SHARED ${PERCH_LIBRARY_OBJECTS})
add_library(perch::perch ALIAS perch_library)
# perch_engine links the controllers whole into static consumers only (engine/CMakeLists.txt).
set_target_properties(perch_library PROPERTIES PERCH_HOLDS_LIBRARIES ON)
target_link_libraries(perch_library PRIVATE perch_sweeps
                      INTERFACE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
# Symbol visibility, chosen on purpose (libperch.map): perch's API (everything in namespace perch,
# with its vtables and type_info, which a plugin's derived controller refers to) is exported; the
# rest (the instantiations of third-party templates: nlohmann, Eigen, yaml-cpp, libstdc++) stays
# local, so a plugin or the executable never binds to libperch's copy of someone else's code.
set(PERCH_VERSION_SCRIPT "${CMAKE_CURRENT_SOURCE_DIR}/libperch.map")
target_link_options(perch_library PRIVATE "LINKER:--version-script=${PERCH_VERSION_SCRIPT}")
set_target_properties(perch_library PROPERTIES
  OUTPUT_NAME perch EXPORT_NAME perch
  # 0.x: any minor release may change the ABI, so the SONAME is libperch.so.MAJOR.MINOR.
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  LINK_DEPENDS "${PERCH_VERSION_SCRIPT}"
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}")
# What a plugin compiled against the headers must share with libperch for its results to be an
# in-tree law's: no FMA contraction, no fast-math, C++20, nlohmann's diagnostics (JSON_DIAGNOSTICS
# changes nlohmann::json's layout).
target_compile_options(perch_library INTERFACE -ffp-contract=off -fno-fast-math)
target_compile_features(perch_library INTERFACE cxx_std_20)
target_compile_definitions(perch_library INTERFACE JSON_DIAGNOSTICS=1)
target_include_directories(perch_library INTERFACE $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}>
                                                   $<INSTALL_INTERFACE:include/perch>)
# perch_add_controller_plugin(TARGET SOURCES...), the same function the installed package gives.
include(controllers/perchPlugin.cmake)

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
    message(STATUS "perch: Python module for ${Python_EXECUTABLE} (Python ${Python_VERSION}, pybind11 ${pybind11_VERSION})")
  else()
    message(STATUS "perch: Python module NOT built: needs ${PERCH_PYTHON_EXECUTABLE} with its headers (python3-dev) "
                   "and pybind11 (pybind11-dev); bash setup.sh build installs both")
  endif()
endif()

# The install and the CMake package (docs/install.md): `cmake --install build --prefix PREFIX`
# installs bin/perch, lib/libperch.so*, the headers a controller plugin compiles against under
# include/perch/ (their tree paths kept: engine/ and controllers/, all a controller header reaches),
# share/perch/figures.py (reports/pages/CMakeLists.txt), the optimised SUNDIALS in lib/perch/ and
# lib/cmake/perch/ for find_package(perch CONFIG). The installed tree names neither the build tree
# nor .deps: bin/perch and libperch.so find each other and SUNDIALS through $ORIGIN.
set(PERCH_LIBRARY_RPATH "$ORIGIN/perch")
# OpenMPI's libraries are in a folder of their own, outside the loader's default path.
foreach(directory ${PERCH_MPI_LIBRARY_DIRS})
  string(APPEND PERCH_LIBRARY_RPATH ";${directory}")
endforeach()
set_target_properties(perch_library PROPERTIES INSTALL_RPATH "${PERCH_LIBRARY_RPATH}")
install(TARGETS perch_library perch EXPORT perchTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# fixed_vector.h is the simulator's N_Vector, the one header that includes SUNDIALS: no installed
# header reaches it (tests/architecture/include_rules.py, rule 4), so it stays out with SUNDIALS's.
install(DIRECTORY engine/ DESTINATION include/perch/engine
        FILES_MATCHING PATTERN "*.h" PATTERN "fixed_vector.h" EXCLUDE)
install(DIRECTORY controllers/ DESTINATION include/perch/controllers
        FILES_MATCHING PATTERN "*.h" PATTERN "examples" EXCLUDE)
if(PERCH_SUNDIALS_OPTIMISED)
  # The files and their soname links, then their RUNPATH (which names .deps) set to $ORIGIN.
  install(IMPORTED_RUNTIME_ARTIFACTS ${PERCH_SUNDIALS_LIBRARIES} LIBRARY DESTINATION ${PERCH_PRIVATE_LIBDIR})
  install(CODE "
    file(GLOB perch_sundials_copies \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${PERCH_PRIVATE_LIBDIR}/libsundials_*\")
    foreach(copy \${perch_sundials_copies})
      if(NOT IS_SYMLINK \"\${copy}\")
        file(RPATH_SET FILE \"\${copy}\" NEW_RPATH \"\$ORIGIN\")
      endif()
    endforeach()")
else()
  message(STATUS "perch: the install runs Debian's SUNDIALS from the system (unoptimised); no private copy")
endif()
include(CMakePackageConfigHelpers)
set(PERCH_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/perch")
install(EXPORT perchTargets NAMESPACE perch:: DESTINATION "${PERCH_CMAKE_DIR}")
configure_package_config_file(controllers/perchConfig.cmake.in "${CMAKE_BINARY_DIR}/perchConfig.cmake"
                              INSTALL_DESTINATION "${PERCH_CMAKE_DIR}")
# 0.x: a minor release may change the plugin ABI (the SONAME says the same).
write_basic_package_version_file("${CMAKE_BINARY_DIR}/perchConfigVersion.cmake" COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_BINARY_DIR}/perchConfig.cmake" "${CMAKE_BINARY_DIR}/perchConfigVersion.cmake"
              controllers/perchPlugin.cmake
        DESTINATION "${PERCH_CMAKE_DIR}")

if(PERCH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

option(PERCH_BUILD_TESTS "Build the test suite" ON)
if(PERCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
