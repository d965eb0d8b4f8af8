// Tests for engine/core/model.h against closed forms: hover equilibrium, free fall, the thrust
// direction at theta = pi/2, the pitch moment and its sign, command clipping, and the first-order
// motor lag integrated through a full Simulator run.
#include "engine/core/model.h"
#include "tests/engine/core/paper_vehicle.h"

#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "tests/status_testing.h"

#include "controllers/controller.h"
#include "engine/core/plan.h"
#include "engine/simulator.h"
#include "engine/core/vehicle.h"

namespace perch {
namespace {

constexpr double kHalfPi = std::numbers::pi / 2.0;


State StateWithRotors(double pitch_rad, const RotorSpeeds& rotors_radps) {
  State s{};
  s[kPitch] = pitch_rad;
  for (std::size_t i = 0; i < 4; ++i) s[kRotor1 + i] = rotors_radps[i];
  return s;
}

TEST(ModelTest, HoverIsAnEquilibrium) {
  const VehicleParams v = PaperVehicle();
  // Independent hover speed: 4 C_F omega^2 = m g.
  const double hover = std::sqrt(v.mass_kg * v.gravity_mps2 / (4.0 * v.thrust_coefficient_Ns2));
  State s = StateWithRotors(0.0, {hover, hover, hover, hover});
  s[kX] = -0.7;
  s[kZ] = 1.3;
  State d;
  StateDerivative(v, s, {hover, hover, hover, hover}, &d);
  // 1e-12: the only error is the rounding of omega^2 and of the sum (a few ulps of g ~ 1e-15).
  for (std::size_t i = 0; i < kStateSize; ++i) EXPECT_NEAR(d[i], 0.0, 1e-12) << "component " << i;
}

TEST(ModelTest, FreeFallWithMotorsOffIsExactlyMinusG) {
  const VehicleParams v = PaperVehicle();
  for (const double pitch : {0.0, 0.3, -1.0, kHalfPi}) {
    State s = StateWithRotors(pitch, {0.0, 0.0, 0.0, 0.0});
    s[kU] = 1.5;
    s[kW] = -0.25;
    s[kQ] = 0.4;
    State d;
    StateDerivative(v, s, {0.0, 0.0, 0.0, 0.0}, &d);
    // Zero thrust: exact, no tolerance.
    EXPECT_EQ(d[kU], 0.0) << "pitch " << pitch;
    EXPECT_EQ(d[kW], -v.gravity_mps2) << "pitch " << pitch;
    EXPECT_EQ(d[kQ], 0.0);
    EXPECT_EQ(d[kX], 1.5);
    EXPECT_EQ(d[kZ], -0.25);
    EXPECT_EQ(d[kPitch], 0.4);
    for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(d[kRotor1 + i], 0.0);
  }
}

TEST(ModelTest, ThrustPointsAwayFromTheWallAtPitchHalfPi) {
  const VehicleParams v = PaperVehicle();
  const RotorSpeeds rotors = {21.0, 21.0, 21.0, 21.0};
  const double total_thrust_N = 4.0 * v.thrust_coefficient_Ns2 * 21.0 * 21.0;
  State d;
  StateDerivative(v, StateWithRotors(kHalfPi, rotors), rotors, &d);
  // b3 = (-sin, cos) = (-1, 0): all thrust along -x. 1e-14: rounding of F / m; cos(double(pi/2))
  // = 6e-17 leaves a vertical thrust component of 6e-17 F / m ~ 1e-15 m/s^2.
  EXPECT_NEAR(d[kU], -total_thrust_N / v.mass_kg, 1e-14);
  EXPECT_LT(d[kU], 0.0);
  EXPECT_NEAR(d[kW], -v.gravity_mps2, 1e-14);
}

TEST(ModelTest, ThrustAtSmallPitchTiltsBackwards) {
  // Nose-up pitch tilts b3 away from the wall: thrust decelerates the approach (dU < 0).
  const VehicleParams v = PaperVehicle();
  const RotorSpeeds rotors = {20.0, 20.0, 20.0, 20.0};
  const double pitch = 0.2;
  const double total_thrust_N = 4.0 * v.thrust_coefficient_Ns2 * 400.0;
  State d;
  StateDerivative(v, StateWithRotors(pitch, rotors), rotors, &d);
  // 1e-14 m/s^2: a few ulps of the ~10 m/s^2 terms.
  EXPECT_NEAR(d[kU], -total_thrust_N * std::sin(pitch) / v.mass_kg, 1e-14);
  EXPECT_NEAR(d[kW], total_thrust_N * std::cos(pitch) / v.mass_kg - v.gravity_mps2, 1e-14);
}

TEST(ModelTest, NoseRotorsFasterGiveNoseUpPitchAcceleration) {
  const VehicleParams v = PaperVehicle();
  const RotorSpeeds rotors = {15.0, 16.0, 22.0, 23.0};  // 1, 2 tail; 3, 4 nose
  const double cf = v.thrust_coefficient_Ns2;
  const double f1 = cf * 225.0, f2 = cf * 256.0, f3 = cf * 484.0, f4 = cf * 529.0;
  State d;
  StateDerivative(v, StateWithRotors(0.0, rotors), rotors, &d);
  const double expected = (f3 + f4 - f1 - f2) * v.arm_length_m / v.inertia_kgm2;
  // 1e-12 rad/s^2 on ~24 rad/s^2: rounding only.
  EXPECT_NEAR(d[kQ], expected, 1e-12);
  EXPECT_GT(d[kQ], 0.0);  // positive = nose-up (model.h)
  // A pure moment at theta = 0 does not accelerate horizontally.
  EXPECT_EQ(d[kU], 0.0);
  EXPECT_NEAR(d[kW], (f1 + f2 + f3 + f4) / v.mass_kg - v.gravity_mps2, 1e-14);

  // Mirror image: tail rotors faster pitch the nose down by the same amount.
  const RotorSpeeds mirrored = {rotors[3], rotors[2], rotors[1], rotors[0]};
  StateDerivative(v, StateWithRotors(0.0, mirrored), mirrored, &d);
  EXPECT_NEAR(d[kQ], -expected, 1e-12);
}

TEST(ModelTest, RotorSpeedsFollowTheCommandWithGainKm) {
  const VehicleParams v = PaperVehicle();
  const RotorSpeeds rotors = {10.0, 12.0, 14.0, 16.0};
  const RotorSpeeds command = {20.0, 11.0, 14.0, 25.0};
  State d;
  StateDerivative(v, StateWithRotors(0.1, rotors), command, &d);
  for (std::size_t i = 0; i < 4; ++i) {
    // Exact: one subtraction and one product of exactly representable values.
    EXPECT_EQ(d[kRotor1 + i], v.motor_gain_per_s * (command[i] - rotors[i])) << "rotor " << i + 1;
  }
}

TEST(ModelTest, CommandIsClippedToTheMotorLimits) {
  VehicleParams v = PaperVehicle();
  v.min_thrust_ratio = 0.2;
  const double hover_N = v.mass_kg * v.gravity_mps2 / 4.0;
  const double omega_max = std::sqrt(1.8 * hover_N / v.thrust_coefficient_Ns2);
  const double omega_min = std::sqrt(0.2 * hover_N / v.thrust_coefficient_Ns2);
  const RotorSpeeds command = {-5.0, 0.5 * omega_min + 0.1, 20.0, 1000.0};
  const RotorSpeeds clipped = ClipRotorCommand(v, command);
  // 1e-12 rad/s: the limits are square roots of the same products, computed in another order.
  EXPECT_NEAR(clipped[0], omega_min, 1e-12);
  EXPECT_NEAR(clipped[1], omega_min, 1e-12);
  EXPECT_EQ(clipped[2], 20.0);  // within the limits: untouched
  EXPECT_NEAR(clipped[3], omega_max, 1e-12);

  // The derivative uses the clipped command (1e-10 1/s^2: k_m = 20 times the 1e-12 above, with margin).
  const RotorSpeeds rotors = {18.0, 18.0, 18.0, 18.0};
  State d;
  StateDerivative(v, StateWithRotors(0.0, rotors), command, &d);
  EXPECT_NEAR(d[kRotor1], v.motor_gain_per_s * (omega_min - 18.0), 1e-10);
  EXPECT_NEAR(d[kRotor4], v.motor_gain_per_s * (omega_max - 18.0), 1e-10);
  EXPECT_EQ(d[kRotor3], v.motor_gain_per_s * (20.0 - 18.0));
}

TEST(ModelTest, RotorThrustsAreCfOmegaSquared) {
  const VehicleParams v = PaperVehicle();
  const std::array<double, 4> f = RotorThrusts(v, StateWithRotors(0.0, {1.0, 2.0, 3.0, 30.0}));
  EXPECT_DOUBLE_EQ(f[0], 0.0015);
  EXPECT_DOUBLE_EQ(f[1], 0.0060);
  EXPECT_DOUBLE_EQ(f[2], 0.0135);
  EXPECT_DOUBLE_EQ(f[3], 1.35);
}

// Commands a fixed total thrust with zero moment: the mixer turns it into the same speed command
// omega_cmd = sqrt(T / (4 C_F)) on all four rotors, constant in time.
class ConstantThrustController : public Controller {
 public:
  explicit ConstantThrustController(double thrust_N) : thrust_N_(thrust_N) {}
  ControlOutput Compute(double, const State&, const Plan&) const override {
    ControlOutput out;
    out.command = {thrust_N_, 0.0};
    return out;
  }

 private:
  double thrust_N_;
};

TEST(ModelTest, MotorLagStepResponseMatchesTheExponential) {
  const VehicleParams v = PaperVehicle();
  Plan plan;  // the controller ignores it, but the closed loop needs one
  Status status;
  ASSERT_TRUE(IsOk(status = Plan::Build(v, PlanOptions{}, &plan)));

  const double command_radps = 24.0;  // below omega_max = 26.3 rad/s: no clipping
  const ConstantThrustController controller(4.0 * v.thrust_coefficient_Ns2 * command_radps * command_radps);
  ClosedLoop loop;
  loop.plan = &plan;
  loop.controller = &controller;
  loop.nominal = v;
  loop.plant = v;
  loop.wall_x_m = 100.0;  // never reached: the vehicle only climbs
  loop.floor_z_m = -100.0;

  const double omega0 = 10.0;
  State initial{};
  for (std::size_t i = 0; i < 4; ++i) initial[kRotor1 + i] = omega0;

  // Solver tolerances far below the 1e-6 checked here, so that the test checks the model's lag
  // equation and not CVODE's default accuracy.
  SolverOptions solver;
  solver.relative_tolerance = 1e-11;
  solver.absolute_tolerance = 1e-12;
  solver.max_steps = 100000;
  Simulator simulator(solver);
  std::vector<TraceRow> trace;
  const Outcome outcome = simulator.Run(loop, initial, 0.3, &trace, 0.01);
  EXPECT_EQ(outcome.kind, OutcomeKind::kTimeout) << outcome.message;
  ASSERT_GE(trace.size(), 31u);
  for (const TraceRow& row : trace) {
    const double expected = command_radps + (omega0 - command_radps) * std::exp(-v.motor_gain_per_s * row.time_s);
    for (std::size_t i = 0; i < 4; ++i) {
      // 1e-6 relative: the brief's bound; the solver's error at these tolerances is ~1e-10.
      EXPECT_NEAR(row.state[kRotor1 + i], expected, 1e-6 * expected) << "t = " << row.time_s << ", rotor " << i + 1;
    }
  }
  // After 0.3 s = 6 time constants the rotors are within exp(-6) of the command.
  EXPECT_NEAR(trace.back().time_s, 0.3, 1e-12);
}

}  // namespace
}  // namespace perch
