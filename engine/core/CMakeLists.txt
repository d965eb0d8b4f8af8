# engine/core: the model pieces every layer above builds on (vehicle, model, wind, plan,
# perturbation, flight computer), config reading, formatting, hashing, files, interval statistics.
# yaml-cpp is seen by config_reader.{h,cc} only.
add_library(perch_core STATIC
  format.cc
  hash.cc
  text_file.cc
  vehicle.cc
  model.cc
  wind.cc
  flight_computer.cc
  plan.cc
  config_reader.cc
  perturbation.cc
  statistics.cc
  philox_streams.cc
  memory_budget.cc
)
target_link_libraries(perch_core PUBLIC yaml-cpp Eigen3::Eigen Boost::boost)

# Auxiliary ODEs (the TVLQR Riccati equation, sensitivities) through CVODES, behind a CVODE-free
# header. A target of its own so that the benchmark's baseline binary can compile it against
# Debian's SUNDIALS instead (tests/benchmarks/CMakeLists.txt).
add_library(perch_ode STATIC ode_integration.cc)
target_link_libraries(perch_ode PUBLIC perch_core
                      PRIVATE SUNDIALS::cvodes_shared SUNDIALS::nvecserial_shared
                      SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared
                      SUNDIALS::sunnonlinsolfixedpoint_shared)
