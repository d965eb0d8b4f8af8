// How one run is simulated: the integrator's settings (SolverOptions: method, tolerances, limits,
// how a discrete flight computer's ticks are crossed) and the study's `simulation:` section
// (SimulationOptions: time limit, floor, the rotors' start, the trace interval). Plain structs,
// SUNDIALS-free, so that the study (engine/study/study.h) holds them without the simulator.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "engine/core/enum_names.h"
#include "engine/core/status.h"

namespace perch {

enum class IntegrationMethod {
  kAdams,  // Adams-Moulton with fixed-point iteration: non-stiff, no Jacobian (the default)
  kBdf,    // BDF with Newton iteration and a direct linear solver (SolverOptions::linear_solver)
};
inline constexpr EnumName<IntegrationMethod> kIntegrationMethodNames[] = {
    {IntegrationMethod::kAdams, "adams"},
    {IntegrationMethod::kBdf, "bdf"}};
constexpr std::span<const EnumName<IntegrationMethod>> NamesOf(IntegrationMethod) { return kIntegrationMethodNames; }

// The linear solver of BDF's Newton iteration (unused by Adams). docs/performance.md says which
// to use when.
enum class LinearSolverKind {
  kDense,  // SUNDIALS' dense LU
  kKlu,    // SuiteSparse KLU on the closed loop's sparse Jacobian (51 of 100 entries; analytic only)
};
inline constexpr EnumName<LinearSolverKind> kLinearSolverKindNames[] = {
    {LinearSolverKind::kDense, "dense"},
    {LinearSolverKind::kKlu, "klu"}};
constexpr std::span<const EnumName<LinearSolverKind>> NamesOf(LinearSolverKind) { return kLinearSolverKindNames; }

// Where BDF's Newton matrix comes from (unused by Adams).
enum class JacobianSource {
  kAnalytic,            // plant and motor limits differentiated by hand, the mixer by its own
                        // derivative (controllers/mixer.h); the controller's thrust and moment
                        // sensitivities by central differences (the Controller interface exposes
                        // Compute only)
  kDifferenceQuotient,  // CVODE's own column-by-column difference quotients (dense only)
};
inline constexpr EnumName<JacobianSource> kJacobianSourceNames[] = {
    {JacobianSource::kAnalytic, "analytic"},
    {JacobianSource::kDifferenceQuotient, "difference_quotient"}};
constexpr std::span<const EnumName<JacobianSource>> NamesOf(JacobianSource) { return kJacobianSourceNames; }

// The N_Vector that holds the state. Not a study key: the serial vector is kept for the test that
// shows the fixed one gives bitwise the same runs, and for the benchmark.
enum class StateVectorKind {
  kFixed,   // engine/fixed_vector.h: 10 entries inline, compile-time length (the default)
  kSerial,  // SUNDIALS' NVECTOR_SERIAL
};

// How CVODE crosses a discrete flight computer's tick, where the held command jumps (unused by a
// continuous loop). Not a study key: none changes the model, and docs/performance.md ("Discrete
// flight computers") measures each against a tight run; the default won.
enum class TickCrossing {
  kContinue,        // stop at the tick (CVodeSetStopTime) and step on without CVodeReInit: the
                    // state is continuous across a tick, only its derivative jumps (the default)
  kReinit,          // CVodeReInit at every tick, from CVODE's own initial-step estimate (perch
                    // before issue 15: ~10 steps per 2 ms tick at order 1 and 2)
  kReinitLastStep,  // CVodeReInit at every tick with CVodeSetInitStep = the last accepted step
};
inline constexpr EnumName<TickCrossing> kTickCrossingNames[] = {
    {TickCrossing::kContinue, "continue"},
    {TickCrossing::kReinit, "reinit"},
    {TickCrossing::kReinitLastStep, "reinit_last_step"}};
constexpr std::span<const EnumName<TickCrossing>> NamesOf(TickCrossing) { return kTickCrossingNames; }

// Which SUNDIALS integrator a run uses (SolverOptions::continuous_integrator and
// discrete_integrator). Not study keys, like TickCrossing: neither changes the model. Between two
// ticks a discrete loop is smooth (the held command, the exact rotor lag), and at a tick only the
// forces' slope jumps: a one-step method loses nothing there, a multistep method the history it
// has built up. docs/performance.md measures both on both kinds of loop against a tight run.
enum class Integrator {
  kCvode,  // CVODES with `method` and the settings below (Adams by default; BDF if asked)
  kErk,    // ARKODE's ERKStep, an explicit Runge-Kutta pair (SolverOptions::erk_order)
};
inline constexpr EnumName<Integrator> kIntegratorNames[] = {
    {Integrator::kCvode, "cvode"},
    {Integrator::kErk, "erk"}};
constexpr std::span<const EnumName<Integrator>> NamesOf(Integrator) { return kIntegratorNames; }

// Defaults chosen by measurement (perch_benchmark --tune) against the accuracy target of
// docs/performance.md: worst contact-speed error <= 1e-4 m/s against an rtol 1e-10 run over the
// benchmark's samples of paper_mc, and no success flag flipped, for GTC and Mod.
struct SolverOptions {
  IntegrationMethod method = IntegrationMethod::kAdams;
  double relative_tolerance = 1e-6;
  double absolute_tolerance = 1e-8;
  std::int64_t max_steps = 20000;  // per run; exceeding it is an outcome, not an error
  // Wall-clock limit per run (the study's simulation.max_wall_seconds), checked after every step;
  // 0: none. Unlike max_steps and max_time_s it depends on the machine: such a run is not reproducible.
  double max_elapsed_seconds = 0.0;
  int max_order = 4;               // 0: CVODE's default (12 for Adams, 5 for BDF)
  double nonlinear_convergence_coefficient = 0.33;  // CVodeSetNonlinConvCoef; 0: CVODE's 0.1
  LinearSolverKind linear_solver = LinearSolverKind::kDense;  // BDF only
  JacobianSource jacobian = JacobianSource::kAnalytic;         // BDF only
  // Stop at the plan's end T_est, where the time-indexed reference jumps, and restart there.
  bool restart_at_plan_end = true;
  StateVectorKind state_vector = StateVectorKind::kFixed;
  // A discrete flight computer only (not study keys, above). With exact_rotor_lag the rotors'
  // first-order lag d(omega)/dt = k_m (c - omega) under the held, clipped command c is solved in
  // closed form between ticks, omega(t) = omega_k + (c - omega_k) (1 - exp(-k_m (t - t_k))), and
  // CVODE integrates the rigid body only: its forces are then continuous across a tick (only their
  // slope jumps). false: CVODE integrates all ten states, the rotors' derivative jumping at a tick.
  TickCrossing tick_crossing = TickCrossing::kContinue;
  bool exact_rotor_lag = true;
  // The order cap on a discrete loop (0: max_order's). The forces' slope jumps at every 2 ms tick,
  // so orders above 2 buy nothing there and their history carries the kink further.
  int discrete_max_order = 2;
  // The integrator of a continuous and of a discrete loop, and the ERK pair's order (3:
  // Bogacki-Shampine 3(2), 4: Zonneveld 4(3), 5: Dormand-Prince 5(4)), at the tolerances above.
  // kErk applies with method adams only (BDF, the stiff choice, is kept on every loop). On a
  // continuous loop ERK loses to Adams and is kept for the benchmark only: it takes more steps, and
  // the reference's jump at T_est (evaluated on its near side at the restart) can fail its error
  // test repeatedly there (docs/performance.md).
  Integrator continuous_integrator = Integrator::kCvode;
  Integrator discrete_integrator = Integrator::kErk;
  int erk_order = 4;

  Status IsValid() const;  // kBadInput naming the key, its value and the violated constraint
};

// How the rotors are spinning at t = 0.
enum class InitialRotors {
  kHover,  // all four at hover speed
  kPlan,   // at the speeds the mixer gives for the plan's own t = 0 command (thrust m g, moment
           // I thetaddot_d(0)): the vehicle was already spun up for the manoeuvre
};
inline constexpr EnumName<InitialRotors> kInitialRotorsNames[] = {
    {InitialRotors::kHover, "hover"},
    {InitialRotors::kPlan, "plan"}};
constexpr std::span<const EnumName<InitialRotors>> NamesOf(InitialRotors) { return kInitialRotorsNames; }

// The longest time series a run may record (perch simulate), about 0.2 GB of TraceRow.
inline constexpr double kMaxTraceRows = 1e6;
inline constexpr const char* kTraceIntervalConstraint =
    "max_time_s / 1e6 <= trace_interval_s <= max_time_s (a trace holds at most 1e6 rows)";

struct SimulationOptions {
  SolverOptions solver;
  double max_time_s = 1.0;     // simulated time limit: no contact by then is a timeout
  double floor_z_m = -1.0;     // a ground strike is z falling below this height (or starting below it)
  InitialRotors initial_rotors = InitialRotors::kPlan;
  double trace_interval_s = 0.001;  // sampling of time series (perch simulate)

  Status IsValid() const;  // kBadInput naming the key, its value and the violated constraint
};

}  // namespace perch
