// The simulation options' checks, each naming the key, its value and the violated constraint.
#include "engine/simulation_options.h"

#include <cmath>

#include "engine/core/format.h"

namespace perch {

Status SolverOptions::IsValid() const {
  if (!(relative_tolerance > 0.0 && relative_tolerance < 1.0)) {
    return Status::BadInput(
        ViolatedConstraint("solver.relative_tolerance", relative_tolerance, "0 < relative_tolerance < 1"));
  }
  if (!(absolute_tolerance > 0.0 && std::isfinite(absolute_tolerance))) {
    return Status::BadInput(
        ViolatedConstraint("solver.absolute_tolerance", absolute_tolerance, "absolute_tolerance > 0"));
  }
  if (max_steps < 1 || max_steps > 100000000) {
    return Status::BadInput(
        ViolatedConstraint("solver.max_steps", static_cast<double>(max_steps), "1 <= max_steps <= 1e8"));
  }
  const int order_cap = method == IntegrationMethod::kAdams ? 12 : 5;
  if (max_order < 0 || max_order > order_cap) {
    return Status::BadInput(ViolatedConstraint(
        "solver.max_order", max_order,
        "0 <= max_order <= " + std::to_string(order_cap) + " for " + ToString(method) + " (0: CVODE's default)"));
  }
  if (erk_order < 3 || erk_order > 5) {
    return Status::BadInput(ViolatedConstraint("solver.erk_order", erk_order, "3 <= erk_order <= 5"));
  }
  if (discrete_max_order < 0 || discrete_max_order > order_cap) {
    return Status::BadInput(ViolatedConstraint(
        "solver.discrete_max_order", discrete_max_order,
        "0 <= discrete_max_order <= " + std::to_string(order_cap) + " for " + ToString(method) + " (0: max_order's)"));
  }
  if (!(nonlinear_convergence_coefficient >= 0.0 && nonlinear_convergence_coefficient < 1.0)) {
    return Status::BadInput(ViolatedConstraint("solver.nonlinear_convergence_coefficient",
                                               nonlinear_convergence_coefficient,
                                               "0 <= nonlinear_convergence_coefficient < 1 (0: CVODE's default 0.1)"));
  }
  if (method == IntegrationMethod::kBdf && linear_solver == LinearSolverKind::kKlu &&
      jacobian != JacobianSource::kAnalytic) {
    return Status::BadInput(
        "solver.jacobian = " + ToString(jacobian) +
        ". Violated constraint: jacobian = analytic with linear_solver = klu (CVODE has no difference "
        "quotients for sparse matrices)");
  }
  return Status::Ok();
}

Status SimulationOptions::IsValid() const {
  if (Status solver_status = solver.IsValid(); !solver_status.ok()) return solver_status;
  if (!(max_time_s > 0.0 && max_time_s <= 1000.0)) {
    return Status::BadInput(ViolatedConstraint("simulation.max_time_s", max_time_s, "0 < max_time_s <= 1000"));
  }
  if (!std::isfinite(floor_z_m)) {
    return Status::BadInput(ViolatedConstraint("simulation.floor_z_m", floor_z_m, "finite"));
  }
  // A trace holds max_time_s / trace_interval_s rows: bounded, so that `perch simulate` cannot be
  // asked for more memory than a machine has (1e-300 s asked for 1e303 rows).
  if (!(trace_interval_s > 0.0 && trace_interval_s <= max_time_s && max_time_s / trace_interval_s <= kMaxTraceRows)) {
    return Status::BadInput(
        ViolatedConstraint("simulation.trace_interval_s", trace_interval_s, kTraceIntervalConstraint));
  }
  return Status::Ok();
}

}  // namespace perch
