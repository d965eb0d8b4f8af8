// Tests for engine/core/wind.h and the drag term it acts through (engine/core/model.h): the 1-cosine gust
// against its closed form, the drag derivative against -D (v - v_air) / m, and a coasting run in a
// steady wind against the exponential approach to the wind speed.
#include "engine/core/wind.h"

#include <cmath>
#include <numbers>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/status_testing.h"

#include "controllers/controller.h"
#include "engine/core/model.h"
#include "engine/core/perturbation.h"
#include "engine/simulator.h"
#include "tests/engine/tight_solver.h"

namespace perch {
namespace {

using ::testing::HasSubstr;

Wind Gust(double peak_u, double peak_w, double start, double duration) {
  Wind w;
  w.gust_peak = {peak_u, peak_w};
  w.gust_start_s = start;
  w.gust_duration_s = duration;
  return w;
}

TEST(WindTest, OneCosineGustFollowsItsClosedForm) {
  Wind w = Gust(2.0, -1.0, 0.1, 0.2);
  w.steady = {0.5, 0.25};
  EXPECT_EQ(w.At(0.0).u_mps, 0.5);  // before: steady only
  EXPECT_EQ(w.At(0.1).u_mps, 0.5);  // the start itself: shape 0
  EXPECT_NEAR(w.At(0.2).u_mps, 0.5 + 2.0, 1e-15);   // the middle: the peak
  EXPECT_NEAR(w.At(0.2).w_mps, 0.25 - 1.0, 1e-15);
  EXPECT_NEAR(w.At(0.15).u_mps, 0.5 + 1.0, 1e-15);  // a quarter: (1 - cos(pi/2)) / 2 = 1/2
  const double t = 0.137;
  EXPECT_NEAR(w.At(t).u_mps, 0.5 + 1.0 * (1.0 - std::cos(2.0 * std::numbers::pi * (t - 0.1) / 0.2)), 1e-15);
  EXPECT_EQ(w.At(0.3).u_mps, 0.5);  // the end and after
  EXPECT_EQ(w.At(0.5).w_mps, 0.25);
}

TEST(WindTest, GustIsContinuousWithAContinuousSlopeAtBothEnds) {
  const Wind w = Gust(1.0, 0.0, 0.1, 0.2);
  const double h = 1e-6;
  for (double edge : {0.1, 0.3}) {
    // Value and slope are O(h^2) and O(h) next to the edges: no jump for the integrator.
    EXPECT_LT(std::abs(w.At(edge + h).u_mps - w.At(edge - h).u_mps), 1e-9) << edge;
    EXPECT_LT(std::abs((w.At(edge + h).u_mps - w.At(edge).u_mps) / h), 1e-3) << edge;  // peak slope: 15.7 per s
  }
}

TEST(WindTest, CalmAndValidity) {
  EXPECT_TRUE(Wind{}.IsCalm());
  EXPECT_TRUE(Gust(1.0, 0.0, 0.1, 0.0).IsCalm());  // no duration, no gust
  EXPECT_FALSE(Gust(1.0, 0.0, 0.1, 0.2).IsCalm());
  Status status;
  EXPECT_TRUE(IsOk(status = Gust(1.0, 0.0, -0.1, 0.2).IsValid()));  // a gust already under way at t = 0
  EXPECT_FALSE(IsOk(status = Gust(1.0, 0.0, 0.1, -0.2).IsValid()));
  EXPECT_THAT(status.message, HasSubstr("gust_duration_s = -0.2. Violated constraint: gust_duration_s >= 0"));
  Wind nan;
  nan.steady.u_mps = std::nan("");
  EXPECT_FALSE(IsOk(status = nan.IsValid()));
  EXPECT_THAT(status.message, HasSubstr("wind_u_mps = nan"));
}

TEST(WindTest, PerturbationTargetsBuildTheWind) {
  Perturbation p{};
  p[static_cast<std::size_t>(PerturbationTarget::kWindU)] = 1.5;
  p[static_cast<std::size_t>(PerturbationTarget::kWindW)] = -0.5;
  p[static_cast<std::size_t>(PerturbationTarget::kGustU)] = 2.0;
  p[static_cast<std::size_t>(PerturbationTarget::kGustW)] = 3.0;
  p[static_cast<std::size_t>(PerturbationTarget::kGustStart)] = 0.05;
  p[static_cast<std::size_t>(PerturbationTarget::kGustDuration)] = 0.1;
  p[static_cast<std::size_t>(PerturbationTarget::kDrag)] = 0.07;
  const Wind w = PerturbedWind(p);
  EXPECT_EQ(w.steady.u_mps, 1.5);
  EXPECT_EQ(w.steady.w_mps, -0.5);
  EXPECT_EQ(w.gust_peak.u_mps, 2.0);
  EXPECT_EQ(w.gust_peak.w_mps, 3.0);
  EXPECT_EQ(w.gust_start_s, 0.05);
  EXPECT_EQ(w.gust_duration_s, 0.1);
  EXPECT_EQ(PerturbedPlant(VehicleParams{}, p).drag_coefficient_Nspm, 0.07);
  EXPECT_TRUE(PerturbedWind(Perturbation{}).IsCalm());
}

TEST(WindTest, DragOpposesTheAirRelativeVelocity) {
  VehicleParams plant;
  plant.drag_coefficient_Nspm = 0.1;
  State s{};
  s[kU] = 2.0;
  s[kW] = -0.5;
  const double hover = plant.HoverRotorSpeed();
  for (std::size_t i = 0; i < 4; ++i) s[kRotor1 + i] = hover;
  const RotorSpeeds command = {hover, hover, hover, hover};
  State calm, windy;
  StateDerivative(plant, s, command, &calm);
  StateDerivative(plant, s, command, &windy, AirVelocity{3.0, 1.0});
  // Level attitude at hover thrust: thrust cancels gravity, drag is all that is left.
  EXPECT_NEAR(calm[kU], -0.1 * 2.0 / plant.mass_kg, 1e-12);
  EXPECT_NEAR(calm[kW], -0.1 * -0.5 / plant.mass_kg, 1e-12);
  EXPECT_NEAR(windy[kU], -0.1 * (2.0 - 3.0) / plant.mass_kg, 1e-12);
  EXPECT_NEAR(windy[kW], -0.1 * (-0.5 - 1.0) / plant.mass_kg, 1e-12);
  // Without drag the wind has no effect, bit for bit.
  VehicleParams no_drag;
  State a, b;
  StateDerivative(no_drag, s, command, &a);
  StateDerivative(no_drag, s, command, &b, AirVelocity{3.0, 1.0});
  EXPECT_EQ(a, b);
}

// Hover thrust at level attitude, zero moment: a coasting vehicle whose horizontal speed relaxes to
// the wind speed as U(t) = U_w + (U0 - U_w) exp(-D t / m), with x the integral of that.
class HoverCommand : public Controller {
 public:
  explicit HoverCommand(double thrust_N) : thrust_N_(thrust_N) {}
  ControlOutput Compute(double, const State&, const Plan&) const override {
    ControlOutput out;
    out.command.thrust_N = thrust_N_;
    return out;
  }

 private:
  double thrust_N_;
};

TEST(WindTest, CoastingInASteadyWindMatchesTheExponentialClosedForm) {
  VehicleParams vehicle;
  Plan plan;
  Status status;
  ASSERT_TRUE(IsOk(status = Plan::Build(vehicle, PlanOptions{}, &plan)));
  const HoverCommand hover(vehicle.mass_kg * vehicle.gravity_mps2);
  ClosedLoop loop;
  loop.plan = &plan;
  loop.controller = &hover;
  loop.nominal = vehicle;
  loop.plant = vehicle;
  loop.plant.drag_coefficient_Nspm = 0.094;
  loop.wind.steady = {1.5, 0.0};
  loop.wall_x_m = 100.0;
  loop.floor_z_m = -100.0;
  State initial{};
  initial[kU] = -0.5;
  for (std::size_t i = 0; i < 4; ++i) initial[kRotor1 + i] = vehicle.HoverRotorSpeed();
  Simulator simulator(TightSolver());
  const double t_end = 2.0;
  const Outcome o = simulator.Run(loop, initial, t_end);
  ASSERT_EQ(o.kind, OutcomeKind::kTimeout) << o.message;
  const double rate = loop.plant.drag_coefficient_Nspm / vehicle.mass_kg;  // 1/s
  const double decay = std::exp(-rate * t_end);
  EXPECT_NEAR(o.state[kU], 1.5 + (-0.5 - 1.5) * decay, 1e-8);
  EXPECT_NEAR(o.state[kX], 1.5 * t_end + (-0.5 - 1.5) * (1.0 - decay) / rate, 1e-8);
  EXPECT_NEAR(o.state[kW], 0.0, 1e-10);
}

}  // namespace
}  // namespace perch
