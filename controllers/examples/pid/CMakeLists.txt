# The example controller plugin, a project of its own built against an installed perch:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=PREFIX    (PREFIX: where `cmake --install` put perch)
#   cmake --build build                               -> build/example_pid.so, named by study.yaml
# -DPERCH_EXAMPLE_WORSE=ON builds a deliberately worse law (example_pid's default pitch gain
# detuned, example_controllers.cc), for the gate to catch (README.md, step 6).
cmake_minimum_required(VERSION 3.20)
project(perch_example_pid LANGUAGES CXX)

find_package(perch CONFIG REQUIRED)

perch_add_controller_plugin(example_pid SOURCES example_controllers.cc)

option(PERCH_EXAMPLE_WORSE "Build a deliberately worse example_pid (a detuned default gain)" OFF)
if(PERCH_EXAMPLE_WORSE)
  target_compile_definitions(example_pid PRIVATE PERCH_EXAMPLE_WORSE)
endif()
