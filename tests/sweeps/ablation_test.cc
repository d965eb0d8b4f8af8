// The modelling-choice ablation (sweeps/ablation.h): each variant resolves to the intended option
// (checked against a controller built by hand with that option, bit for bit, not against the
// ablation's own bookkeeping), one at a time and factorial, for the tracking law and for TVLQR; the
// run is common random numbers (the configured variant's outcomes are a plain run's), independent
// of the thread count; the JSON's tests and counts agree with the tallies.
#include "sweeps/ablation.h"

#include <cmath>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "controllers/tracking.h"
#include "engine/monte_carlo.h"
#include "engine/run.h"
#include "engine/study/study_reader.h"
#include "tests/status_testing.h"

namespace perch {
namespace {

// The default study's vehicle, plan and error box (configs/paper_mc.yaml), small.
std::string AblationYaml(const std::string& controllers, const std::string& extra = "") {
  return "name: ablation_test\n"
         "vehicle: {mass_kg: 0.235, inertia_kgm2: 0.002, arm_length_m: 0.075, gravity_mps2: 9.82,\n"
         "          thrust_coefficient_Ns2: 0.0015, motor_gain_per_s: 20, max_thrust_ratio: 1.8}\n"
         "plan: {time_scale: 2.0, pitch_profile: cubic, initial_speed_mps: 3.0}\n"
         "controllers: " + controllers + "\n"
         "monte_carlo:\n  samples: 24\n  seed: 11\n  perturbations:\n"
         "    u0_mps: !Uniform {min: -0.3, max: 0.3}\n    w0_mps: !Uniform {min: -0.3, max: 0.3}\n"
         "    z0_m: !Uniform {min: -0.03, max: 0.03}\n" + extra;
}

Study Load(const std::string& yaml) {
  Study study;
  EXPECT_TRUE(IsOk(LoadStudyFromText(yaml, "ablation_test.yaml", &study)));
  return study;
}

AblationPlan Plan(const Study& study, const std::string& controller, bool factorial) {
  AblationPlan plan;
  const Status status = MakeAblationPlan(study, controller, factorial, &plan);
  EXPECT_TRUE(status.ok()) << status.message;
  return plan;
}

// The tracking options a variant's values stand for, written out by hand from the factor keys.
TrackingOptions ExpectedTrackingOptions(const AblationPlan& plan, const AblationVariant& v) {
  TrackingOptions o;
  for (std::size_t f = 0; f < plan.factors.size(); ++f) {
    const std::string& key = plan.factors[f].key;
    const bool on = v.values[f] == "true";
    if (key == "pitch_command") o.pitch_command = v.values[f] == "planned" ? PitchCommandSource::kPlanned
                                                                            : PitchCommandSource::kThrustDirection;
    if (key == "lag_compensation") o.lag_compensation = on;
    if (key == "acceleration_feedforward") o.acceleration_feedforward = on;
    if (key == "pitch_accel_feedforward") o.pitch_accel_feedforward = on;
  }
  return o;
}

std::string ValueOf(const AblationPlan& plan, const AblationVariant& v, const std::string& key) {
  for (std::size_t f = 0; f < plan.factors.size(); ++f) {
    if (plan.factors[f].key == key) return v.values[f];
  }
  return "";
}

// The variant's built controller, mixer and initial rotor speeds against ones made by hand with the
// intended options: the same commands, bit for bit, at states off the plan (where every term acts).
void ExpectVariantIsTheIntendedOne(const Study& base, const AblationPlan& plan, std::size_t k) {
  const AblationVariant& v = plan.variants[k];
  const ControllerSpec& spec = plan.study.controllers.at(k);
  ASSERT_EQ(spec.name, v.name);
  const MixerKind mixer = ValueOf(plan, v, "mixer") == "moment_first" ? MixerKind::kMomentFirst : MixerKind::kPerRotorClip;
  EXPECT_EQ(spec.mixer, mixer) << v.name;
  const InitialRotors rotors = ValueOf(plan, v, "initial_rotors") == "hover" ? InitialRotors::kHover : InitialRotors::kPlan;
  ASSERT_TRUE(spec.initial_rotors.has_value()) << v.name;
  EXPECT_EQ(*spec.initial_rotors, rotors) << v.name;
  EXPECT_EQ(spec.initial_rotors_radps, InitialRotorSpeeds(mixer, base.vehicle, base.plan, rotors)) << v.name;
  const TrackingController expected(ExpectedTrackingOptions(plan, v),
                                    spec.type == "mod" ? ReferenceIndexing::kPosition : ReferenceIndexing::kTime,
                                    base.vehicle);
  for (double t : {0.05, 0.3, 0.6}) {
    const ReferencePoint r = base.plan.AtTime(t);
    State s{};
    s[kX] = r.x_m - 0.01;
    s[kZ] = r.z_m + 0.02;
    s[kU] = r.u_mps + 0.05;
    s[kW] = r.w_mps - 0.1;
    s[kPitch] = r.pitch_rad + 0.05;
    s[kQ] = r.pitch_rate_radps + 0.3;
    const ControlOutput a = spec.controller->Compute(t, s, base.plan);
    const ControlOutput b = expected.Compute(t, s, base.plan);
    EXPECT_EQ(a.command.thrust_N, b.command.thrust_N) << v.name << " t " << t;
    EXPECT_EQ(a.command.moment_Nm, b.command.moment_Nm) << v.name << " t " << t;
    EXPECT_EQ(a.pitch_command_rad, b.pitch_command_rad) << v.name << " t " << t;
  }
}

TEST(AblationTest, OneAtATimeChangesEachChoiceAloneAndEachVariantIsTheIntendedOne) {
  const Study study = Load(AblationYaml("[{name: GTC, type: gtc}, {name: Mod, type: mod}]"));
  const AblationPlan plan = Plan(study, "Mod", false);
  ASSERT_EQ(plan.factors.size(), 6u);
  ASSERT_EQ(plan.variants.size(), 7u);  // the configured variant and one per choice
  EXPECT_EQ(plan.variants[0].name, "Mod");
  EXPECT_TRUE(plan.variants[0].changed.empty());
  std::set<std::string> changed;
  for (std::size_t k = 1; k < plan.variants.size(); ++k) {
    ASSERT_EQ(plan.variants[k].changed.size(), 1u) << plan.variants[k].name;
    changed.insert(plan.variants[k].changed[0]);
  }
  EXPECT_EQ(changed, (std::set<std::string>{"mixer", "pitch_command", "lag_compensation", "acceleration_feedforward",
                                            "pitch_accel_feedforward", "initial_rotors"}));
  ASSERT_EQ(plan.study.controllers.size(), 7u);  // GTC is not in the ablation's study
  for (std::size_t k = 0; k < plan.variants.size(); ++k) ExpectVariantIsTheIntendedOne(study, plan, k);
  // The study's own values are the starting point: flipping its moment_first gives per_rotor_clip.
  const Study mf = Load(AblationYaml("[{name: Mod, type: mod, mixer: moment_first, lag_compensation: false}]"));
  const AblationPlan from_mf = Plan(mf, "Mod", false);
  EXPECT_EQ(from_mf.factors[0].configured, "moment_first");
  EXPECT_EQ(from_mf.variants[1].name, "Mod~mix=per_rotor_clip");
  EXPECT_EQ(from_mf.variants[3].name, "Mod~lag=on");
  for (std::size_t k = 0; k < from_mf.variants.size(); ++k) ExpectVariantIsTheIntendedOne(mf, from_mf, k);
}

TEST(AblationTest, FactorialRunsEveryCombinationOnce) {
  const Study study = Load(AblationYaml("[{name: GTC, type: gtc}]"));
  const AblationPlan plan = Plan(study, "GTC", true);
  ASSERT_EQ(plan.variants.size(), 64u);
  std::set<std::vector<std::string>> seen;
  std::set<std::string> names;
  for (const AblationVariant& v : plan.variants) {
    seen.insert(v.values);
    names.insert(v.name);
  }
  EXPECT_EQ(seen.size(), 64u);
  EXPECT_EQ(names.size(), 64u);
  EXPECT_EQ(plan.variants[0].name, "GTC");
  int all_changed = 0;
  for (const AblationVariant& v : plan.variants) all_changed += v.changed.size() == 6u ? 1 : 0;
  EXPECT_EQ(all_changed, 1);
  for (std::size_t k : {1u, 17u, 42u, 63u}) ExpectVariantIsTheIntendedOne(study, plan, k);
}

TEST(AblationTest, TvlqrHasTheChoicesItsEntryHas) {
  const Study study = Load(AblationYaml("[{name: LQR, type: tvlqr, gain_intervals: 50}]"));
  const AblationPlan plan = Plan(study, "LQR", true);
  std::vector<std::string> keys;
  for (const AblationFactor& f : plan.factors) keys.push_back(f.key);
  EXPECT_EQ(keys, (std::vector<std::string>{"mixer", "lag_compensation", "initial_rotors"}));
  ASSERT_EQ(plan.variants.size(), 8u);
  for (std::size_t k = 0; k < plan.variants.size(); ++k) {
    if (plan.variants[k].changed.size() != 3u) continue;
    const ControllerSpec& all = plan.study.controllers[k];
    EXPECT_EQ(all.mixer, MixerKind::kMomentFirst);
    ASSERT_TRUE(all.initial_rotors.has_value());
    EXPECT_EQ(*all.initial_rotors, InitialRotors::kHover);
    EXPECT_NE(plan.study.resolved_yaml.find("lag_compensation: false"), std::string::npos);
  }
}

TEST(AblationTest, RefusesAControllerTheStudyDoesNotHave) {
  const Study study = Load(AblationYaml("[{name: GTC, type: gtc}]"));
  AblationPlan plan;
  const Status status = MakeAblationPlan(study, "Mod", false, &plan);
  EXPECT_EQ(status.code, StatusCode::kBadInput);
  EXPECT_NE(status.message.find("--controller Mod: no such controller in ablation_test.yaml. Expected one of: GTC"),
            std::string::npos)
      << status.message;
}

// Common random numbers: the configured variant's outcomes are those of a plain run of the study's
// Mod on the same samples; the same tallies on 1 and 2 threads; the JSON's McNemar counts are the
// discordant pairs, whose difference is the difference in successes.
TEST(AblationTest, RunsEveryVariantOnTheSameSamplesIndependentlyOfThreads) {
  const Study study = Load(AblationYaml("[{name: GTC, type: gtc}, {name: Mod, type: mod}]"));
  const AblationPlan plan = Plan(study, "Mod", false);
  AblationResult one, two;
  std::string error;
  ASSERT_TRUE(RunAblation(plan, AblationOptions{.control = {.threads = 1}}, &one).ok());
  ASSERT_TRUE(RunAblation(plan, AblationOptions{.control = {.threads = 2}}, &two).ok());
  ASSERT_EQ(one.samples, 24u);
  for (std::size_t k = 0; k < plan.variants.size(); ++k) {
    EXPECT_EQ(one.tallies[k].successes, two.tallies[k].successes);
    EXPECT_EQ(one.tallies[k].criterion_failures, two.tallies[k].criterion_failures);
    EXPECT_EQ(one.tallies[k].steps, two.tallies[k].steps);  // the same integrations
  }
  SampleSource draw;
  std::vector<PerturbationTarget> columns;
  ASSERT_TRUE(IsOk(MakeSampleSource(study, 24, &draw, &columns)));
  Simulator simulator(study.simulation.solver);
  std::int64_t successes = 0;
  for (std::uint64_t i = 0; i < 24; ++i) successes += RunOne(study, 1, draw(i), i, &simulator).verdict.success;
  EXPECT_EQ(one.tallies[0].successes, successes);
  const nlohmann::json j = AblationJson(plan, one);
  EXPECT_EQ(j["variants"].size(), 7u);
  bool some_change = false;
  for (std::size_t k = 1; k < plan.variants.size(); ++k) {
    const auto& m = j["variants"][k]["mcnemar"];
    EXPECT_EQ(m["only_variant"].get<std::int64_t>() - m["only_configured"].get<std::int64_t>(),
              one.tallies[k].successes - one.tallies[0].successes);
    some_change = some_change || j["variants"][k]["most_changed"]["criterion"] != "none";
  }
  EXPECT_TRUE(some_change) << "some choice must change some failure count for the test to mean anything";
  EXPECT_FALSE(j.contains("main_effects"));  // one at a time has no main effects
}

TEST(AblationTest, FactorialMainEffectIsTheMeanRateDifference) {
  const Study study = Load(AblationYaml("[{name: LQR, type: tvlqr, gain_intervals: 50}]"));
  const AblationPlan plan = Plan(study, "LQR", true);
  AblationResult result;
  std::string error;
  ASSERT_TRUE(RunAblation(plan, AblationOptions{.control = {.threads = 2}}, &result).ok());
  const nlohmann::json j = AblationJson(plan, result);
  ASSERT_EQ(j["main_effects"].size(), 3u);
  // mixer: variants 0-3 per_rotor_clip, 4-7 moment_first (the first factor varies slowest).
  double clip = 0.0, first = 0.0;
  for (std::size_t k = 0; k < 8; ++k) (k < 4 ? clip : first) += j["variants"][k]["success_rate"].get<double>() / 4.0;
  EXPECT_EQ(j["main_effects"][0]["factor"], "mixer");
  EXPECT_NEAR(j["main_effects"][0]["mean_rate_change"].get<double>(), first - clip, 1e-15);
}

}  // namespace
}  // namespace perch
