// The baseline of tests/benchmarks/perch_benchmark.cc that must run on Debian's own libsundials
// (built without optimisation): a separate executable, because perch links the optimised copy and
// one process cannot hold both (same symbols, same sonames). Started by perch_benchmark, it loads
// the same study, draws the same samples and prints, per controller, the timing and counters of
//   * naive: the straightforward CVODE loop (Adams, fixed-point iteration, NVECTOR_SERIAL,
//     CVodeReInit per run, root finding for contact and floor, CV_NORMAL to max_time_s);
//   * perch_on_system: perch's own Simulator (engine/simulator.cc, compiled into this executable
//     against the system headers) with the study's solver options,
// followed by each run's outcome, for perch_benchmark to score against its reference.
//   perch_naive_cvode STUDY.yaml SAMPLES REPETITIONS RTOL ATOL
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "engine/run.h"
#include "engine/simulator.h"
#include "engine/study/study_reader.h"
#include "engine/success.h"
#include "engine/sampling/perturbation_design.h"

namespace perch {
namespace {

struct NaiveData {
  const ClosedLoop* loop = nullptr;
};

int NaiveRhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) {
  const auto* data = static_cast<const NaiveData*>(user_data);
  State state, derivative;
  for (std::size_t i = 0; i < kStateSize; ++i) state[i] = NV_Ith_S(y, i);
  ClosedLoopDerivative(*data->loop, t, state, &derivative);
  for (std::size_t i = 0; i < kStateSize; ++i) NV_Ith_S(ydot, i) = derivative[i];
  return 0;
}

int NaiveRoots(sunrealtype, N_Vector y, sunrealtype* g, void* user_data) {
  const auto* data = static_cast<const NaiveData*>(user_data);
  g[0] = NV_Ith_S(y, kX) + data->loop->mechanism_offset_m - data->loop->wall_x_m;
  g[1] = NV_Ith_S(y, kZ) - data->loop->floor_z_m;
  return 0;
}

double ThreadSeconds() {  // as in perch_benchmark.cc
  timespec now;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return now.tv_sec + 1e-9 * now.tv_nsec;
}

struct Result {
  std::vector<Outcome> outcomes;
  double best_seconds = 1e300;
};

void Print(const char* method, std::size_t k, const Result& r, const Study& study) {
  long steps = 0, rhs = 0;
  for (const Outcome& o : r.outcomes) {
    steps += o.steps;
    rhs += o.rhs_evaluations;
  }
  std::printf("method %s %zu %.9g %ld %ld\n", method, k, r.best_seconds, steps, rhs);
  for (std::size_t i = 0; i < r.outcomes.size(); ++i) {
    const Outcome& o = r.outcomes[i];
    const Verdict v = Judge(study.success, study.plan_options.target_z_m, o);
    std::printf("run %s %zu %zu %d %.17g %d\n", method, k, i, static_cast<int>(o.kind), o.state[kU], v.success ? 1 : 0);
  }
}

int Main(int argc, char** argv) {
  if (argc != 6) {
    std::fprintf(stderr, "usage: perch_naive_cvode STUDY.yaml SAMPLES REPETITIONS RTOL ATOL\n");
    return 2;
  }
  Study study;
  if (const Status loaded = LoadStudyFromFile(argv[1], &study); !loaded.ok()) {
    std::fprintf(stderr, "perch_naive_cvode: %s\n", loaded.message.c_str());
    return 2;
  }
  const std::uint64_t samples = std::strtoull(argv[2], nullptr, 10);
  const int repetitions = std::atoi(argv[3]);
  const double rtol = std::atof(argv[4]), atol = std::atof(argv[5]);
  const PerturbationDesign design(study.monte_carlo, samples, study.monte_carlo.seed);
  std::vector<Perturbation> perturbations;
  for (std::uint64_t i = 0; i < samples; ++i) perturbations.push_back(design.Draw(i));
  const double max_time = study.simulation.max_time_s;

  SUNContext context;
  if (SUNContext_Create(nullptr, &context) != 0) return 1;
  N_Vector y = N_VNew_Serial(kStateSize, context);
  NaiveData data;
  void* cvode = CVodeCreate(CV_ADAMS, context);
  CVodeInit(cvode, NaiveRhs, 0.0, y);
  CVodeSStolerances(cvode, rtol, atol);
  CVodeSetUserData(cvode, &data);
  CVodeSetMaxNumSteps(cvode, study.simulation.solver.max_steps);
  CVodeRootInit(cvode, 2, NaiveRoots);
  int directions[2] = {+1, -1};
  CVodeSetRootDirection(cvode, directions);
  CVodeSetNoInactiveRootWarn(cvode);
  CVodeSetStopTime(cvode, max_time);
  SUNNonlinearSolver fixed_point = SUNNonlinSol_FixedPoint(y, 0, context);
  CVodeSetNonlinearSolver(cvode, fixed_point);

  for (std::size_t k = 0; k < study.controllers.size(); ++k) {
    Result naive, own;
    for (int rep = 0; rep < repetitions; ++rep) {
      naive.outcomes.assign(samples, Outcome{});
      const double start = ThreadSeconds();
      for (std::uint64_t i = 0; i < samples; ++i) {
        const ClosedLoop loop = MakeClosedLoop(study, k, perturbations[i]);
        data.loop = &loop;
        const State initial = MakeInitialState(study, k, perturbations[i]);
        for (std::size_t j = 0; j < kStateSize; ++j) NV_Ith_S(y, j) = initial[j];
        CVodeReInit(cvode, 0.0, y);
        CVodeSetStopTime(cvode, max_time);
        double t = 0.0;
        const int flag = CVode(cvode, max_time, y, &t, CV_NORMAL);
        Outcome& o = naive.outcomes[i];
        o.time_s = t;
        for (std::size_t j = 0; j < kStateSize; ++j) o.state[j] = NV_Ith_S(y, j);
        int roots[2] = {0, 0};
        if (flag == CV_ROOT_RETURN) CVodeGetRootInfo(cvode, roots);
        o.kind = flag == CV_ROOT_RETURN ? (roots[0] != 0 ? OutcomeKind::kContact : OutcomeKind::kGroundStrike)
                 : flag >= 0           ? OutcomeKind::kTimeout
                                       : OutcomeKind::kSolverFailure;
        long steps = 0, rhs = 0;
        CVodeGetNumSteps(cvode, &steps);
        CVodeGetNumRhsEvals(cvode, &rhs);
        o.steps = steps;
        o.rhs_evaluations = rhs;
      }
      naive.best_seconds = std::min(naive.best_seconds, ThreadSeconds() - start);
    }
    Print("naive", k, naive, study);

    Simulator simulator(study.simulation.solver);
    for (int rep = 0; rep < repetitions; ++rep) {
      own.outcomes.assign(samples, Outcome{});
      const double start = ThreadSeconds();
      for (std::uint64_t i = 0; i < samples; ++i) own.outcomes[i] = RunOne(study, k, perturbations[i], i, &simulator).outcome;
      own.best_seconds = std::min(own.best_seconds, ThreadSeconds() - start);
    }
    Print("perch_on_system", k, own, study);
  }
  SUNNonlinSolFree(fixed_point);
  CVodeFree(&cvode);
  N_VDestroy(y);
  SUNContext_Free(&context);
  return 0;
}

}  // namespace
}  // namespace perch

int main(int argc, char** argv) { return perch::Main(argc, argv); }
