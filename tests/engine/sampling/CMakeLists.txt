# Tests for engine/sampling/ (engine/sampling/CMakeLists.txt), one binary per source file.
perch_test(distribution_test SOURCES distribution_test.cc LIBS perch_sampling)
perch_test(sampler_test SOURCES sampler_test.cc LIBS perch_sampling)
perch_test(importance_sampling_test SOURCES importance_sampling_test.cc LIBS perch_sampling)
perch_test(plant_validity_test SOURCES plant_validity_test.cc LIBS perch_sampling GTest::gmock)
