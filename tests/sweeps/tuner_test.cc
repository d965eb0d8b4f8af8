// perch tune as a library (sweeps/tuner.h): bit-identical tuned values on 1 and 2 threads, a small
// problem whose optimum a brute-force grid gives, the held-out check on its own seed, and the
// parameters' resolution and refusals.
#include "sweeps/tuner.h"

#include <cmath>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/monte_carlo.h"
#include "engine/study/derived_study.h"
#include "engine/study/study_reader.h"
#include "tests/status_testing.h"

namespace perch {
namespace {

using ::testing::HasSubstr;

// The default study's vehicle, plan and perturbations (configs/paper_mc.yaml) with GTC and LQR and a
// small tune section.
std::string TuneTestYaml(const std::string& tune) {
  return "name: tune_test\n"
         "vehicle: {mass_kg: 0.235, inertia_kgm2: 0.002, arm_length_m: 0.075, gravity_mps2: 9.82,\n"
         "          thrust_coefficient_Ns2: 0.0015, motor_gain_per_s: 20, max_thrust_ratio: 1.8}\n"
         "plan: {time_scale: 2.0, pitch_profile: cubic, initial_speed_mps: 3.0}\n"
         "controllers: [{name: GTC, type: gtc}, {name: LQR, type: tvlqr, indexing: time}]\n"
         "monte_carlo:\n  seed: 7\n  perturbations:\n"
         "    u0_mps: !Uniform {min: -0.3, max: 0.3}\n"
         "    w0_mps: !Uniform {min: -0.3, max: 0.3}\n"
         "    z0_m: !Uniform {min: -0.03, max: 0.03}\n"
         "tune:\n" + tune;
}

Study Load(const std::string& tune) {
  Study study;
  EXPECT_TRUE(IsOk(LoadStudyFromText(TuneTestYaml(tune), "tune_test.yaml", &study)));
  return study;
}

// Keeps nothing: the Monte Carlo's summary is all the test reads.
class NoRecords : public McRecordSink {
 public:
  void Encode(std::uint64_t, std::span<const Perturbation>, std::span<const RunResult>, std::string*) override {}
  Status Decode(std::uint64_t, const std::string&, std::vector<RunResult>*, std::uint64_t*) override {
    return Status::Internal("one process: nothing to decode");
  }
  Status Store(std::uint64_t, std::uint64_t, const std::string&, std::span<const RunResult>) override {
    return Status::Ok();
  }
};

TuneResult TuneOrFail(const Study& study, std::size_t controller, int threads) {
  TunerOptions options;
  options.control.threads = threads;
  TuneResult result;
  Status status;
  EXPECT_TRUE((status = TuneController(study, controller, options, &result)).ok()) << status.message;
  return result;
}

TEST(TunerTest, TheSameTunedValuesBitForBitOnOneAndTwoThreads) {
  const Study study = Load("  training_samples: 96\n  max_evaluations: 14\n"
                           "  parameters: {position_gain_Npm: {}, pitch_gain_Nmprad: {}}\n");
  const TuneResult one = TuneOrFail(study, 0, 1);
  const TuneResult two = TuneOrFail(study, 0, 2);
  ASSERT_EQ(one.evaluations.size(), 14u);
  ASSERT_EQ(two.evaluations.size(), one.evaluations.size());
  EXPECT_EQ(one.best, two.best);
  bool moved = false;
  for (std::size_t i = 0; i < one.evaluations.size(); ++i) {
    EXPECT_EQ(one.evaluations[i].values, two.evaluations[i].values) << "evaluation " << i;
    EXPECT_EQ(one.evaluations[i].surrogate, two.evaluations[i].surrogate) << "evaluation " << i;
    EXPECT_EQ(one.evaluations[i].successes, two.evaluations[i].successes) << "evaluation " << i;
    moved = moved || one.evaluations[i].values != one.evaluations[0].values;
  }
  EXPECT_TRUE(moved) << "the optimiser never left the initial point";
  EXPECT_TRUE(one.complete);
}

// The surrogate of one gain on a grid of 49 points: the tuner, with fewer evaluations, must find a
// point at least as good as the grid's best (within what the grid's spacing can hide).
TEST(TunerTest, FindsTheOptimumOfABruteForceGridOverOneGain) {
  const Study study = Load("  training_samples: 64\n  max_evaluations: 30\n"
                           "  parameters: {position_gain_Npm: {min: 0.5, max: 40}}\n");
  TuneResult tuned = TuneOrFail(study, 0, 0);
  ASSERT_EQ(tuned.parameters.size(), 1u);
  const TunedParameter p = tuned.parameters[0];
  // The grid: the tuner's own evaluation on the same samples, through a tune of 1 evaluation per point.
  double grid_best = -1.0, grid_argmax = 0.0;
  for (int i = 0; i < 49; ++i) {
    const double value = std::exp(std::log(p.min) + i / 48.0 * (std::log(p.max) - std::log(p.min)));
    Study point;
    StudyDerivation at;
    at.options.push_back({"GTC", "position_gain_Npm", value});
    ASSERT_TRUE(IsOk(LoadDerivedStudy(study, at, &point)));
    point.tune.max_evaluations = 2;
    point.tune.parameters = {{"position_gain_Npm", value * 0.999999, value * 1.000001, TuneScale::kLog}};
    const TuneResult r = TuneOrFail(point, 0, 0);
    if (r.evaluations[0].surrogate > grid_best) {
      grid_best = r.evaluations[0].surrogate;
      grid_argmax = value;
    }
  }
  const double found = tuned.evaluations[tuned.best].surrogate;
  EXPECT_GE(found, grid_best - 2e-3) << "tuned " << tuned.evaluations[tuned.best].values[0] << ", grid best at "
                                     << grid_argmax;
  EXPECT_GT(found, tuned.evaluations[0].surrogate) << "no improvement on the initial gains";
  EXPECT_NEAR(std::log(tuned.evaluations[tuned.best].values[0]), std::log(grid_argmax), 0.35);
}

// The held-out runs draw tune.validation_seed's samples: the rates of a plain Monte Carlo of the
// tuned study with that seed.
TEST(TunerTest, HeldOutRatesAreThoseOfAPlainMonteCarloWithTheValidationSeed) {
  const Study study = Load("  training_samples: 48\n  validation_samples: 150\n  max_evaluations: 8\n"
                           "  seed: 3\n  validation_seed: 11\n");
  TuneResult result = TuneOrFail(study, 0, 0);
  Status status;
  ASSERT_TRUE((status = ValidateTuned(study, TunerOptions{}, &result)).ok()) << status.message;
  EXPECT_EQ(result.validation.seed, 11u);
  Study tuned;
  ASSERT_TRUE((status = MakeTunedStudy(study, {result}, &tuned)).ok()) << status.message;
  auto plain_successes = [](const Study& s, std::uint64_t seed, std::int64_t samples) {
    Study copy = s;
    copy.monte_carlo.seed = seed;
    copy.monte_carlo.samples = samples;
    SampleSource draw;
    std::vector<PerturbationTarget> columns;
    std::string why;
    EXPECT_TRUE(IsOk(MakeSampleSource(copy, samples, &draw, &columns)));
    McRange range;
    EXPECT_TRUE(ResolveMcRange(copy, McOptions{}, &range).ok());
    McSummary summary(copy);
    NoRecords records;
    RunMonteCarlo(copy, McOptions{}, range, range.first, draw, &records, &summary);
    return summary.tally(0).successes;
  };
  EXPECT_EQ(result.validation.tuned_successes, plain_successes(tuned, 11, 150));
  EXPECT_EQ(result.validation.untuned_successes, plain_successes(study, 11, 150));
  EXPECT_NE(result.validation.tuned_successes, plain_successes(tuned, 3, 150))
      << "the training seed's samples give the same count: the check cannot tell the seeds apart";
}

TEST(TunerTest, TunesTvlqrsBrysonTolerancesByDefault) {
  const Study study = Load("  max_evaluations: 2\n");
  std::vector<TunedParameter> parameters;
  Status status;
  ASSERT_TRUE((status = ResolveTuneParameters(study, 1, &parameters)).ok()) << status.message;
  ASSERT_EQ(parameters.size(), 7u);
  EXPECT_EQ(parameters[0].key, "x_error_m");
  EXPECT_EQ(parameters[6].key, "thrust_deviation_N");
  EXPECT_DOUBLE_EQ(parameters[0].min, 0.2 * parameters[0].initial);
  EXPECT_DOUBLE_EQ(parameters[0].max, 5.0 * parameters[0].initial);
}

// What ResolveTuneParameters says for controller `controller` of the study with `tune`.
Status Resolve(const std::string& tune, std::size_t controller) {
  std::vector<TunedParameter> parameters;
  return ResolveTuneParameters(Load(tune), controller, &parameters);
}

TEST(TunerTest, RefusesAnOptionTheControllerDoesNotHave) {
  const Status status = Resolve("  parameters: {x_error_m: {}}\n", 0);
  EXPECT_EQ(status.code, StatusCode::kBadInput);
  EXPECT_THAT(status.message, HasSubstr("tune.parameters.x_error_m: controller GTC (type gtc) has no numeric option "
                                        "x_error_m. Expected one of: position_gain_Npm"));
}

// Regression: the observer's bandwidth off (0) is not among the entry's resolved options, and the
// refusal said gtc had no such option.
TEST(TunerTest, AnOptionOffAtZeroIsRefusedWithTheStartingValueItNeeds) {
  const Status status = Resolve("  parameters: {disturbance_observer_radps: {min: 2, max: 60}}\n", 0);
  EXPECT_EQ(status.code, StatusCode::kBadInput);
  EXPECT_THAT(status.message, HasSubstr("controller GTC (type gtc) has disturbance_observer_radps off (0), which "
                                        "cannot be tuned from. Expected a starting value > 0"));
}

TEST(TunerTest, RefusesAnIntegerOptionItCannotSetToAFraction) {
  const Status status = Resolve("  parameters: {gain_intervals: {min: 50.5, max: 400.5}}\n", 1);
  EXPECT_EQ(status.code, StatusCode::kBadInput);
  EXPECT_THAT(status.message, HasSubstr("controller LQR cannot be built at the lower bounds"));
}

TEST(TunerTest, KeepsTheBestPointWhenStoppedAndSaysItIsIncomplete) {
  const Study study = Load("  training_samples: 32\n  max_evaluations: 50\n");
  std::atomic<bool> stop{false};
  TunerOptions options;
  // The progress hears of every evaluation: stop after the fifth.
  struct StopAtFive : ProgressReporter {
    std::atomic<bool>* stop;
    explicit StopAtFive(std::atomic<bool>* s) : stop(s) {}
    void Start(const std::string&, std::uint64_t) override {}
    void Update(std::uint64_t evaluations) override {
      if (evaluations == 5) *stop = true;
    }
    void Finish(std::uint64_t) override {}
  } progress(&stop);
  options.control.stop = &stop;
  options.control.progress = &progress;
  TuneResult result;
  Status status;
  ASSERT_TRUE((status = TuneController(study, 0, options, &result)).ok()) << status.message;
  EXPECT_FALSE(result.complete);
  EXPECT_EQ(result.evaluations.size(), 5u);
  for (const TuneEvaluation& e : result.evaluations) {
    EXPECT_LE(e.surrogate, result.evaluations[result.best].surrogate);
  }
}

}  // namespace
}  // namespace perch
