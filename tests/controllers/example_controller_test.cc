// The example controller plugin (controllers/examples/pid/example_controllers.cc), compiled into this
// binary and registered through its own entry point the way perch's loader calls it, then run the
// way a user would: named by type in a study's YAML, its gains read from there, simulated and
// judged. The out-of-tree build, the loader and the CLI run of the same file are
// tests/controllers/plugin_example_test.sh.
#include <cmath>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "controllers/plugin.h"
#include "engine/run.h"
#include "engine/simulator.h"
#include "engine/study/study_reader.h"
#include "tests/status_testing.h"

extern "C" void perch_plugin_register(perch::PluginRegistrar& registrar);

namespace perch {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

// What the loader does after its checks (controllers/plugin_loader.cc): the entry point fills a
// registrar, and its types join the registry, all or none. Once per process (every test of this
// file may be run alone).
const PluginRegistrar& ExamplePlugin() {
  static const PluginRegistrar registrar = [] {
    PluginRegistrar r;
    perch_plugin_register(r);
    const Status status = RegisterPluginControllers("example_controllers.cc", r.added());
    EXPECT_TRUE(IsOk(status));
    return r;
  }();
  return registrar;
}

// `text` with its first `from` replaced by `to`.
std::string Replaced(const std::string& text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.substr(0, at) + to + text.substr(at + from.size());
}

Study Load(const std::string& text) {
  ExamplePlugin();
  Study study;
  EXPECT_TRUE(IsOk(LoadStudyFromText(text, "example.yaml", &study)));
  return study;
}

std::string LoadError(const std::string& text) {
  ExamplePlugin();
  Study study;
  std::string error;
  EXPECT_TRUE(IsBadInput(LoadStudyFromText(text, "example.yaml", &study), &error));
  return error;
}

constexpr const char* kStudy = R"(name: example
controllers:
  - name: PD
    type: example_pd
    pitch_gain_Nmprad: 0.8
    pitch_rate_gain_Nmsprad: 0.064
  - name: GTC
    type: gtc
  - name: PID
    type: example_pid
    pitch_gain_Nmprad: 0.7
    pitch_rate_gain_Nmsprad: 0.05
    integral_gain_Nmprads: 3.0
cases:
  - name: nominal
)";

TEST(ExampleControllerTest, ThePluginAddsBothTypes) {
  std::vector<std::string> types;
  for (const auto& added : ExamplePlugin().added()) types.push_back(added.first);
  EXPECT_THAT(types, ElementsAre("example_pd", "example_pid"));
  EXPECT_EQ(PluginOfControllerType("example_pid"), "example_controllers.cc");
}

TEST(ExampleControllerTest, RunsFromAStudy) {
  const Study study = Load(kStudy);
  ASSERT_EQ(study.controllers.size(), 3u);
  EXPECT_EQ(study.controllers[0].type, "example_pd");
  EXPECT_EQ(YAML::Load(study.resolved_yaml)["controllers"][0]["pitch_gain_Nmprad"].as<double>(), 0.8);

  Simulator simulator(study.simulation.solver);
  const RunResult result = RunOne(study, 0, study.cases[0].perturbation, 0, &simulator);
  ASSERT_EQ(result.outcome.kind, OutcomeKind::kContact) << result.outcome.message;
  // The law tracks the planned pitch but nothing else, so the attitude at contact is close to the
  // plan's pi/2 while speed and height drift with the motor lag (observed: theta - pi/2 = 0.027 rad,
  // q = -1.0 rad/s, t = T_est + 22 ms, U = 0.38 m/s, z = -2 cm). The bounds are the success
  // envelope's for the attitude (0.1 rad, 2 rad/s) and 50 ms on the contact time.
  EXPECT_NEAR(result.outcome.state[kPitch], std::numbers::pi / 2.0, 0.1);
  EXPECT_NEAR(result.outcome.state[kQ], 0.0, 2.0);
  EXPECT_NEAR(result.outcome.time_s, study.plan.duration_s(), 0.05);
}

TEST(ExampleControllerTest, ItsGainIsUsed) {
  // A softer pitch loop lands with a different attitude: the gain reaches the law.
  const Study stiff_study = Load(kStudy);
  const Study soft_study = Load(Replaced(kStudy, "0.8\n", "0.2\n"));
  Simulator simulator(stiff_study.simulation.solver);
  const RunResult stiff = RunOne(stiff_study, 0, {}, 0, &simulator);
  const RunResult weak = RunOne(soft_study, 0, {}, 0, &simulator);
  ASSERT_EQ(stiff.outcome.kind, OutcomeKind::kContact);
  ASSERT_EQ(weak.outcome.kind, OutcomeKind::kContact);
  // The weak loop tracks worse: its pitch error at contact is larger.
  const double half_pi = std::numbers::pi / 2.0;
  EXPECT_GT(std::abs(weak.outcome.state[kPitch] - half_pi), std::abs(stiff.outcome.state[kPitch] - half_pi));
}

TEST(ExampleControllerTest, RejectsAMistypedGain) {
  EXPECT_THAT(LoadError(Replaced(kStudy, "pitch_gain_Nmprad", "pitch_gain")),
              HasSubstr("example.yaml:5: unknown key controllers[0].pitch_gain"));
}

TEST(ExampleControllerTest, RejectsANonPositiveGain) {
  EXPECT_THAT(LoadError(Replaced(kStudy, "0.8\n", "0\n")),
              HasSubstr("example.yaml:5: controllers[0].pitch_gain_Nmprad = 0. Violated constraint: "
                        "pitch_gain_Nmprad > 0"));
}

TEST(ExamplePidTest, RejectsAMistypedAndANegativeIntegralGain) {
  EXPECT_THAT(LoadError(Replaced(kStudy, "integral_gain_Nmprads", "integral_gain")),
              HasSubstr("example.yaml:13: unknown key controllers[2].integral_gain"));
  EXPECT_THAT(LoadError(Replaced(kStudy, "3.0\n", "-1\n")),
              HasSubstr("example.yaml:13: controllers[2].integral_gain_Nmprads = -1. Violated constraint: "
                        "integral_gain_Nmprads >= 0"));
}

TEST(ExamplePidTest, ResolvesItsDocumentedDefaults) {
  const Study study = Load("name: d\ncontrollers: [{name: PID, type: example_pid}]\ncases: [{name: nominal}]\n");
  const YAML::Node entry = YAML::Load(study.resolved_yaml)["controllers"][0];
  EXPECT_EQ(entry["pitch_gain_Nmprad"].as<double>(), 0.8);  // the normal build (not PERCH_EXAMPLE_WORSE)
  EXPECT_EQ(entry["pitch_rate_gain_Nmsprad"].as<double>(), 0.064);
  EXPECT_EQ(entry["integral_gain_Nmprads"].as<double>(), 2.0);
}

TEST(ExamplePidTest, DeclaresOneContinuousStateStartingAtZero) {
  const Study study = Load(kStudy);
  const Controller& pid = *study.controllers[2].controller;
  EXPECT_THAT(pid.States().continuous, ElementsAre("pitch_error_integral_rads"));
  EXPECT_THAT(pid.States().discrete, IsEmpty());
  EXPECT_THAT(study.controllers[0].controller->States().continuous, IsEmpty());  // the PD law keeps none

  State measured{};
  measured[kPitch] = 0.3;
  measured[kQ] = -2.0;
  double continuous[1] = {123.0};
  pid.InitialMemory(measured, study.plan, continuous, {});
  EXPECT_EQ(continuous[0], 0.0);
}

// The independent truth of the law: its header's formulas, written out here with the study's gains.
TEST(ExamplePidTest, CommandAndDerivativeAreTheClosedForms) {
  const Study study = Load(kStudy);
  const Controller& pid = *study.controllers[2].controller;
  const double inertia_kgm2 = 0.002;  // the default vehicle's
  for (const double t_s : {0.0, 0.1, 0.25, study.plan.duration_s()}) {
    const ReferencePoint ref = study.plan.AtTime(t_s);
    State state{};
    state[kPitch] = ref.pitch_rad + 0.05;
    state[kQ] = ref.pitch_rate_radps - 0.4;
    const double integral_rads = -0.02;
    const ControllerMemory memory{std::span<const double>(&integral_rads, 1), {}};

    const ControlOutput out = pid.ComputeWithMemory(t_s, state, study.plan, memory);
    const double expected_Nm = inertia_kgm2 * ref.pitch_accel_radps2 - 0.7 * 0.05 - 0.05 * (-0.4) - 3.0 * (-0.02);
    EXPECT_NEAR(out.command.moment_Nm, expected_Nm, 1e-15) << t_s;
    EXPECT_EQ(out.command.thrust_N, ref.thrust_N) << t_s;
    EXPECT_EQ(out.pitch_command_rad, ref.pitch_rad) << t_s;

    // Compute is the command with the integral at zero.
    EXPECT_NEAR(pid.Compute(t_s, state, study.plan).command.moment_Nm, expected_Nm - 3.0 * 0.02, 1e-15) << t_s;

    double derivative[1] = {0.0};
    pid.MemoryDerivative(t_s, state, study.plan, memory, derivative);
    EXPECT_NEAR(derivative[0], 0.05, 1e-15) << t_s;  // d/dt integral = theta - theta_d(t)
  }
}

// Closed loop: the state the run carries is the integral of the pitch error it flew, checked by the
// trapezoidal rule over the 1 ms trace (its error on this smooth error signal is well below 1e-5).
TEST(ExamplePidTest, TheRunIntegratesThePitchError) {
  const Study study = Load(kStudy);
  Simulator simulator(study.simulation.solver);
  std::vector<TraceRow> trace;
  const RunResult result = RunOne(study, 2, study.cases[0].perturbation, 0, &simulator, &trace);
  ASSERT_EQ(result.outcome.kind, OutcomeKind::kContact) << result.outcome.message;
  ASSERT_GT(trace.size(), 100u);
  double integral_rads = 0.0;
  for (std::size_t i = 1; i < trace.size(); ++i) {
    const double e0 = trace[i - 1].state[kPitch] - study.plan.AtTime(trace[i - 1].time_s).pitch_rad;
    const double e1 = trace[i].state[kPitch] - study.plan.AtTime(trace[i].time_s).pitch_rad;
    integral_rads += 0.5 * (e0 + e1) * (trace[i].time_s - trace[i - 1].time_s);
  }
  ASSERT_EQ(result.outcome.controller_state.size(), 1u);
  EXPECT_NEAR(result.outcome.controller_state[0], integral_rads, 1e-5);
  EXPECT_NE(integral_rads, 0.0);
}

// With k_i = 0 the PID law is the PD law: the same contact, up to the solver tolerance (the extra
// state joins the error test, so the steps differ).
TEST(ExamplePidTest, WithoutIntegralGainItFliesThePdLaw) {
  const Study study = Load(Replaced(Replaced(Replaced(kStudy, "3.0\n", "0\n"), "0.7\n", "0.8\n"), "0.05\n", "0.064\n"));
  Simulator simulator(study.simulation.solver);
  const RunResult pd = RunOne(study, 0, study.cases[0].perturbation, 0, &simulator);
  const RunResult pid = RunOne(study, 2, study.cases[0].perturbation, 0, &simulator);
  ASSERT_EQ(pd.outcome.kind, OutcomeKind::kContact);
  ASSERT_EQ(pid.outcome.kind, OutcomeKind::kContact);
  EXPECT_NEAR(pid.outcome.time_s, pd.outcome.time_s, 1e-5);
  EXPECT_NEAR(pid.outcome.state[kPitch], pd.outcome.state[kPitch], 1e-5);
  EXPECT_NEAR(pid.outcome.state[kU], pd.outcome.state[kU], 1e-5);
  EXPECT_NEAR(pid.outcome.state[kZ], pd.outcome.state[kZ], 1e-5);
}

}  // namespace
}  // namespace perch
