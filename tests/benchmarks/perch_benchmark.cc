// perch's speed benchmark (not a test: run it by hand, `bash setup.sh build && build/perch_benchmark`;
// docs/performance.md explains the figures). For the closed loop of configs/paper_mc.yaml (or
// --study's) and the same sampled perturbations it times, single-threaded and as a ratio to a
// Boost.Odeint runge_kutta_dopri5 loop in the same run:
//   * perch: RunOne with the study's solver options (the production path), and the same loop on
//     ARKODE's explicit Runge-Kutta pairs instead of CVODE (SolverOptions::continuous_integrator);
//   * odeint dopri5: controlled Dormand-Prince with dense output at the same tolerances, contact
//     and floor found by a sign change between steps and bisection on the dense output; and the
//     same tightened until its worst contact-speed error is perch's (OdeintAtPerchAccuracy);
//   * rk4 1 ms: fixed-step classical Runge-Kutta, the crossing refined by bisection on the cubic
//     Hermite interpolant of the step (one extra right-hand side per run);
//   * naive CVODE and perch on Debian's own libsundials: perch_naive_cvode, a separate executable
//     (see there), started by this one.
// All call the same right-hand side (engine/closed_loop.h's ClosedLoopDerivative). Accuracy: worst
// contact-speed error against perch's simulator at rtol 1e-10, atol 1e-12, and the number of
// samples whose success flag (or outcome kind) differs from that reference. Then the batch
// runner's speed-up from 1 to 2 threads, a discrete 500 Hz flight computer against the continuous
// law at the default tolerance, every way of crossing a tick with CVODE and ARKODE's ERK pairs
// (configs/wind_noise.yaml), a stiff variant (fast motors, high gains) for Adams /
// BDF-dense / BDF-KLU, and with --tune the sweep of solver settings behind the defaults.
//   perch_benchmark [--samples N] [--repetitions R] [--tune] [--no-naive] [--profile] [--scaling]
//                   [--flight-computer] [--fc-rtol RTOL] [--study STUDY]
// --profile runs perch's production path only (for valgrind --tool=callgrind); --scaling the
// 1 -> 2 thread measurement only; --flight-computer the discrete flight computer's tables only
// (with --profile: its discrete controllers only), at the default rtol or --fc-rtol's.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <map>
#include <utility>
#include <sstream>
#include <string>
#include <vector>

#include <time.h>

#include <boost/numeric/odeint.hpp>

#include "engine/batch.h"
#include "engine/core/ode_integration.h"
#include "engine/run.h"
#include "engine/simulator.h"
#include "engine/study/study_reader.h"
#include "engine/success.h"
#include "engine/monte_carlo.h"

namespace perch {
namespace {

namespace odeint = boost::numeric::odeint;
using Clock = std::chrono::steady_clock;

// CPU time of the calling thread: per-core rates that other processes on a shared machine do not
// disturb (wall time is used for the thread speed-up only).
double ThreadSeconds() {
  timespec now;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return now.tv_sec + 1e-9 * now.tv_nsec;
}

struct Score {
  std::string name;
  double seconds = 0.0;  // best of the repetitions, for all samples
  long steps = 0, rhs = 0;
  double worst_speed_error_mps = 0.0;
  int flips = 0;  // success flag or outcome kind differs from the reference
};

struct Reference {
  std::vector<Outcome> outcomes;
  std::vector<bool> success;
};

struct Bench {
  Study study;
  std::vector<Perturbation> perturbations;
  int repetitions = 3;
};

bool Succeeds(const Study& study, const Outcome& o) { return Judge(study.success, study.plan_options.target_z_m, o).success; }

void ScoreAgainst(const Study& study, const Reference& ref, std::size_t i, OutcomeKind kind, double speed, bool success,
                  Score* score) {
  if (kind != ref.outcomes[i].kind || success != ref.success[i]) ++score->flips;
  if (kind == OutcomeKind::kContact && ref.outcomes[i].kind == OutcomeKind::kContact) {
    score->worst_speed_error_mps = std::max(score->worst_speed_error_mps, std::abs(speed - ref.outcomes[i].state[kU]));
  }
  (void)study;
}

// Times `run(i)` over all samples, best of the repetitions; run returns the outcome of sample i.
template <typename Run>
Score Time(const std::string& name, const Bench& b, const Reference& ref, Run run) {
  Score score;
  score.name = name;
  double best = 1e300;
  std::vector<Outcome> outcomes(b.perturbations.size());
  for (int rep = 0; rep < b.repetitions; ++rep) {
    const double start = ThreadSeconds();
    for (std::size_t i = 0; i < b.perturbations.size(); ++i) outcomes[i] = run(i);
    best = std::min(best, ThreadSeconds() - start);
  }
  score.seconds = best;
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    score.steps += outcomes[i].steps;
    score.rhs += outcomes[i].rhs_evaluations;
    ScoreAgainst(b.study, ref, i, outcomes[i].kind, outcomes[i].state[kU], Succeeds(b.study, outcomes[i]), &score);
  }
  return score;
}

SolverOptions ReferenceSolver(const Bench& b) {
  SolverOptions tight = b.study.simulation.solver;
  tight.method = IntegrationMethod::kAdams;
  tight.relative_tolerance = 1e-10;
  tight.absolute_tolerance = 1e-12;
  tight.max_order = 0;
  tight.nonlinear_convergence_coefficient = 0.0;
  tight.max_steps = 10000000;
  tight.discrete_integrator = Integrator::kCvode;  // the reference is not the method under test
  return tight;
}

Reference MakeReference(const Bench& b, std::size_t k, const SolverOptions& tight) {
  Simulator simulator(tight);
  Reference ref;
  for (std::size_t i = 0; i < b.perturbations.size(); ++i) {
    const Perturbation& p = b.perturbations[i];
    // Run index i, as RunOne in the timed runs: a discrete flight computer's noise is sample i's.
    ref.outcomes.push_back(
        simulator.Run(MakeClosedLoop(b.study, k, p, i), MakeInitialState(b.study, k, p), b.study.simulation.max_time_s));
    ref.success.push_back(Succeeds(b.study, ref.outcomes.back()));
  }
  return ref;
}

Reference MakeReference(const Bench& b, std::size_t k) { return MakeReference(b, k, ReferenceSolver(b)); }

// Event functions of engine/simulator.cc: contact when g_wall rises through 0, strike when g_floor falls.
double WallGap(const ClosedLoop& loop, const State& s) { return s[kX] + loop.mechanism_offset_m - loop.wall_x_m; }
double FloorGap(const ClosedLoop& loop, const State& s) { return s[kZ] - loop.floor_z_m; }

// Bisection on an interpolant `at(t, &state)` over [t0, t1] where the event sign changed.
template <typename At>
double Bisect(const ClosedLoop& loop, bool wall, double t0, double t1, At at, State* state) {
  for (int it = 0; it < 60 && t1 - t0 > 1e-13; ++it) {
    const double tm = 0.5 * (t0 + t1);
    at(tm, state);
    const bool crossed = wall ? WallGap(loop, *state) >= 0.0 : FloorGap(loop, *state) <= 0.0;
    (crossed ? t1 : t0) = tm;
  }
  at(t1, state);
  return t1;
}

// Checks the events at the end of a step from (t0, a) to (t1, b); on a crossing, fills `out`.
template <typename At>
bool Events(const ClosedLoop& loop, double t0, const State& a, double t1, const State& b, At at, Outcome* out) {
  const bool wall = WallGap(loop, a) < 0.0 && WallGap(loop, b) >= 0.0;
  const bool floor = FloorGap(loop, a) > 0.0 && FloorGap(loop, b) <= 0.0;
  if (!wall && !floor) return false;
  double tw = 1e300, tf = 1e300;
  State sw, sf;
  if (wall) tw = Bisect(loop, true, t0, t1, at, &sw);
  if (floor) tf = Bisect(loop, false, t0, t1, at, &sf);
  const bool wall_first = tw <= tf;
  out->kind = wall_first ? OutcomeKind::kContact : OutcomeKind::kGroundStrike;
  out->time_s = wall_first ? tw : tf;
  out->state = wall_first ? sw : sf;
  return true;
}

Outcome OdeintDopri5(const ClosedLoop& loop, const State& initial, double max_time, double rtol, double atol) {
  long rhs = 0;
  auto system = [&](const State& s, State& d, double t) {
    ++rhs;
    ClosedLoopDerivative(loop, t, s, &d);
  };
  auto stepper = odeint::make_dense_output(atol, rtol, odeint::runge_kutta_dopri5<State>());
  stepper.initialize(initial, 0.0, 1e-4);
  Outcome out;
  out.kind = OutcomeKind::kTimeout;
  long steps = 0;
  const double plan_end = loop.plan->duration_s();
  bool before_end = true;  // the same restart at T_est as perch's simulator (engine/simulator.cc)
  while (true) {
    const double t = stepper.current_time();
    if (before_end && t + stepper.current_time_step() > plan_end) {
      stepper.initialize(stepper.current_state(), t, plan_end - t);  // land on T_est
      before_end = false;
    } else if (!before_end && t == plan_end) {
      stepper.initialize(stepper.current_state(), t, stepper.current_time_step());  // fresh derivative
    }
    stepper.do_step(std::ref(system));
    ++steps;
    const double t0 = stepper.previous_time(), t1 = stepper.current_time();
    auto at = [&](double t, State* s) { stepper.calc_state(t, *s); };
    if (Events(loop, t0, stepper.previous_state(), t1, stepper.current_state(), at, &out)) break;
    if (t1 >= max_time || steps >= 1000000) {
      out.time_s = t1;
      out.state = stepper.current_state();
      break;
    }
  }
  out.steps = steps;
  out.rhs_evaluations = rhs;
  return out;
}

Outcome Rk4(const ClosedLoop& loop, const State& initial, double max_time, double h) {
  long rhs = 0;
  auto system = [&](const State& s, State& d, double t) {
    ++rhs;
    ClosedLoopDerivative(loop, t, s, &d);
  };
  odeint::runge_kutta4<State> stepper;
  State x = initial, previous, f0, f1;
  double t = 0.0;
  Outcome out;
  out.kind = OutcomeKind::kTimeout;
  long steps = 0;
  const double plan_end = loop.plan->duration_s();
  while (true) {
    previous = x;
    const double t0 = t;
    // A short step onto T_est (where the reference jumps), then the 1 ms grid from there.
    const double step = (t0 < plan_end && t0 + h > plan_end) ? plan_end - t0 : h;
    stepper.do_step(std::ref(system), x, t0, step);
    ++steps;
    t = step == h ? t0 + h : plan_end;
    const bool maybe = (WallGap(loop, previous) < 0.0 && WallGap(loop, x) >= 0.0) ||
                       (FloorGap(loop, previous) > 0.0 && FloorGap(loop, x) <= 0.0);
    if (maybe) {
      system(previous, f0, t0);
      system(x, f1, t);
      // Cubic Hermite interpolant of the step (the derivative at the start is recomputed for clarity).
      auto at = [&](double tm, State* s) {
        const double u = (tm - t0) / step;
        const double h00 = (1 + 2 * u) * (1 - u) * (1 - u), h10 = u * (1 - u) * (1 - u);
        const double h01 = u * u * (3 - 2 * u), h11 = u * u * (u - 1);
        for (std::size_t i = 0; i < kStateSize; ++i) {
          (*s)[i] = h00 * previous[i] + h10 * step * f0[i] + h01 * x[i] + h11 * step * f1[i];
        }
      };
      if (Events(loop, t0, previous, t, x, at, &out)) break;
    }
    if (t >= max_time - 1e-12) {
      out.time_s = t;
      out.state = x;
      break;
    }
  }
  out.steps = steps;
  out.rhs_evaluations = rhs;
  return out;
}

class NullSink : public BatchSink {
 public:
  SinkVerdict ConsumeBlock(std::uint64_t, std::span<const Perturbation>, std::span<const RunResult>) override {
    return SinkVerdict::kContinue;
  }
};

double BatchSeconds(const Study& study, std::uint64_t samples, int threads, int repetitions) {
  std::function<Perturbation(std::uint64_t)> draw;
  std::vector<PerturbationTarget> columns;
  (void)MakeSampleSource(study, samples, &draw, &columns);  // the benchmark studies all sample
  double best = 1e300;
  for (int rep = 0; rep < repetitions; ++rep) {
    BatchOptions options;
    options.sample_count = samples;
    options.control.threads = threads;
    options.control.block_size = 1024;
    NullSink sink;
    best = std::min(best, RunBatch(study, draw, options, &sink).wall_seconds);
  }
  return best;
}

void PrintTable(const std::string& title, const std::vector<Score>& scores, std::size_t runs, const std::string& baseline) {
  double base_rate = 0.0;
  for (const Score& s : scores) {
    if (s.name == baseline) base_rate = runs / s.seconds;
  }
  std::printf("\n%s (%zu runs each, single thread)\n", title.c_str(), runs);
  std::printf("| method | runs/s per core | vs %s | steps/run | RHS/run | worst |dU| at contact (m/s) | flips |\n",
              baseline.c_str());
  std::printf("|---|---:|---:|---:|---:|---:|---:|\n");
  for (const Score& s : scores) {
    const double rate = runs / s.seconds;
    std::printf("| %s | %.0f | %.2fx | %.1f | %.1f | %.2e | %d |\n", s.name.c_str(), rate,
                base_rate > 0 ? rate / base_rate : 0.0, double(s.steps) / runs, double(s.rhs) / runs,
                s.worst_speed_error_mps, s.flips);
  }
}

// Runs perch_naive_cvode and parses its figures into scores for controller k.
std::map<std::string, std::vector<Score>> RunNaive(const Bench& b, const std::string& study_path,
                                                   const std::vector<Reference>& refs) {
  std::map<std::string, std::vector<Score>> result;
  char command[4096];
  std::snprintf(command, sizeof command, "'%s' '%s' %zu %d %.17g %.17g", PERCH_NAIVE_CVODE_PATH, study_path.c_str(),
                b.perturbations.size(), b.repetitions, b.study.simulation.solver.relative_tolerance,
                b.study.simulation.solver.absolute_tolerance);
  FILE* pipe = popen(command, "r");
  if (pipe == nullptr) return result;
  char line[512];
  while (std::fgets(line, sizeof line, pipe) != nullptr) {
    std::istringstream in(line);
    std::string tag, method;
    std::size_t k;
    in >> tag >> method >> k;
    std::vector<Score>& scores = result[method];
    if (scores.size() <= k) scores.resize(k + 1);
    Score& s = scores[k];
    if (tag == "method") {
      s.name = method == "naive" ? "naive CVODE, Debian libsundials" : "perch path, Debian libsundials";
      in >> s.seconds >> s.steps >> s.rhs;
    } else if (tag == "run") {
      std::size_t i;
      int kind, success;
      double speed;
      in >> i >> kind >> speed >> success;
      ScoreAgainst(b.study, refs[k], i, static_cast<OutcomeKind>(kind), speed, success != 0, &s);
    }
  }
  const int status = pclose(pipe);
  if (status != 0) std::fprintf(stderr, "perch_benchmark: perch_naive_cvode exited with %d\n", status);
  return result;
}

bool Load(const std::string& path, std::uint64_t samples, Bench* b) {
  if (const Status loaded = LoadStudyFromFile(path, &b->study); !loaded.ok()) {
    std::fprintf(stderr, "perch_benchmark: %s\n", loaded.message.c_str());
    return false;
  }
  std::function<Perturbation(std::uint64_t)> draw;
  std::vector<PerturbationTarget> columns;
  if (const Status s = MakeSampleSource(b->study, samples, &draw, &columns); !s.ok()) {
    std::fprintf(stderr, "perch_benchmark: %s\n", s.message.c_str());
    return false;
  }
  for (std::uint64_t i = 0; i < samples; ++i) b->perturbations.push_back(draw(i));
  return true;
}

Score TimeSolver(const std::string& name, const Bench& b, std::size_t k, const Reference& ref, const SolverOptions& options) {
  Study study = b.study;
  study.simulation.solver = options;
  Simulator simulator(options);
  return Time(name, b, ref, [&](std::size_t i) { return RunOne(study, k, b.perturbations[i], i, &simulator).outcome; });
}

// Issue 15, target 1: the discrete 500 Hz flight computer of configs/wind_noise.yaml (zero-order
// hold, 4 ms pose delay, sensor noise) against the same law run continuously, both at the default
// tolerance, one table per law, every way of crossing a tick (SolverOptions::tick_crossing,
// exact_rotor_lag) as a row. The discrete rows' reference is the most conservative method, a
// restart at every tick with the exact rotor lag, at rtol 1e-10; the table's last line says how
// far the other tight method (restarts, integrated rotors) lies from it.
struct TickLever {
  const char* name;
  TickCrossing crossing;
  bool exact_rotor_lag;
  int discrete_max_order = 2;
  Integrator integrator = Integrator::kCvode;
  int erk_order = 4;
};
constexpr TickLever kTickLevers[] = {
    {"reinit every tick, order 4 (perch before issue 15)", TickCrossing::kReinit, false, 0},
    {"reinit, initial step = last step, order 4", TickCrossing::kReinitLastStep, false, 0},
    {"stop time, no reinit, order 4", TickCrossing::kContinue, false, 0},
    {"stop time, no reinit, order 2", TickCrossing::kContinue, false, 2},
    {"exact rotor lag, reinit every tick, order 4", TickCrossing::kReinit, true, 0},
    {"exact rotor lag, reinit, initial step = last step, order 4", TickCrossing::kReinitLastStep, true, 0},
    {"exact rotor lag, stop time, no reinit, order 4", TickCrossing::kContinue, true, 0},
    {"exact rotor lag, stop time, no reinit, order 3", TickCrossing::kContinue, true, 3},
    {"exact rotor lag, stop time, no reinit, order 2 (CVODE's best)", TickCrossing::kContinue, true, 2},
    {"ARKODE ERK 3(2) Bogacki-Shampine, integrated rotors", TickCrossing::kContinue, false, 2,
     Integrator::kErk, 3},
    {"ARKODE ERK 4(3) Zonneveld, integrated rotors", TickCrossing::kContinue, false, 2, Integrator::kErk, 4},
    {"ARKODE ERK 5(4) Dormand-Prince, integrated rotors", TickCrossing::kContinue, false, 2,
     Integrator::kErk, 5},
    {"ARKODE ERK 3(2) Bogacki-Shampine, exact rotor lag", TickCrossing::kContinue, true, 2, Integrator::kErk, 3},
    {"ARKODE ERK 4(3) Zonneveld, exact rotor lag (default)", TickCrossing::kContinue, true, 2, Integrator::kErk, 4},
    {"ARKODE ERK 5(4) Dormand-Prince, exact rotor lag", TickCrossing::kContinue, true, 2,
     Integrator::kErk, 5},
};

SolverOptions WithLever(SolverOptions options, const TickLever& lever) {
  options.tick_crossing = lever.crossing;
  options.exact_rotor_lag = lever.exact_rotor_lag;
  options.discrete_max_order = lever.discrete_max_order;
  options.discrete_integrator = lever.integrator;
  options.erk_order = lever.erk_order;
  return options;
}

// Worst contact-speed difference and flips between two references of the same runs.
Score CompareReferences(const std::string& name, const Study& study, const Reference& a, const Reference& b) {
  Score score;
  score.name = name;
  for (std::size_t i = 0; i < a.outcomes.size(); ++i) {
    ScoreAgainst(study, b, i, a.outcomes[i].kind, a.outcomes[i].state[kU], a.success[i], &score);
  }
  return score;
}

void FlightComputerTable(const Bench& wind, std::size_t continuous, std::size_t discrete, double rtol) {
  SolverOptions solver = wind.study.simulation.solver;
  solver.relative_tolerance = rtol;
  solver.absolute_tolerance = SolverOptions{}.absolute_tolerance;
  const SolverOptions tight = ReferenceSolver(wind);
  const Reference continuous_ref = MakeReference(wind, continuous, tight);
  const Reference discrete_ref = MakeReference(wind, discrete, WithLever(tight, kTickLevers[4]));
  const std::string& law = wind.study.controllers[continuous].name;
  std::vector<Score> scores = {TimeSolver(law + " continuous", wind, continuous, continuous_ref, solver)};
  for (const TickLever& lever : kTickLevers) {
    scores.push_back(TimeSolver(wind.study.controllers[discrete].name + ", " + lever.name, wind, discrete,
                                discrete_ref, WithLever(solver, lever)));
  }
  char title[256];
  std::snprintf(title, sizeof title, "Flight computer, %s (wind_noise, rtol %g, atol %g)", law.c_str(),
                solver.relative_tolerance, solver.absolute_tolerance);
  PrintTable(title, scores, wind.perturbations.size(), scores.front().name);
  const Score check = CompareReferences("", wind.study, MakeReference(wind, discrete, WithLever(tight, kTickLevers[0])),
                                        discrete_ref);
  std::printf("(reference check: the rtol 1e-10 runs with integrated rotors differ from the reference by %.2e m/s, "
              "%d flips)\n", check.worst_speed_error_mps, check.flips);
}

// The GTC, Mod and LQR rows (wind_noise's controllers 0-2 run continuously, 3-5 at 500 Hz), at
// the default rtol or at --fc-rtol's.
bool FlightComputerTables(std::uint64_t samples, int repetitions, double rtol) {
  Bench wind;
  wind.repetitions = repetitions;
  if (!Load(std::string(PERCH_SOURCE_DIR) + "/configs/wind_noise.yaml", samples, &wind)) return false;
  for (std::size_t k = 0; k < 3; ++k) FlightComputerTable(wind, k, k + 3, rtol);
  return true;
}

// --profile --flight-computer: the discrete controllers of wind_noise at the default tolerance.
bool ProfileFlightComputer(std::uint64_t samples, int repetitions) {
  Bench wind;
  if (!Load(std::string(PERCH_SOURCE_DIR) + "/configs/wind_noise.yaml", samples, &wind)) return false;
  SolverOptions solver = wind.study.simulation.solver;
  solver.relative_tolerance = SolverOptions{}.relative_tolerance;
  wind.study.simulation.solver = solver;
  for (std::size_t k = 3; k < 6; ++k) {
    Simulator simulator(solver);
    for (int rep = 0; rep < repetitions; ++rep) {
      for (std::size_t i = 0; i < wind.perturbations.size(); ++i) RunOne(wind.study, k, wind.perturbations[i], i, &simulator);
    }
  }
  return true;
}

// odeint dopri5 tightened until its worst contact-speed error is no larger than `target_mps` (perch's
// own at its tolerance): rtol and atol divided by 2 together from perch's, each candidate scored
// once, the first that meets the target timed with the full repetitions. The row that answers
// "what does odeint cost at perch's accuracy" (issue 15); no ratio target rides on it.
Score OdeintAtPerchAccuracy(const Bench& b, std::size_t k, const Reference& ref, const SolverOptions& solver,
                            double target_mps) {
  auto odeint_at = [&](const Bench& bench, double rtol, double atol) {
    char name[96];
    std::snprintf(name, sizeof name, "odeint dopri5 at perch's error, rtol %.3g", rtol);
    return Time(name, bench, ref, [&, rtol, atol](std::size_t i) {
      const Perturbation& p = bench.perturbations[i];
      return OdeintDopri5(MakeClosedLoop(bench.study, k, p), MakeInitialState(bench.study, k, p),
                          bench.study.simulation.max_time_s, rtol, atol);
    });
  };
  Bench once = b;
  once.repetitions = 1;
  double rtol = solver.relative_tolerance, atol = solver.absolute_tolerance;
  for (int halvings = 0; halvings < 40; ++halvings) {
    if (odeint_at(once, rtol, atol).worst_speed_error_mps <= target_mps) break;
    rtol /= 2;
    atol /= 2;
  }
  return odeint_at(b, rtol, atol);
}

int Main(int argc, char** argv) {
  std::uint64_t samples = 256;
  int repetitions = 5;
  bool tune = false, naive = true, profile = false, scaling_only = false, flight_computer_only = false;
  double flight_computer_rtol = SolverOptions{}.relative_tolerance;
  // The continuous loops' tables run this study's controllers (the tuned study, a TVLQR variant...).
  std::string study_path = std::string(PERCH_SOURCE_DIR) + "/configs/paper_mc.yaml";
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--samples") && a + 1 < argc) samples = std::strtoull(argv[++a], nullptr, 10);
    else if (!std::strcmp(argv[a], "--repetitions") && a + 1 < argc) repetitions = std::atoi(argv[++a]);
    else if (!std::strcmp(argv[a], "--tune")) tune = true;
    else if (!std::strcmp(argv[a], "--no-naive")) naive = false;
    else if (!std::strcmp(argv[a], "--profile")) profile = true;
    else if (!std::strcmp(argv[a], "--scaling")) scaling_only = true;
    else if (!std::strcmp(argv[a], "--flight-computer")) flight_computer_only = true;
    else if (!std::strcmp(argv[a], "--fc-rtol") && a + 1 < argc) flight_computer_rtol = std::strtod(argv[++a], nullptr);
    else if (!std::strcmp(argv[a], "--study") && a + 1 < argc) study_path = argv[++a];
    else {
      std::fprintf(stderr, "usage: perch_benchmark [--samples N] [--repetitions R] [--tune] [--no-naive] [--profile] "
                           "[--scaling] [--flight-computer] [--fc-rtol RTOL] [--study STUDY]\n");
      return 2;
    }
  }
  Bench b;
  b.repetitions = repetitions;
  if (!Load(study_path, samples, &b)) return 2;
  const SolverOptions& solver = b.study.simulation.solver;
  std::printf("perch_benchmark: %s, %llu samples, best of %d repetitions; perch's solver: %s, rtol %g, atol %g, "
              "max_order %d, nonlinear_convergence_coefficient %g; CVODES loaded from %s\n",
              study_path.c_str(), static_cast<unsigned long long>(samples), repetitions,
              ToString(solver.method).c_str(), solver.relative_tolerance, solver.absolute_tolerance, solver.max_order,
              solver.nonlinear_convergence_coefficient, LoadedCvodesLibrary().c_str());

  if (profile && flight_computer_only) return ProfileFlightComputer(samples, repetitions) ? 0 : 2;
  if (flight_computer_only) return FlightComputerTables(samples, repetitions, flight_computer_rtol) ? 0 : 2;
  if (profile) {
    for (std::size_t k = 0; k < b.study.controllers.size(); ++k) {
      Simulator simulator(solver);
      for (int rep = 0; rep < repetitions; ++rep) {
        for (const Perturbation& p : b.perturbations) RunOne(b.study, k, p, 0, &simulator);
      }
    }
    return 0;
  }

  if (scaling_only) naive = false;
  std::vector<Reference> refs;
  for (std::size_t k = 0; k < b.study.controllers.size(); ++k) refs.push_back(MakeReference(b, k));

  if (tune) {
    std::printf("\nSolver settings sweep (perch path, Adams unless noted)\n");
    std::printf("| controller | rtol | atol | max_order | nlscoef | restart at T_est | runs/s | steps/run | RHS/run | worst |dU| (m/s) | flips |\n");
    std::printf("|---|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|\n");
    for (std::size_t k = 0; k < b.study.controllers.size(); ++k) {
      for (double rtol : {1e-6, 3e-6, 1e-5, 3e-5, 1e-4}) {
        for (double atol : {1e-8, 1e-7, 1e-6}) {
          for (int order : {0, 4, 5}) {
            for (double coef : {0.0, 0.33}) {
             for (bool restart : {true, false}) {
              SolverOptions o = solver;
              o.restart_at_plan_end = restart;
              o.method = IntegrationMethod::kAdams;
              o.relative_tolerance = rtol;
              o.absolute_tolerance = atol;
              o.max_order = order;
              o.nonlinear_convergence_coefficient = coef;
              const Score s = TimeSolver("", b, k, refs[k], o);
              const double runs = b.perturbations.size();
              std::printf("| %s | %g | %g | %d | %g | %s | %.0f | %.1f | %.1f | %.2e | %d |\n",
                          b.study.controllers[k].name.c_str(), rtol, atol, order, coef, restart ? "yes" : "no",
                          runs / s.seconds, s.steps / runs, s.rhs / runs, s.worst_speed_error_mps, s.flips);
             }
            }
          }
        }
      }
    }
    return 0;
  }

  std::map<std::string, std::vector<Score>> system_scores;
  if (naive) system_scores = RunNaive(b, study_path, refs);

  for (std::size_t k = 0; k < b.study.controllers.size() && !scaling_only; ++k) {
    const ControllerSpec& spec = b.study.controllers[k];
    std::vector<Score> scores;
    scores.push_back(TimeSolver("perch (production path)", b, k, refs[k], solver));
    const double max_time = b.study.simulation.max_time_s;
    scores.push_back(Time("odeint dopri5", b, refs[k], [&](std::size_t i) {
      const Perturbation& p = b.perturbations[i];
      return OdeintDopri5(MakeClosedLoop(b.study, k, p), MakeInitialState(b.study, k, p), max_time,
                          solver.relative_tolerance, solver.absolute_tolerance);
    }));
    scores.push_back(Time("rk4 1 ms", b, refs[k], [&](std::size_t i) {
      const Perturbation& p = b.perturbations[i];
      return Rk4(MakeClosedLoop(b.study, k, p), MakeInitialState(b.study, k, p), max_time, 1e-3);
    }));
    SolverOptions serial = solver;
    serial.state_vector = StateVectorKind::kSerial;
    scores.push_back(TimeSolver("perch, NVECTOR_SERIAL", b, k, refs[k], serial));
    scores.push_back(OdeintAtPerchAccuracy(b, k, refs[k], solver, scores.front().worst_speed_error_mps));
    // ARKODE's explicit pairs on the continuous loop (the default integrator of a discrete one).
    for (int order : {3, 4, 5}) {
      SolverOptions erk = solver;
      erk.continuous_integrator = Integrator::kErk;
      erk.erk_order = order;
      static const char* const kPairs[] = {"3(2) Bogacki-Shampine", "4(3) Zonneveld", "5(4) Dormand-Prince"};
      scores.push_back(TimeSolver(std::string("perch, ARKODE ERK ") + kPairs[order - 3], b, k, refs[k], erk));
    }
    for (const char* method : {"naive", "perch_on_system"}) {
      auto it = system_scores.find(method);
      if (it != system_scores.end() && it->second.size() > k) scores.push_back(it->second[k]);
    }
    PrintTable(spec.name + ": " + std::to_string(b.perturbations.size()) + " samples of " + b.study.name, scores,
               b.perturbations.size(), "odeint dopri5");
  }

  const std::uint64_t batch_samples = std::max<std::uint64_t>(samples, 2048);
  const double one = BatchSeconds(b.study, batch_samples, 1, repetitions);
  const double two = BatchSeconds(b.study, batch_samples, 2, repetitions);
  std::printf("\nBatch runner (RunBatch, %llu samples x %zu controllers, best of %d): 1 thread %.3f s, 2 threads %.3f s, "
              "speed-up %.2fx\n",
              static_cast<unsigned long long>(batch_samples), b.study.controllers.size(), repetitions, one, two, one / two);
  if (scaling_only) return 0;

  if (!FlightComputerTables(samples, repetitions, flight_computer_rtol)) return 2;

  // Stiff variant: fast motors (k_m = 200 1/s) and high gains (tests/benchmarks/stiff_mc.yaml).
  Bench stiff;
  stiff.repetitions = repetitions;
  const std::string stiff_path = std::string(PERCH_SOURCE_DIR) + "/tests/benchmarks/stiff_mc.yaml";
  if (!Load(stiff_path, samples, &stiff)) return 2;
  for (std::size_t k = 0; k < stiff.study.controllers.size(); ++k) {
    const Reference ref = MakeReference(stiff, k);
    SolverOptions adams = stiff.study.simulation.solver, dense = adams, quotient = adams, klu = adams;
    adams.method = IntegrationMethod::kAdams;
    dense.method = quotient.method = klu.method = IntegrationMethod::kBdf;
    dense.max_order = quotient.max_order = klu.max_order = 0;
    quotient.jacobian = JacobianSource::kDifferenceQuotient;
    klu.linear_solver = LinearSolverKind::kKlu;
    std::vector<Score> scores = {
        TimeSolver("Adams", stiff, k, ref, adams),
        TimeSolver("BDF dense, analytic J", stiff, k, ref, dense),
        TimeSolver("BDF dense, difference-quotient J", stiff, k, ref, quotient),
        TimeSolver("BDF KLU, analytic J", stiff, k, ref, klu),
    };
    scores.push_back(Time("odeint dopri5", stiff, ref, [&](std::size_t i) {
      const Perturbation& p = stiff.perturbations[i];
      return OdeintDopri5(MakeClosedLoop(stiff.study, k, p), MakeInitialState(stiff.study, k, p),
                          stiff.study.simulation.max_time_s, adams.relative_tolerance, adams.absolute_tolerance);
    }));
    PrintTable("Stiff variant, " + stiff.study.controllers[k].name, scores, stiff.perturbations.size(), "Adams");
  }
  return 0;
}

}  // namespace
}  // namespace perch

int main(int argc, char** argv) { return perch::Main(argc, argv); }
