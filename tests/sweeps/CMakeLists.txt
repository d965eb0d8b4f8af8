perch_test(success_map_test SOURCES success_map_test.cc LIBS perch_sweeps)
perch_test(grid_test SOURCES grid_test.cc LIBS perch_sweeps)
perch_test(sweep_test SOURCES sweep_test.cc LIBS perch_sweeps)
perch_test(sweep_memory_test SOURCES sweep_memory_test.cc LIBS perch_sweeps GTest::gmock)
perch_test(sweep_files_test SOURCES sweep_files_test.cc LIBS perch_sweeps)
perch_test(sensitivity_seed_test SOURCES sensitivity_seed_test.cc LIBS perch_sweeps)
perch_test(ablation_test SOURCES ablation_test.cc LIBS perch_sweeps)
# Opt-in: the adaptive sweep against the uniform grid on the full-size shipped configs.
add_custom_target(sweep_adaptive_check
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/adaptive_full_check.sh" "$<TARGET_FILE:perch>" "${CMAKE_SOURCE_DIR}"
  DEPENDS perch USES_TERMINAL)
# perch tune's library: determinism over threads, a known optimum, the held-out seed (sweeps/tuner.h).
perch_test(tuner_test SOURCES tuner_test.cc LIBS perch_sweeps GTest::gmock)
