// Tests for engine/simulation_options.h: each rejected solver and simulation option with its
// message and kind, and the option enums' names.
#include "engine/simulation_options.h"

#include <limits>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace perch {
namespace {

using ::testing::HasSubstr;

TEST(SimulationOptionsTest, RejectsBadSolverOptions) {
  struct BadCase { SolverOptions options; const char* message; };
  SolverOptions rtol, atol, steps, order, discrete_order;
  rtol.relative_tolerance = 0.0;
  atol.absolute_tolerance = -1e-8;
  steps.max_steps = 0;
  order.method = IntegrationMethod::kBdf;
  order.max_order = 6;
  discrete_order.discrete_max_order = 13;
  const BadCase cases[] = {
      {rtol, "solver.relative_tolerance = 0. Violated constraint: 0 < relative_tolerance < 1"},
      {atol, "solver.absolute_tolerance = -1e-08. Violated constraint: absolute_tolerance > 0"},
      {steps, "solver.max_steps = 0. Violated constraint: 1 <= max_steps <= 1e8"},
      {order, "solver.max_order = 6. Violated constraint: 0 <= max_order <= 5 for bdf"},
      {discrete_order, "solver.discrete_max_order = 13. Violated constraint: 0 <= discrete_max_order <= 12 for adams"},
  };
  for (const BadCase& c : cases) {
    const Status status = c.options.IsValid();
    EXPECT_EQ(status.code, StatusCode::kBadInput);
    EXPECT_THAT(status.message, HasSubstr(c.message));
  }
  SolverOptions adams_order;
  adams_order.max_order = 12;
  const Status status = adams_order.IsValid();
  EXPECT_TRUE(status.ok()) << status.message;
}

TEST(SimulationOptionsTest, RejectsBadSimulationOptions) {
  struct BadCase { SimulationOptions options; const char* message; };
  SimulationOptions time, floor, trace, tiny_trace;
  tiny_trace.trace_interval_s = 1e-300;  // issue 14: 1e303 trace rows, allocated until bad_alloc
  time.max_time_s = 0.0;
  floor.floor_z_m = std::numeric_limits<double>::quiet_NaN();
  trace.trace_interval_s = 2.0;
  const BadCase cases[] = {
      {time, "simulation.max_time_s = 0. Violated constraint: 0 < max_time_s <= 1000"},
      {floor, "simulation.floor_z_m = nan. Violated constraint: finite"},
      {trace, "simulation.trace_interval_s = 2. Violated constraint: max_time_s / 1e6 <= trace_interval_s <= max_time_s"},
      {tiny_trace, "simulation.trace_interval_s = 1e-300. Violated constraint: max_time_s / 1e6 <= trace_interval_s"},
  };
  for (const BadCase& c : cases) {
    const Status status = c.options.IsValid();
    EXPECT_EQ(status.code, StatusCode::kBadInput);
    EXPECT_THAT(status.message, HasSubstr(c.message));
  }
}

TEST(SimulationOptionsTest, KluNeedsTheAnalyticJacobian) {
  SolverOptions options;
  options.method = IntegrationMethod::kBdf;
  options.linear_solver = LinearSolverKind::kKlu;
  options.jacobian = JacobianSource::kDifferenceQuotient;
  const Status klu = options.IsValid();
  EXPECT_EQ(klu.code, StatusCode::kBadInput);
  EXPECT_THAT(klu.message, HasSubstr("solver.jacobian = difference_quotient. Violated constraint: jacobian = analytic"));
  SolverOptions coefficient;
  coefficient.nonlinear_convergence_coefficient = 1.0;
  const Status coefficient_status = coefficient.IsValid();
  EXPECT_EQ(coefficient_status.code, StatusCode::kBadInput);
  EXPECT_THAT(coefficient_status.message, HasSubstr("solver.nonlinear_convergence_coefficient = 1. Violated constraint"));
}

TEST(SimulationOptionsTest, EnumsRoundTripThroughText) {
  for (const IntegrationMethod m : {IntegrationMethod::kAdams, IntegrationMethod::kBdf}) {
    IntegrationMethod parsed = IntegrationMethod::kAdams;
    ASSERT_TRUE(FromString(ToString(m), &parsed));
    EXPECT_EQ(parsed, m);
  }
  for (const InitialRotors r : {InitialRotors::kHover, InitialRotors::kPlan}) {
    InitialRotors parsed = InitialRotors::kHover;
    ASSERT_TRUE(FromString(ToString(r), &parsed));
    EXPECT_EQ(parsed, r);
  }
  for (const LinearSolverKind k : {LinearSolverKind::kDense, LinearSolverKind::kKlu}) {
    LinearSolverKind parsed = LinearSolverKind::kDense;
    ASSERT_TRUE(FromString(ToString(k), &parsed));
    EXPECT_EQ(parsed, k);
  }
  for (const JacobianSource j : {JacobianSource::kAnalytic, JacobianSource::kDifferenceQuotient}) {
    JacobianSource parsed = JacobianSource::kAnalytic;
    ASSERT_TRUE(FromString(ToString(j), &parsed));
    EXPECT_EQ(parsed, j);
  }
}

}  // namespace
}  // namespace perch
