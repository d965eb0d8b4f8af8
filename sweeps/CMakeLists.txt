# Pure sampling pieces (no simulation): distributions, unit samplers and the perturbation design.
add_library(perch_sweeps STATIC
  distribution.cc
  sampler.cc
  perturbation_design.cc
)
target_link_libraries(perch_sweeps PUBLIC perch_engine Boost::boost)
