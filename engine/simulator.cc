// The closed loop's SUNDIALS integration: by default CVODES for a continuous loop and ARKODE's
// ERKStep for a discrete flight computer's (SolverOptions::continuous_integrator and
// discrete_integrator). engine/core/ode_integration.cc holds the auxiliary ODEs' own;
// engine/fixed_vector.cc, the state's N_Vector, sees SUNDIALS' vector header only.
#include "engine/simulator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <optional>
#include <stdexcept>

#include <arkode/arkode_erkstep.h>
#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.hpp>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "controllers/mixer.h"
#include "engine/closed_loop.h"
#include "engine/fixed_vector.h"
#include "engine/run_memory.h"
#include "engine/core/format.h"
#include "engine/core/philox_streams.h"

namespace perch {

// The integrators carry the plant's ten states, then a controller's continuous states when it
// declares some (ClosedLoop::StateLayout): a loop without them runs on the fixed ten-entry vector.
static_assert(ClosedLoopStateLayout{}.size() == kStateSize, "a law without memory adds no state");

namespace {

struct RunData {
  const ClosedLoop* loop = nullptr;
  std::size_t size = kStateSize;  // of the integrator's vector: the plant's, then the controller's continuous states
  bool non_finite = false;
  std::string solver_message;
  // A discrete flight computer's zero-order hold: the command of the last tick.
  bool held = false;
  RotorSpeeds held_command{};
  ControlOutput held_control;
  // A law with memory: the run's memory and scratch for the wide vector, kept across runs (Reset)
  // so that a run allocates nothing after the first.
  RunMemory memory;
  std::vector<double> scratch, jacobian;

  // A new run's data for `l`, with the buffers' capacity kept.
  void Reset(const ClosedLoop* l) {
    RunData fresh;
    std::swap(fresh.memory, memory);
    fresh.scratch.swap(scratch);
    fresh.jacobian.swap(jacobian);
    fresh.loop = l;
    *this = std::move(fresh);
  }
  // SolverOptions::exact_rotor_lag on a discrete loop: the rotors follow the closed form from the
  // last tick, and CVODE's four rotor entries are constants it carries but nobody reads.
  bool exact_lag = false;
  double segment_start_s = 0.0;            // the last tick t_k
  RotorSpeeds segment_start_radps{};       // omega(t_k)
  RotorSpeeds segment_target_radps{};      // the held command clipped to the plant's motor limits
};

// A new segment of the exact rotor lag at tick time t_s from the rotor speeds there.
void BeginRotorSegment(double t_s, const double* state, RunData* data) {
  data->segment_start_s = t_s;
  for (std::size_t i = 0; i < 4; ++i) data->segment_start_radps[i] = state[kRotor1 + i];
  data->segment_target_radps = ClipRotorCommand(data->loop->plant, data->held_command);
}

// The rotor entries of `state` at t_s: the exact response to the held command since the last tick
// (exact lag), or left as integrated. expm1 keeps omega(t_k) bit for bit and the small differences
// accurate.
void FillRotors(const RunData& data, double t_s, double* state) {
  if (!data.exact_lag) return;
  const double approach = -std::expm1(-data.loop->plant.motor_gain_per_s * (t_s - data.segment_start_s));
  for (std::size_t i = 0; i < 4; ++i) {
    const double start = data.segment_start_radps[i];
    state[kRotor1 + i] = start + (data.segment_target_radps[i] - start) * approach;
  }
}

bool AllFinite(const double* v, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

// The right-hand side of a loop whose controller carries continuous states (the wide vector).
int WideRhs(sunrealtype t, const double* yv, double* dv, RunData* data) {
  std::vector<double>& y = data->scratch;
  y.assign(yv, yv + data->size);
  FillRotors(*data, t, y.data());
  if (!AllFinite(y.data(), y.size())) {
    data->non_finite = true;
    return -1;
  }
  const std::span<double> dy(dv, data->size);
  ClosedLoopDerivative(*data->loop, t, y, dy, data->held ? &data->held_command : nullptr, data->memory.Held(data->held));
  if (data->exact_lag) {
    for (std::size_t i = kRotor1; i < kStateSize; ++i) dy[i] = 0.0;  // solved in closed form
  }
  if (!AllFinite(dv, data->size)) {
    data->non_finite = true;
    return -1;
  }
  return 0;
}

int ClosedLoopRhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) {
  auto* data = static_cast<RunData*>(user_data);
  const double* yv = N_VGetArrayPointer(y);
  double* dv = N_VGetArrayPointer(ydot);
  if (data->size > kStateSize) return WideRhs(t, yv, dv, data);
  State state;
  for (std::size_t i = 0; i < kStateSize; ++i) state[i] = yv[i];
  FillRotors(*data, t, state.data());
  if (!AllFinite(state.data(), kStateSize)) {
    data->non_finite = true;
    return -1;  // unrecoverable: CVODE stops with CV_RHSFUNC_FAIL
  }
  ControlOutput control;
  const RotorSpeeds command = data->held ? data->held_command : ClosedLoopCommand(*data->loop, t, state, &control);
  State derivative;
  StateDerivative(data->loop->plant, state, command, &derivative, data->loop->wind.At(t));
  if (data->exact_lag) {
    for (std::size_t i = kRotor1; i < kStateSize; ++i) derivative[i] = 0.0;  // solved in closed form
  }
  if (!AllFinite(derivative.data(), kStateSize)) {
    data->non_finite = true;
    return -1;
  }
  for (std::size_t i = 0; i < kStateSize; ++i) dv[i] = derivative[i];
  return 0;
}

// CVODE's Jacobian callback: ClosedLoopJacobian into the dense or the CSC sparse matrix (CVODE
// zeroes the matrix, structure included, before each call, so the pattern is written every time).
// CVODE's rotor entries under the exact lag are constants nothing reads: their rows and columns
// of the row-major n x n Jacobian J are zero.
template <class Entry>
void ZeroExactLagRotors(std::size_t n, Entry J) {
  for (std::size_t r = 0; r < n; ++r) {
    for (std::size_t c = kRotor1; c < kStateSize; ++c) J(r, c) = J(c, r) = 0.0;
  }
}

// Writes the Jacobian J(row, column) into CVODE's dense or CSC sparse matrix (CVODE zeroes the
// matrix, structure included, before each call, so the pattern is written every time).
template <class Entry>
void WriteJacobian(std::size_t n, Entry J, SUNMatrix matrix) {
  if (SUNMatGetID(matrix) == SUNMATRIX_DENSE) {
    for (std::size_t col = 0; col < n; ++col) {
      double* column = SUNDenseMatrix_Column(matrix, static_cast<sunindextype>(col));
      for (std::size_t row = 0; row < n; ++row) column[row] = J(row, col);
    }
    return;
  }
  const ClosedLoopStateLayout layout{kStateSize, n - kStateSize};
  sunindextype* column_starts = SUNSparseMatrix_IndexPointers(matrix);
  sunindextype* rows = SUNSparseMatrix_IndexValues(matrix);
  double* values = SUNSparseMatrix_Data(matrix);
  sunindextype k = 0;
  for (std::size_t col = 0; col < n; ++col) {
    column_starts[col] = k;
    for (std::size_t row = 0; row < n; ++row) {
      if (!ClosedLoopJacobianPattern(layout, row, col)) continue;
      rows[k] = static_cast<sunindextype>(row);
      values[k] = J(row, col);
      ++k;
    }
  }
  column_starts[n] = k;
}

// CVODE's Jacobian callback: ClosedLoopJacobian, the plant's alone or the wide vector's.
int ClosedLoopJacobianFn(sunrealtype t, N_Vector y, N_Vector /*fy*/, SUNMatrix matrix, void* user_data,
                         N_Vector /*tmp1*/, N_Vector /*tmp2*/, N_Vector /*tmp3*/) {
  auto* data = static_cast<RunData*>(user_data);
  const double* yv = N_VGetArrayPointer(y);
  const std::size_t n = data->size;
  if (n == kStateSize) {
    State state;
    for (std::size_t i = 0; i < kStateSize; ++i) state[i] = yv[i];
    FillRotors(*data, t, state.data());
    StateMatrix J;
    ClosedLoopJacobian(*data->loop, t, state, &J);
    auto entry = [&J](std::size_t r, std::size_t c) -> double& { return J[r][c]; };
    if (data->exact_lag) ZeroExactLagRotors(n, entry);
    WriteJacobian(n, entry, matrix);
    return 0;
  }
  std::vector<double>& wide = data->scratch;
  wide.assign(yv, yv + n);
  FillRotors(*data, t, wide.data());
  std::vector<double>& J = data->jacobian;
  J.resize(n * n);
  ClosedLoopJacobian(*data->loop, t, wide, data->memory.Held(data->held), J);
  auto entry = [&J, n](std::size_t r, std::size_t c) -> double& { return J[r * n + c]; };
  if (data->exact_lag) ZeroExactLagRotors(n, entry);
  WriteJacobian(n, entry, matrix);
  return 0;
}

sunindextype JacobianNonZeros(std::size_t n) {
  const ClosedLoopStateLayout layout{kStateSize, n - kStateSize};
  sunindextype count = 0;
  for (std::size_t row = 0; row < n; ++row) {
    for (std::size_t col = 0; col < n; ++col) count += ClosedLoopJacobianPattern(layout, row, col) ? 1 : 0;
  }
  return count;
}

// g0 crosses zero upwards when the pad reaches the wall; g1 downwards when z reaches the floor.
int ContactRoots(sunrealtype /*t*/, N_Vector y, sunrealtype* g, void* user_data) {
  const auto* data = static_cast<const RunData*>(user_data);
  const double* yv = N_VGetArrayPointer(y);
  g[0] = yv[kX] + data->loop->mechanism_offset_m - data->loop->wall_x_m;
  g[1] = yv[kZ] - data->loop->floor_z_m;
  return 0;
}

void CaptureError(int /*error_code*/, const char* module, const char* function, char* msg, void* user_data) {
  auto* data = static_cast<RunData*>(user_data);
  data->solver_message = std::string(module) + "/" + function + ": " + msg;
}

// CVODE's and ARKODE's return values, which Integrate and Classify read as one.
static_assert(CV_SUCCESS == ARK_SUCCESS && CV_TSTOP_RETURN == ARK_TSTOP_RETURN && CV_ROOT_RETURN == ARK_ROOT_RETURN);

std::string FlagName(int flag, bool erk) {
  char* name = erk ? ERKStepGetReturnFlagName(flag) : CVodeGetReturnFlagName(flag);
  std::string text = name != nullptr ? name : std::to_string(flag);
  std::free(name);
  return text;
}

// The ticks and pose samples of a discrete flight computer, in time order. Tick k at t_k = k / rate
// computes the held command from MeasuredState: the pose sampled at t_k - pose_delay_s (before
// t = 0, the initial pose extrapolated back along the initial velocity and pitch rate: the vehicle
// was flying its approach) and the rates at t_k.
class TickSchedule {
 public:
  TickSchedule(const ClosedLoop& loop, const State& initial, std::vector<std::array<double, 3>>* poses)
      : loop_(loop), computer_(*loop.flight_computer), initial_(initial), poses_(poses) {
    capacity_ = computer_.PendingPoseCapacity();
    if (poses_->size() < capacity_) poses_->resize(capacity_);
    // The first tick whose pose is sampled at t >= 0.
    first_sampled_ = static_cast<long long>(std::ceil(computer_.pose_delay_s * computer_.rate_hz));
    while (first_sampled_ > 0 && PoseTime(first_sampled_ - 1) >= 0.0) --first_sampled_;
    while (PoseTime(first_sampled_) < 0.0) ++first_sampled_;
    next_pose_ = first_sampled_;
    // Events closer than this are one stop (k / rate - delay and j / rate may differ by an ulp).
    tolerance_s_ = 1e-9 * computer_.period_s();
  }

  double NextEventTime() const {
    double next = computer_.TickTime(next_tick_);
    if (Delayed()) next = std::min(next, PoseTime(next_pose_));
    return next;
  }

  // At an event time t with the state y(t) (and the controller's continuous states there): stores
  // the pose samples due, then runs the tick due. Returns true when a tick ran (the held command
  // jumps there).
  bool Process(double t_s, const double* y, std::span<const double> continuous, RunData* data) {
    if (Delayed()) {
      for (; PoseTime(next_pose_) <= t_s + tolerance_s_; ++next_pose_) {
        (*poses_)[static_cast<std::size_t>(next_pose_) % capacity_] = {y[kX], y[kZ], y[kPitch]};
      }
    }
    if (computer_.TickTime(next_tick_) > t_s + tolerance_s_) return false;
    Tick(next_tick_++, y, continuous, data);
    return true;
  }

 private:
  void Tick(long long k, const double* y, std::span<const double> continuous, RunData* data) const {
    State now;
    for (std::size_t i = 0; i < kStateSize; ++i) now[i] = y[i];
    std::array<double, 3> pose = {now[kX], now[kZ], now[kPitch]};
    if (Delayed()) {
      if (k < first_sampled_) {
        const double back_s = PoseTime(k);  // < 0
        pose = {initial_[kX] + initial_[kU] * back_s, initial_[kZ] + initial_[kW] * back_s,
                initial_[kPitch] + initial_[kQ] * back_s};
      } else {
        pose = (*poses_)[static_cast<std::size_t>(k) % capacity_];
      }
    }
    RigidBodyValues normals{};
    if (computer_.HasNoise()) {
      SensorNoiseNormals(loop_.noise_seed, loop_.noise_index, static_cast<std::uint64_t>(k), normals);
    }
    const State measured = MeasuredState(computer_, now, pose, normals);
    const double t_k = computer_.TickTime(k);
    if (data->memory.active()) {
      data->held_control = data->memory.Tick(loop_, k, t_k, measured, continuous);
    } else {
      data->held_control = loop_.controller->Compute(t_k, measured, *loop_.plan);
    }
    data->held_command = MixToRotorSpeeds(loop_.mixer, loop_.nominal, data->held_control.command);
    data->held = true;
  }

  bool Delayed() const { return computer_.pose_delay_s > 0.0; }
  // When tick k's pose is sampled.
  double PoseTime(long long k) const { return computer_.TickTime(k) - computer_.pose_delay_s; }

  const ClosedLoop& loop_;
  const FlightComputer& computer_;
  State initial_;
  std::vector<std::array<double, 3>>* poses_;  // ring buffer of pose samples waiting for their tick
  std::size_t capacity_ = 0;
  double tolerance_s_ = 0.0;
  long long first_sampled_ = 0;
  long long next_tick_ = 0;
  long long next_pose_ = 0;
};

// One call of Simulator::Run: what was asked, and what the integration carries from step to step.
struct RunState {
  RunState(const ClosedLoop& l, double max_time, std::vector<TraceRow>* rows, double interval_s)
      : loop(l), max_time_s(max_time), trace(rows), trace_interval_s(interval_s) {}

  const ClosedLoop& loop;
  const double max_time_s;
  std::vector<TraceRow>* const trace;  // null: no time series
  const double trace_interval_s;
  std::optional<TickSchedule> ticks;  // a discrete loop's ticks and pose samples
  double plan_end_s = 0.0;
  bool restart_pending = false;  // the stop at the plan's end is still ahead

  double t = 0.0;
  int flag = 0;  // the integrator's last return (CVODE's and ARKODE's codes agree, FlagName)
  std::int64_t steps_taken = 0;   // against SolverOptions::max_steps
  std::int64_t output_index = 1;  // the next trace row is at output_index * trace_interval_s
  bool step_limit = false;
  bool wall_limit = false;  // issue 7: the optional, non-deterministic wall-clock limit
  // Counters of the segments before a restart (CVodeReInit zeroes CVODE's own; ERKStepReset keeps
  // ARKODE's).
  long steps = 0, rhs = 0;
};

}  // namespace

struct Simulator::Impl {
  explicit Impl(const SolverOptions& o) : options(o) { AllocateVectors(); }
  ~Impl() { FreeIntegrators(); }

  void AllocateVectors() {
    y = NewVector();
    dky = NewVector();
    if (y == nullptr || dky == nullptr) throw std::runtime_error("SUNDIALS: could not allocate the state vector");
  }
  void FreeIntegrators() {
    if (cvode_mem != nullptr) CVodeFree(&cvode_mem);
    if (erk_mem != nullptr) ERKStepFree(&erk_mem);
    if (linear_solver != nullptr) SUNLinSolFree(linear_solver);
    if (matrix != nullptr) SUNMatDestroy(matrix);
    if (nonlinear_solver != nullptr) SUNNonlinSolFree(nonlinear_solver);
    if (dky != nullptr) N_VDestroy(dky);
    if (y != nullptr) N_VDestroy(y);
    cvode_mem = erk_mem = nullptr;
    linear_solver = nullptr;
    matrix = nullptr;
    nonlinear_solver = nullptr;
    dky = y = nullptr;
  }
  // A loop whose vector has another length than the last one's: the integrators start afresh at
  // that length (their first run is a creation, which CVodeReInit's runs equal bit for bit).
  void Resize(std::size_t n) {
    if (n == size) return;
    FreeIntegrators();
    size = n;
    applied_max_order = 0;
    initial_step_set = false;
    AllocateVectors();
  }

  N_Vector NewVector() {
    return options.state_vector == StateVectorKind::kFixed && size == kStateSize
               ? NewFixedVector(context)
               : N_VNew_Serial(static_cast<sunindextype>(size), context);
  }

  void Check(int flag, const char* call) const {
    if (flag < 0) {
      throw std::runtime_error(std::string(erk ? "ARKODE " : "CVODES ") + call + " failed: " + FlagName(flag, erk));
    }
  }

  // First run: create and configure; later runs: CVodeReInit only (no allocation).
  void Prepare(const State& initial) {
    double* yv = N_VGetArrayPointer(y);
    for (std::size_t i = 0; i < kStateSize; ++i) yv[i] = initial[i];
    const std::span<const double> start = data.memory.initial_continuous();
    if (start.size() != size - kStateSize) throw std::logic_error("the controller's memory does not fit the vector");
    std::copy(start.begin(), start.end(), yv + kStateSize);
    if (erk) {
      PrepareErk();
      return;
    }
    if (cvode_mem != nullptr) {
      Check(CVodeReInit(cvode_mem, 0.0, y), "CVodeReInit");
      // TickCrossing::kReinitLastStep's initial step outlives CVodeReInit: back to CVODE's estimate.
      if (initial_step_set) Check(CVodeSetInitStep(cvode_mem, 0.0), "CVodeSetInitStep");
      initial_step_set = false;
      return;
    }
    const bool adams = options.method == IntegrationMethod::kAdams;
    cvode_mem = CVodeCreate(adams ? CV_ADAMS : CV_BDF, context);
    if (cvode_mem == nullptr) throw std::runtime_error("CVODES CVodeCreate failed");
    Check(CVodeInit(cvode_mem, ClosedLoopRhs, 0.0, y), "CVodeInit");
    Check(CVodeSStolerances(cvode_mem, options.relative_tolerance, options.absolute_tolerance), "CVodeSStolerances");
    cvode_rtol = options.relative_tolerance;
    Check(CVodeSetUserData(cvode_mem, &data), "CVodeSetUserData");
    Check(CVodeSetErrHandlerFn(cvode_mem, CaptureError, &data), "CVodeSetErrHandlerFn");
    // The step limit is counted per run in Run(); CVODE's own per-call limit stays out of the way.
    Check(CVodeSetMaxNumSteps(cvode_mem, -1), "CVodeSetMaxNumSteps");
    if (options.max_order > 0) Check(CVodeSetMaxOrd(cvode_mem, options.max_order), "CVodeSetMaxOrd");
    applied_max_order = MaxOrder(false);
    Check(CVodeRootInit(cvode_mem, 2, ContactRoots), "CVodeRootInit");
    int directions[2] = {+1, -1};
    Check(CVodeSetRootDirection(cvode_mem, directions), "CVodeSetRootDirection");
    Check(CVodeSetNoInactiveRootWarn(cvode_mem), "CVodeSetNoInactiveRootWarn");
    if (adams) {
      nonlinear_solver = SUNNonlinSol_FixedPoint(y, 0, context);
      if (nonlinear_solver == nullptr) throw std::runtime_error("SUNNonlinSol_FixedPoint failed");
      Check(CVodeSetNonlinearSolver(cvode_mem, nonlinear_solver), "CVodeSetNonlinearSolver");
    } else if (options.linear_solver == LinearSolverKind::kDense) {
      const auto n = static_cast<sunindextype>(size);
      matrix = SUNDenseMatrix(n, n, context);
      linear_solver = matrix != nullptr ? SUNLinSol_Dense(y, matrix, context) : nullptr;
      if (matrix == nullptr || linear_solver == nullptr) throw std::runtime_error("SUNDIALS dense solver failed");
      Check(CVodeSetLinearSolver(cvode_mem, linear_solver, matrix), "CVodeSetLinearSolver");
      if (options.jacobian == JacobianSource::kAnalytic) Check(CVodeSetJacFn(cvode_mem, ClosedLoopJacobianFn), "CVodeSetJacFn");
    } else {
      const auto n = static_cast<sunindextype>(size);
      matrix = SUNSparseMatrix(n, n, JacobianNonZeros(size), CSC_MAT, context);
      linear_solver = matrix != nullptr ? SUNLinSol_KLU(y, matrix, context) : nullptr;
      if (matrix == nullptr || linear_solver == nullptr) throw std::runtime_error("SUNDIALS KLU solver failed");
      Check(CVodeSetLinearSolver(cvode_mem, linear_solver, matrix), "CVodeSetLinearSolver");
      Check(CVodeSetJacFn(cvode_mem, ClosedLoopJacobianFn), "CVodeSetJacFn");
    }
    if (options.nonlinear_convergence_coefficient > 0.0) {
      Check(CVodeSetNonlinConvCoef(cvode_mem, options.nonlinear_convergence_coefficient), "CVodeSetNonlinConvCoef");
    }
  }

  // ARKODE's ERKStep: the same tolerances, roots and error capture as CVODE.
  // ERKStepReInit is a first initialisation (counters, step-size history and adaptivity state
  // cleared), so a run does not depend on the one before it on this simulator.
  void PrepareErk() {
    if (erk_mem != nullptr) {
      Check(ERKStepReInit(erk_mem, ClosedLoopRhs, 0.0, y), "ERKStepReInit");
      return;
    }
    erk_mem = ERKStepCreate(ClosedLoopRhs, 0.0, y, context);
    if (erk_mem == nullptr) throw std::runtime_error("ARKODE ERKStepCreate failed");
    Check(ERKStepSStolerances(erk_mem, options.relative_tolerance, options.absolute_tolerance), "ERKStepSStolerances");
    erk_rtol = options.relative_tolerance;
    Check(ERKStepSetUserData(erk_mem, &data), "ERKStepSetUserData");
    Check(ERKStepSetErrHandlerFn(erk_mem, CaptureError, &data), "ERKStepSetErrHandlerFn");
    Check(ERKStepSetMaxNumSteps(erk_mem, -1), "ERKStepSetMaxNumSteps");
    const ARKODE_ERKTableID table = options.erk_order == 3 ? ARKODE_BOGACKI_SHAMPINE_4_2_3
                                    : options.erk_order == 4 ? ARKODE_ZONNEVELD_5_3_4
                                                             : ARKODE_DORMAND_PRINCE_7_4_5;
    Check(ERKStepSetTableNum(erk_mem, table), "ERKStepSetTableNum");
    Check(ERKStepRootInit(erk_mem, 2, ContactRoots), "ERKStepRootInit");
    int directions[2] = {+1, -1};
    Check(ERKStepSetRootDirection(erk_mem, directions), "ERKStepSetRootDirection");
    Check(ERKStepSetNoInactiveRootWarn(erk_mem), "ERKStepSetNoInactiveRootWarn");
  }

  // The study's relative tolerance, or the controller's cap when smaller
  // (Controller::RelativeToleranceCap), set only when it changes (CVodeReInit keeps it).
  void ApplyTolerance(const ClosedLoop& loop) {
    double rtol = options.relative_tolerance;
    const double cap = loop.controller != nullptr ? loop.controller->RelativeToleranceCap() : 0.0;
    if (cap > 0.0) rtol = std::min(rtol, cap);
    double& applied = erk ? erk_rtol : cvode_rtol;
    if (rtol == applied) return;
    if (erk) Check(ERKStepSStolerances(erk_mem, rtol, options.absolute_tolerance), "ERKStepSStolerances");
    else Check(CVodeSStolerances(cvode_mem, rtol, options.absolute_tolerance), "CVodeSStolerances");
    applied = rtol;
  }

  // The integrator's calls that both paths make, on the one this run uses.
  void SetStopTime(double t_s) {
    if (erk) Check(ERKStepSetStopTime(erk_mem, t_s), "ERKStepSetStopTime");
    else Check(CVodeSetStopTime(cvode_mem, t_s), "CVodeSetStopTime");
  }
  int StepOnce(RunState* run) {
    return erk ? ERKStepEvolve(erk_mem, run->max_time_s, y, &run->t, ARK_ONE_STEP)
               : CVode(cvode_mem, run->max_time_s, y, &run->t, CV_ONE_STEP);
  }
  int Interpolate(double t_s) {
    return erk ? ERKStepGetDky(erk_mem, t_s, 0, dky) : CVodeGetDky(cvode_mem, t_s, 0, dky);
  }

  // The order cap of a continuous or a discrete loop (CVODE's default resolved).
  int MaxOrder(bool discrete) const {
    const int base = options.max_order > 0 ? options.max_order : (options.method == IntegrationMethod::kAdams ? 12 : 5);
    return discrete && options.discrete_max_order > 0 ? std::min(base, options.discrete_max_order) : base;
  }

  // A trace row at (t, y): the held command of a discrete loop, or the controller's at (t, y).
  void Record(const RunState& run, double t, const double* yv) const {
    TraceRow row;
    row.time_s = t;
    for (std::size_t i = 0; i < kStateSize; ++i) row.state[i] = yv[i];
    FillRotors(data, t, row.state.data());
    const std::span<const double> continuous(yv + kStateSize, size - kStateSize);
    if (data.held) {
      row.control = data.held_control;
      row.rotor_command_radps = data.held_command;
    } else {
      row.rotor_command_radps =
          ClosedLoopCommand(run.loop, t, row.state, &row.control, ControllerMemory{continuous, data.memory.discrete()});
    }
    if (data.memory.active()) row.controller_state = data.memory.Values(continuous);
    run.trace->push_back(row);
  }

  // The runs decided before integrating: a non-finite initial state, a start below the floor, or
  // the pad already at the wall. CVODE reports neither root at t0, and the floor's only fires on a
  // downward crossing: a start below the floor would otherwise fly on under it.
  bool EndsAtStart(const RunState& run, const State& initial, Outcome* outcome) {
    if (!AllFinite(initial.data(), kStateSize)) {
      outcome->kind = OutcomeKind::kNonFinite;
      outcome->message = "initial state is not finite";
    } else if (initial[kZ] < run.loop.floor_z_m) {
      outcome->kind = OutcomeKind::kGroundStrike;
      outcome->message = "z = " + FormatDouble(initial[kZ]) + " m at t = 0 is below the floor at " +
                         FormatDouble(run.loop.floor_z_m) + " m";
    } else if (initial[kX] + run.loop.mechanism_offset_m >= run.loop.wall_x_m) {
      // Already touching: CVODE does not report a root at t0. A contact at t = 0.
      outcome->kind = OutcomeKind::kContact;
    } else {
      return false;
    }
    outcome->state = initial;
    const std::span<const double> memory = data.memory.initial_continuous();
    if (data.memory.active()) outcome->controller_state = data.memory.Values(memory);
    if (run.trace != nullptr && outcome->kind != OutcomeKind::kNonFinite) {
      // A trace row at t = 0 reads the initial state with the controller's memory there.
      data.scratch.assign(initial.begin(), initial.end());
      data.scratch.insert(data.scratch.end(), memory.begin(), memory.end());
      Record(run, 0.0, data.scratch.data());
    }
    return true;
  }

  // Tick 0 of a discrete loop, the integrator (re)initialised at the initial state, the first stop time.
  void Start(RunState* run, const State& initial) {
    // A study that asks for BDF (a stiff plant) keeps it on every loop: ERK is the non-stiff choice.
    erk = options.method == IntegrationMethod::kAdams &&
          (run->loop.IsDiscrete() ? options.discrete_integrator : options.continuous_integrator) == Integrator::kErk;
    if (run->loop.IsDiscrete()) {
      run->ticks.emplace(run->loop, initial, &pose_samples);
      run->ticks->Process(0.0, initial.data(), {}, &data);  // tick 0 (which starts the memory): the command held from t = 0
      data.exact_lag = options.exact_rotor_lag;
      BeginRotorSegment(0.0, initial.data(), &data);
    }
    Prepare(initial);
    ApplyTolerance(run->loop);
    const int max_order = MaxOrder(run->ticks.has_value());
    if (!erk && max_order != applied_max_order) {  // CVodeReInit keeps the cap: set only on a change
      Check(CVodeSetMaxOrd(cvode_mem, max_order), "CVodeSetMaxOrd");
      applied_max_order = max_order;
    }
    // The reference by time has a jump at the plan's end T_est (the pitch acceleration of the cubic
    // profile, and the jerk the lag compensation feeds forward, drop to zero), and GTC's contact
    // comes close to it. A multistep method stepping across the jump carries it in its history;
    // stopping there and restarting (CVodeReInit) keeps the error estimate honest:
    // docs/performance.md has the measurement (contact-speed error 4e-4 -> below 1e-4 m/s at the
    // same tolerance). A discrete loop sees the jump only at its ticks, which it stops at anyway.
    run->plan_end_s = run->loop.plan != nullptr ? run->loop.plan->duration_s() : 0.0;
    run->restart_pending = !run->ticks && options.restart_at_plan_end && run->plan_end_s > 0.0 &&
                           run->plan_end_s < run->max_time_s;
    SetStopTime(NextStop(*run));
    if (run->trace != nullptr) Record(*run, 0.0, N_VGetArrayPointer(y));
  }

  // Where CVODE must stop next: the plan's end, the next tick or pose sample, or max_time_s.
  double NextStop(const RunState& run) const {
    double stop = run.restart_pending ? run.plan_end_s : run.max_time_s;
    if (run.ticks) stop = std::min(stop, run.ticks->NextEventTime());
    return stop;
  }

  void AddCounters(RunState* run) const {
    long segment_steps = 0, segment_rhs = 0, jacobian_rhs = 0;
    if (erk) {
      ERKStepGetNumSteps(erk_mem, &segment_steps);
      ERKStepGetNumRhsEvals(erk_mem, &segment_rhs);
    } else {
      CVodeGetNumSteps(cvode_mem, &segment_steps);
      CVodeGetNumRhsEvals(cvode_mem, &segment_rhs);
      // The dense difference quotients' evaluations (0 with the analytic Jacobian).
      if (linear_solver != nullptr) CVodeGetNumLinRhsEvals(cvode_mem, &jacobian_rhs);
    }
    run->steps += segment_steps;
    run->rhs += segment_rhs + jacobian_rhs;
  }

  // One step at a time with tout = max_time_s on every call: the step sequence (CVODE's initial
  // step estimate uses tout) is then the same with and without a trace, so `perch replay`
  // reproduces a batch record bit for bit. Ends at a root, at max_time_s, at a failure or a limit.
  void Integrate(RunState* run) {
    const auto wall_start = std::chrono::steady_clock::now();
    while (true) {
      run->flag = StepOnce(run);
      if (run->flag < 0) break;
      // A non-finite right-hand side returns -1, which should stop CVODE (CV_RHSFUNC_FAIL). SUNDIALS
      // 6.4's fixed-point solver (Adams) instead breaks out of its iteration and reports a
      // recoverable convergence failure, so CVODE retries ever smaller steps up to the NaN and only
      // the step limit ends the run. Stop at the first non-finite evaluation instead
      // (tests/engine/simulator_test.cc).
      if (data.non_finite) break;
      ++run->steps_taken;
      if (run->trace != nullptr) RecordStepRows(run);
      if (run->flag == CV_ROOT_RETURN || run->t >= run->max_time_s) break;
      if (run->flag == CV_TSTOP_RETURN && !ContinueAfterStop(run)) break;
      if (run->steps_taken >= options.max_steps) {
        run->step_limit = true;
        break;
      }
      if (options.max_elapsed_seconds > 0.0 &&
          std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count() >
              options.max_elapsed_seconds) {
        run->wall_limit = true;
        break;
      }
    }
  }

  // The trace rows that fall within the step just taken, interpolated with CVodeGetDky.
  void RecordStepRows(RunState* run) {
    for (double tout = run->output_index * run->trace_interval_s; tout < run->t && tout <= run->max_time_s;
         tout = ++run->output_index * run->trace_interval_s) {
      if (Interpolate(tout) == CV_SUCCESS) Record(*run, tout, N_VGetArrayPointer(dky));
    }
  }

  // At a stop time: the plan's end (CVODE restarts) or a discrete loop's event (ticks run there
  // and CVODE crosses them as options.tick_crossing says), then the next stop. False when the run
  // has reached its end.
  bool ContinueAfterStop(RunState* run) {
    // A pose sample can fall an ulp short of max_time_s (k / rate - delay): CVODE cannot step that far.
    if (run->max_time_s - run->t <= 4.0 * std::numeric_limits<double>::epsilon() * run->max_time_s) return false;
    bool restart = run->restart_pending;
    run->restart_pending = false;
    if (run->ticks) restart = Tick(run);
    if (restart && erk) {
      Check(ERKStepReset(erk_mem, run->t, y), "ERKStepReset");  // keeps the step size and the counters
    } else if (restart) {
      double last_step_s = 0.0;
      if (run->ticks && options.tick_crossing == TickCrossing::kReinitLastStep) {
        Check(CVodeGetLastStep(cvode_mem, &last_step_s), "CVodeGetLastStep");
      }
      AddCounters(run);
      Check(CVodeReInit(cvode_mem, run->t, y), "CVodeReInit");
      if (last_step_s > 0.0) {
        Check(CVodeSetInitStep(cvode_mem, last_step_s), "CVodeSetInitStep");
        initial_step_set = true;
      }
    }
    SetStopTime(NextStop(*run));
    return true;
  }

  // A discrete loop's events at run->t (the rotors there first, for the tick's measurement and the
  // next segment of the exact lag). True when the integrator must restart: a tick moved the held
  // command and tick_crossing re-initialises CVODE, or ERK integrates the rotors, whose derivative
  // jumps (its first stage, the last one of the step before, is then stale). With the exact lag the
  // right-hand side is continuous across a tick and ERK steps on.
  bool Tick(RunState* run) {
    State now;
    const double* yv = N_VGetArrayPointer(y);
    for (std::size_t i = 0; i < kStateSize; ++i) now[i] = yv[i];
    FillRotors(data, run->t, now.data());
    if (!run->ticks->Process(run->t, now.data(), {yv + kStateSize, size - kStateSize}, &data)) return false;
    if (data.exact_lag) BeginRotorSegment(run->t, now.data(), &data);
    if (erk) return !data.exact_lag;
    return options.tick_crossing != TickCrossing::kContinue;
  }

  // The final trace row, the counters, the final state and why the run ended.
  Outcome Finish(RunState* run) {
    const double* yv = N_VGetArrayPointer(y);
    if (run->trace != nullptr) Record(*run, run->t, yv);
    AddCounters(run);
    Outcome outcome;
    outcome.steps = run->steps;
    outcome.rhs_evaluations = run->rhs;
    outcome.time_s = run->t;
    for (std::size_t i = 0; i < kStateSize; ++i) outcome.state[i] = yv[i];
    FillRotors(data, run->t, outcome.state.data());
    if (data.memory.active()) outcome.controller_state = data.memory.Values({yv + kStateSize, size - kStateSize});
    Classify(*run, &outcome);
    return outcome;
  }

  void Classify(const RunState& run, Outcome* outcome) const {
    if (data.non_finite) {
      // First: with the workaround in Integrate, CVODE's own flag may still read success.
      outcome->kind = OutcomeKind::kNonFinite;
      outcome->message = "state or derivative became non-finite";
    } else if (run.flag == CV_ROOT_RETURN) {
      int roots[2] = {0, 0};
      if (erk) Check(ERKStepGetRootInfo(erk_mem, roots), "ERKStepGetRootInfo");
      else Check(CVodeGetRootInfo(cvode_mem, roots), "CVodeGetRootInfo");
      // Wall first: if both fire in the same step, the pad touched the wall at that instant.
      outcome->kind = roots[0] != 0 ? OutcomeKind::kContact : OutcomeKind::kGroundStrike;
      if (outcome->kind == OutcomeKind::kGroundStrike) {
        outcome->message = "z fell below the floor at " + FormatDouble(run.loop.floor_z_m) + " m";
      }
    } else if (run.wall_limit) {
      outcome->kind = OutcomeKind::kWallClockLimit;
      outcome->message = "stopped by the wall-clock limit of " + FormatDouble(options.max_elapsed_seconds) +
                         " s at t = " + FormatDouble(run.t) + " s: not reproducible";
    } else if (run.step_limit) {
      outcome->kind = OutcomeKind::kTooManySteps;
      outcome->message = "reached the step limit of " + std::to_string(options.max_steps) + " steps at t = " +
                         FormatDouble(run.t) + " s";
    } else if (run.flag == CV_SUCCESS || run.flag == CV_TSTOP_RETURN) {
      outcome->kind = OutcomeKind::kTimeout;
      outcome->message = "no contact within " + FormatDouble(run.max_time_s) + " s";
    } else {
      outcome->kind = OutcomeKind::kSolverFailure;
      outcome->message = FlagName(run.flag, erk) + ": " + data.solver_message;
    }
  }

  SolverOptions options;
  sundials::Context context;
  std::size_t size = kStateSize;  // of y, dky and the integrators (Resize)
  N_Vector y = nullptr;
  N_Vector dky = nullptr;
  void* cvode_mem = nullptr;
  void* erk_mem = nullptr;  // ARKODE's ERKStep, created at the first run that uses it
  bool erk = false;         // this run integrates with erk_mem (its loop's Integrator is kErk)
  SUNNonlinearSolver nonlinear_solver = nullptr;
  SUNMatrix matrix = nullptr;
  SUNLinearSolver linear_solver = nullptr;
  RunData data;
  bool initial_step_set = false;  // CVodeSetInitStep is in force (TickCrossing::kReinitLastStep)
  int applied_max_order = 0;      // the order cap CVODE has now (MaxOrder)
  double cvode_rtol = 0.0, erk_rtol = 0.0;  // the relative tolerance each integrator has now (ApplyTolerance)
  std::vector<std::array<double, 3>> pose_samples;  // TickSchedule's ring, kept across runs
};

Simulator::Simulator(const SolverOptions& options) : impl_(std::make_unique<Impl>(options)) {}
Simulator::~Simulator() = default;

Outcome Simulator::Run(const ClosedLoop& loop, const State& initial, double max_time_s,
                       std::vector<TraceRow>* trace, double trace_interval_s) {
  Impl& s = *impl_;
  s.data.Reset(&loop);
  if (trace != nullptr) trace->clear();
  RunState run(loop, max_time_s, trace, trace_interval_s);
  s.Resize(loop.StateLayout().size());
  s.data.size = s.size;
  s.data.memory.Start(loop, initial);  // a law without memory: none, whatever the run before kept
  Outcome outcome;
  if (s.EndsAtStart(run, initial, &outcome)) return outcome;
  s.Start(&run, initial);
  s.Integrate(&run);
  return s.Finish(&run);
}

}  // namespace perch
