// Contact sensitivities from CVODES forward sensitivity analysis against central finite
// differences of full closed-loop runs at tight tolerance (an independent route: no sensitivity
// equations, the event located afresh in every run); and the contact quantities that name the
// Jacobian's rows (engine/contact_quantities.h).
#include "engine/sensitivity.h"

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "tests/status_testing.h"

#include "engine/run.h"
#include "engine/simulator.h"
#include "engine/study/study_reader.h"

namespace perch {
namespace {

Study LoadOrDie(const std::string& yaml) {
  Study study;
  EXPECT_TRUE(IsOk(LoadStudyFromText(yaml, "sens.yaml", &study)));
  return study;
}

double StepFor(PerturbationTarget t) {
  switch (t) {
    case PerturbationTarget::kMass: return 1e-5;
    case PerturbationTarget::kInertia: return 1e-7;
    case PerturbationTarget::kMotorGain: return 1e-3;
    case PerturbationTarget::kThrustCoefficient: return 1e-7;
    case PerturbationTarget::kPitch0: return 1e-5;
    default: return 1e-5;
  }
}

class SensitivityTest : public ::testing::TestWithParam<const char*> {};

TEST_P(SensitivityTest, AgreesWithCentralFiniteDifferencesOfFullRuns) {
  // Away from rotor saturation the right-hand side is smooth; a small-amplitude plan (slower S)
  // keeps the rotor commands inside their limits, which the result must confirm. (At 4.5 m/s Mod's
  // thrust-direction command saturates a rotor in the last instant before contact, where f_des is
  // nearly horizontal.) This plan starts at z = -1.07 m: the floor goes below it (the default -1 m
  // would refuse the study, issue 14).
  const Study study = LoadOrDie(std::string(R"(
plan: {time_scale: 3.0, initial_speed_mps: 6.0}
simulation: {floor_z_m: -2, solver: {relative_tolerance: 1e-11, absolute_tolerance: 1e-13, max_steps: 200000}}
controllers: [{name: C, type: )") + GetParam() + "}]\n");
  ContactSensitivity sens;
  Status status;
  ASSERT_TRUE(IsOk(status = ComputeContactSensitivity(study, 0, DefaultSensitivityParameters(), &sens)));
  EXPECT_FALSE(sens.rotor_saturation) << "the test case must avoid the clip kinks";
  Simulator simulator(study.simulation.solver);
  for (std::size_t j = 0; j < sens.parameters.size(); ++j) {
    const PerturbationTarget target = sens.parameters[j];
    const double h = StepFor(target);
    Perturbation plus{}, minus{};
    plus[static_cast<std::size_t>(target)] = h;
    minus[static_cast<std::size_t>(target)] = -h;
    const RunResult rp = RunOne(study, 0, plus, 0, &simulator);
    const RunResult rm = RunOne(study, 0, minus, 0, &simulator);
    ASSERT_EQ(rp.outcome.kind, OutcomeKind::kContact);
    ASSERT_EQ(rm.outcome.kind, OutcomeKind::kContact);
    const auto qp = ContactQuantities(rp.outcome), qm = ContactQuantities(rm.outcome);
    double scale = 0.0;
    for (std::size_t i = 0; i < kContactQuantityCount; ++i) scale = std::max(scale, std::abs(sens.columns[j][i]));
    for (std::size_t i = 0; i < kContactQuantityCount; ++i) {
      const double fd = (qp[i] - qm[i]) / (2 * h);
      // Central differences at h with runs at rtol 1e-11: truncation O(h^2) and noise 1e-11 / h.
      // 1e-3 of the column's largest entry covers both with margin.
      EXPECT_NEAR(sens.columns[j][i], fd, 1e-3 * scale + 1e-6)
          << GetParam() << " d" << ToString(ContactQuantity(i)) << "/d" << ToString(target);
    }
  }
}

// TVLQR's gains are interpolated linearly between table nodes, a kink in the right-hand side at
// every node; a fine table keeps those kinks below the test's tolerance.
INSTANTIATE_TEST_SUITE_P(Controllers, SensitivityTest,
                         ::testing::Values("gtc", "mod", "gtc, pitch_command: planned",
                                           "mod, pitch_command: planned, mixer: moment_first",
                                           "tvlqr, gain_intervals: 4000",
                                           // A law with memory: the observer's states ride in the sensitivities.
                                           "gtc, disturbance_observer_radps: 10",
                                           "mod, disturbance_observer_radps: 25"));

TEST(SensitivityStandaloneTest, InitialSpeedRaisesTheContactSpeedUnderTimeIndexedGtc) {
  // The paper's Case1 effect, as a derivative: more initial speed, faster and earlier contact.
  const Study study = LoadOrDie("controllers: [{name: GTC, type: gtc}]");
  ContactSensitivity sens;
  Status status;
  ASSERT_TRUE(IsOk(status = ComputeContactSensitivity(study, 0, {PerturbationTarget::kU0}, &sens)));
  EXPECT_GT(sens.columns[0][0], 0.0);  // dU_c / dU0
  EXPECT_LT(sens.columns[0][5], 0.0);  // dT_att / dU0
}

TEST(ContactQuantitiesTest, AreTheContactStateAndTimeUnderTheirNames) {
  Outcome outcome;
  outcome.state[kU] = 1.0;
  outcome.state[kW] = 2.0;
  outcome.state[kPitch] = 3.0;
  outcome.state[kQ] = 4.0;
  outcome.state[kZ] = 5.0;
  outcome.state[kX] = 7.0;  // not a contact quantity: the wall fixes x at contact
  outcome.time_s = 6.0;
  const ContactValues values = ContactQuantities(outcome);
  const std::vector<std::pair<std::string, double>> expected = {
      {"u_mps", 1.0}, {"w_mps", 2.0}, {"pitch_rad", 3.0}, {"q_radps", 4.0}, {"z_m", 5.0}, {"time_s", 6.0}};
  ASSERT_EQ(kContactQuantityCount, expected.size());
  for (std::size_t i = 0; i < kContactQuantityCount; ++i) {
    EXPECT_EQ(ToString(ContactQuantity(i)), expected[i].first);
    EXPECT_EQ(values[i], expected[i].second) << expected[i].first;
    ContactQuantity parsed;
    ASSERT_TRUE(FromString(expected[i].first, &parsed));
    EXPECT_EQ(static_cast<std::size_t>(parsed), i);
  }
}

}  // namespace
}  // namespace perch
