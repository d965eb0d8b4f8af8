// Tests for engine/closed_loop.h: the initial rotor speeds against the mixer's closed form, the
// analytic Jacobian against differences of the right-hand side (on states of simulated runs) with
// its sparsity pattern, and the state layout.
#include "engine/closed_loop.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/status_testing.h"

#include "engine/simulator.h"
#include "engine/study/study_reader.h"

namespace perch {
namespace {

std::string PaperCasesPath() { return std::string(PERCH_SOURCE_DIR) + "/configs/paper_cases.yaml"; }

// The paper's cases with GTC and Mod (the TVLQR variants are stiffer after T_est:
// tests/controllers/tvlqr_test.cc).
Study LoadPaperCases() {
  Study study;
  std::string error;
  EXPECT_TRUE(IsOk(LoadStudyFromFile(PaperCasesPath(), &study)));
  std::erase_if(study.controllers, [](const ControllerSpec& c) { return c.type == "tvlqr"; });
  EXPECT_EQ(study.controllers.size(), 2u);
  return study;
}

const Case& FindCase(const Study& study, const std::string& name) {
  for (const Case& c : study.cases) {
    if (c.name == name) return c;
  }
  ADD_FAILURE() << "no case " << name;
  return study.cases.front();
}

TEST(ClosedLoopTest, InitialRotorSpeeds) {
  const VehicleParams v;
  Plan plan;
  Status status;
  ASSERT_TRUE(IsOk(status = Plan::Build(v, PlanOptions{}, &plan)));
  const double hover = std::sqrt(v.mass_kg * v.gravity_mps2 / 4.0 / v.thrust_coefficient_Ns2);
  for (const MixerKind mixer : {MixerKind::kPerRotorClip, MixerKind::kMomentFirst}) {
    for (const double w : InitialRotorSpeeds(mixer, v, plan, InitialRotors::kHover)) EXPECT_NEAR(w, hover, 1e-12);
  }

  // kPlan: the mixer's speeds for thrust m g and moment I thetaddot_d(0) = I 3 pi / T^2, which is
  // within the rotor limits, so F_nose = m g / 4 + M / (4 L) and F_tail = m g / 4 - M / (4 L).
  const double T = plan.duration_s();
  const double moment_Nm = v.inertia_kgm2 * 3.0 * std::numbers::pi / (T * T);
  const double f_nose = v.mass_kg * v.gravity_mps2 / 4.0 + moment_Nm / (4.0 * v.arm_length_m);
  const double f_tail = v.mass_kg * v.gravity_mps2 / 4.0 - moment_Nm / (4.0 * v.arm_length_m);
  ASSERT_LT(f_nose, v.MaxThrustPerRotorN());
  ASSERT_GT(f_tail, 0.0);
  for (const MixerKind mixer : {MixerKind::kPerRotorClip, MixerKind::kMomentFirst}) {
    const RotorSpeeds planned = InitialRotorSpeeds(mixer, v, plan, InitialRotors::kPlan);
    // 1e-10 rad/s on ~20 rad/s: square roots of sums computed in another order.
    EXPECT_NEAR(planned[0], std::sqrt(f_tail / v.thrust_coefficient_Ns2), 1e-10);
    EXPECT_NEAR(planned[1], std::sqrt(f_tail / v.thrust_coefficient_Ns2), 1e-10);
    EXPECT_NEAR(planned[2], std::sqrt(f_nose / v.thrust_coefficient_Ns2), 1e-10);
    EXPECT_NEAR(planned[3], std::sqrt(f_nose / v.thrust_coefficient_Ns2), 1e-10);
  }
}

// The analytic Jacobian against central differences of the closed-loop right-hand side, on states
// along the nominal runs of both controllers, away from the kinks of the motor and mixer limits
// (a state whose rotor commands sit within 1 rad/s of a limit, or whose mixer saturates, is
// skipped) and of the plan's ends (the cubic pitch profile's jerk, which the lag compensation
// feeds forward, jumps at t = 0 and t = T_est: by position, Mod's command has a step in x there).
// Entries outside the declared pattern must be exactly zero.
TEST(ClosedLoopTest, AnalyticJacobianMatchesDifferencesOfTheRightHandSide) {
  const Study study = LoadPaperCases();
  Simulator simulator(study.simulation.solver);
  int checked = 0;
  // Still air, and with drag in a steady wind and a gust (the drag's diagonal entries in U and W).
  Perturbation windy = FindCase(study, "Case1").perturbation;
  windy[static_cast<std::size_t>(PerturbationTarget::kDrag)] = 0.05;
  windy[static_cast<std::size_t>(PerturbationTarget::kWindU)] = 0.7;
  windy[static_cast<std::size_t>(PerturbationTarget::kWindW)] = -0.3;
  windy[static_cast<std::size_t>(PerturbationTarget::kGustU)] = 1.0;
  windy[static_cast<std::size_t>(PerturbationTarget::kGustStart)] = 0.1;
  windy[static_cast<std::size_t>(PerturbationTarget::kGustDuration)] = 0.2;
  for (std::size_t run = 0; run < 2 * study.controllers.size(); ++run) {
    const std::size_t controller = run % study.controllers.size();
    const Perturbation p = run < study.controllers.size() ? FindCase(study, "Case1").perturbation : windy;
    const ClosedLoop loop = MakeClosedLoop(study, controller, p);
    std::vector<TraceRow> trace;
    simulator.Run(loop, MakeInitialState(study, controller, p), study.simulation.max_time_s, &trace, 0.02);
    for (const TraceRow& row : trace) {
      bool near_kink = false;
      for (double omega : row.rotor_command_radps) {
        near_kink |= omega < loop.plant.MinRotorSpeed() + 1.0 || omega > loop.plant.MaxRotorSpeed() - 1.0;
      }
      const double half_span = 0.5 * (loop.nominal.MaxThrustPerRotorN() - loop.nominal.MinThrustPerRotorN());
      near_kink |= std::abs(row.control.command.moment_Nm / (4.0 * loop.nominal.arm_length_m)) > 0.99 * half_span;
      near_kink |= row.control.reference.time_s < 0.01 || row.control.reference.time_s > study.plan.duration_s() - 0.01;
      if (near_kink) continue;
      StateMatrix analytic;
      ClosedLoopJacobian(loop, row.time_s, row.state, &analytic);
      for (std::size_t col = 0; col < kStateSize; ++col) {
        const double h = 1e-5 * std::max(1.0, std::abs(row.state[col]));
        State plus = row.state, minus = row.state, d_plus, d_minus;
        plus[col] += h;
        minus[col] -= h;
        ClosedLoopDerivative(loop, row.time_s, plus, &d_plus);
        ClosedLoopDerivative(loop, row.time_s, minus, &d_minus);
        for (std::size_t r = 0; r < kStateSize; ++r) {
          const double numeric = (d_plus[r] - d_minus[r]) / (plus[col] - minus[col]);
          if (!ClosedLoopJacobianPattern(r, col)) {
            EXPECT_EQ(analytic[r][col], 0.0) << r << "," << col;
            EXPECT_EQ(numeric, 0.0) << "pattern misses " << r << "," << col;
            continue;
          }
          // Central differences of step 1e-5 on entries up to ~1e4 (rotor rows): relative 1e-5.
          EXPECT_NEAR(analytic[r][col], numeric, 1e-6 + 1e-5 * std::abs(numeric))
              << study.controllers[controller].name << " t = " << row.time_s << " entry " << r << "," << col;
        }
      }
      ++checked;
    }
  }
  EXPECT_GE(checked, 20);
}

// The pattern's count is what the KLU matrix is allocated with (engine/simulator.cc): 51 of 100,
// the diagonal included.
TEST(ClosedLoopTest, JacobianPatternHas51EntriesAndTheDiagonal) {
  int count = 0;
  for (std::size_t row = 0; row < kStateSize; ++row) {
    EXPECT_TRUE(ClosedLoopJacobianPattern(row, row)) << row;
    for (std::size_t col = 0; col < kStateSize; ++col) count += ClosedLoopJacobianPattern(row, col) ? 1 : 0;
  }
  EXPECT_EQ(count, 51);
}

// No controller declares states yet: the loop's state is the plant's, and the controller's part
// would start right after it.
TEST(ClosedLoopTest, StateLayoutIsThePlantsThenTheControllers) {
  const ClosedLoop loop;
  const ClosedLoopStateLayout layout = loop.StateLayout();
  EXPECT_EQ(layout.plant_offset(), 0u);
  EXPECT_EQ(layout.plant_size, kStateSize);
  EXPECT_EQ(layout.controller_offset(), kStateSize);
  EXPECT_EQ(layout.controller_size, 0u);
  EXPECT_EQ(layout.size(), kStateSize);
}

}  // namespace
}  // namespace perch
