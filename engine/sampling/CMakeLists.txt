# engine/sampling: distributions, unit samplers (Philox, Sobol, Latin hypercube), the perturbation
# design, importance sampling, and what the dispersions can do to the plant (plant_validity). Pure
# functions of (seed, index): no simulation.
add_library(perch_sampling STATIC
  distribution.cc
  sampler.cc
  perturbation_design.cc
  importance_sampling.cc
  plant_validity.cc
)
target_link_libraries(perch_sampling PUBLIC perch_core Boost::boost)
