perch_test(distribution_test SOURCES distribution_test.cc LIBS perch_sweeps)
perch_test(sampler_test SOURCES sampler_test.cc LIBS perch_sweeps)
