# sweeps/: grids over one or two perturbation targets or controller options run through the batch
# runner, success maps, adaptive refinement seeded with the contact sensitivities, the sweep's files,
# and the modelling-choice ablation (variants of one controller on the same samples).
add_library(perch_sweeps STATIC
  grid.cc
  success_map.cc
  sensitivity_seed.cc
  sweep_memory.cc
  sweep.cc
  sweep_files.cc
  replay_source.cc
  ablation.cc
  tuner.cc
)
target_link_libraries(perch_sweeps PUBLIC perch_reports)
# NLopt (Debian's libnlopt-cxx-dev): only the tuner uses it (tests/architecture/include_rules.py).
find_package(NLopt REQUIRED CONFIG)
target_link_libraries(perch_sweeps PRIVATE NLopt::nlopt)
