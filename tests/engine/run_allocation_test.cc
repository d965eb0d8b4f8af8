// The per-sample path allocates nothing: after a Simulator's first run (which creates CVODE's
// memory), RunOne on a further sample that ends in contact makes no call to malloc, calloc or
// realloc (operator new goes through malloc). Other outcomes carry a message string.
// Checked for Adams and for BDF with the dense solver. Not for KLU: SUNDIALS' KLU module marks its
// factorisation stale in SUNLinSolInitialize, which CVODE calls at the first step after every
// CVodeReInit, so each run repeats klu_analyze and klu_factor, which allocate (docs/performance.md). malloc and friends are interposed for
// this binary only (glibc's __libc_* entry points stay the real allocator), so allocations inside
// SUNDIALS and SuiteSparse are counted too.
#include <atomic>
#include <cstdlib>
#include <new>
#include <string>

#include <gtest/gtest.h>

#include "engine/run.h"
#include "engine/study/study_reader.h"
#include "engine/sampling/perturbation_design.h"
#include "tests/status_testing.h"

extern "C" void* __libc_malloc(std::size_t size);
extern "C" void* __libc_calloc(std::size_t count, std::size_t size);
extern "C" void* __libc_realloc(void* pointer, std::size_t size);

namespace {
std::atomic<long> allocations{0};
}

extern "C" void* malloc(std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
extern "C" void* calloc(std::size_t count, std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(count, size);
}
extern "C" void* realloc(void* pointer, std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(pointer, size);
}

namespace perch {
namespace {

TEST(RunAllocationTest, RunOneAllocatesNothingAfterTheFirstRun) {
  Study study;
  ASSERT_TRUE(IsOk(LoadStudyFromFile(std::string(PERCH_SOURCE_DIR) + "/configs/paper_mc.yaml", &study)));
  const PerturbationDesign design(study.monte_carlo, 16, study.monte_carlo.seed);
  SolverOptions adams = study.simulation.solver, dense = adams;
  dense.method = IntegrationMethod::kBdf;
  for (const SolverOptions& options : {adams, dense}) {
    Simulator simulator(options);
    RunOne(study, 0, design.Draw(0), 0, &simulator);  // creates CVODE's memory
    int contacts = 0;
    for (std::uint64_t i = 1; i < 16; ++i) {
      for (std::size_t k = 0; k < study.controllers.size(); ++k) {
        const Perturbation perturbation = design.Draw(i);
        const long before = allocations.load();
        const RunResult result = RunOne(study, k, perturbation, 0, &simulator);
        const long made = allocations.load() - before;
        if (result.outcome.kind != OutcomeKind::kContact) continue;
        ++contacts;
        EXPECT_TRUE(result.outcome.message.empty());
        EXPECT_EQ(made, 0) << ToString(options.method) << "/" << ToString(options.linear_solver) << " sample " << i;
      }
    }
    EXPECT_GE(contacts, 10);
  }
}

}  // namespace
}  // namespace perch
