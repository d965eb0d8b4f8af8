// Sweeps (sweeps/sweep.h): an adaptive sweep finds the same success boundary as the uniform grid
// of the same resolution with fewer runs, on small grids in 2-D and 1-D, deterministic and with an
// inner Monte Carlo (seeded with the sensitivities, the default); the seed catches a success band
// the plain corner rule misses; without the seed the refinement is the plain rule's. (The
// full-size comparison is `perch sweep configs/sweep_u0_z0.yaml` with and without --adaptive;
// README "Sweeps" gives the numbers.)
#include "sweeps/sweep.h"

#include <atomic>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "tests/sweeps/sweep_test_study.h"

namespace perch {
namespace {

struct Pair {
  SweepResult uniform, adaptive;
};

Study WithoutSeed(Study study) {
  study.sweep.seed_with_sensitivities = false;
  return study;
}

Pair RunBoth(const Study& study) {
  Pair p;
  std::string error;
  SweepOptions options;
  EXPECT_TRUE(RunSweep(study, options, &p.uniform).ok());
  options.adaptive = true;
  EXPECT_TRUE(RunSweep(study, options, &p.adaptive).ok());
  return p;
}

void ExpectSameBoundary(const Pair& p) {
  ASSERT_EQ(p.uniform.maps.size(), p.adaptive.maps.size());
  for (std::size_t k = 0; k < p.uniform.maps.size(); ++k) {
    const SuccessMap& u = p.uniform.maps[k];
    const SuccessMap& a = p.adaptive.maps[k];
    int inside = 0, outside = 0;
    for (std::size_t n = 0; n < u.cells.size(); ++n) {
      EXPECT_EQ(u.cells[n].success_rate >= 0.5, a.cells[n].success_rate >= 0.5) << u.variant << " node " << n;
      (u.cells[n].success_rate >= 0.5 ? inside : outside) += 1;
      // An evaluated point has exactly the uniform grid's bits (common random numbers).
      if (a.cells[n].evaluated) {
        EXPECT_EQ(a.cells[n].success_rate, u.cells[n].success_rate);
      }
    }
    EXPECT_GT(inside, 0) << "the grid must cross the boundary for the test to mean anything";
    EXPECT_GT(outside, 0);
    ASSERT_EQ(u.contour.size(), a.contour.size()) << u.variant;
    for (std::size_t s = 0; s < u.contour.size(); ++s) {
      EXPECT_EQ(u.contour[s].a, a.contour[s].a);
      EXPECT_EQ(u.contour[s].b, a.contour[s].b);
    }
    EXPECT_EQ(u.crossings, a.crossings);
  }
  EXPECT_EQ(p.uniform.samples, p.uniform.uniform_samples);
  EXPECT_LT(p.adaptive.samples, p.adaptive.uniform_samples);
}

TEST(SweepTest, AdaptiveBoundaryMatchesUniformIn2dDeterministic) {
  const Study study = LoadSweepTestStudy(
      "  axes:\n    - {target: u0_mps, min: -0.15, max: 0.15, points: 17}\n    - {target: z0_m, min: -0.2, max: 0.2, "
      "points: 17}\n  refinement_levels: 2\n");
  const Pair p = RunBoth(study);
  ExpectSameBoundary(p);
  EXPECT_EQ(p.adaptive.nodes_per_level.front(), 25u);  // the coarse 5 x 5 grid
  EXPECT_GT(p.adaptive.nodes_per_level.size(), 1u);
}

TEST(SweepTest, AdaptiveBoundaryMatchesUniformWithInnerMonteCarlo) {
  const Study study = LoadSweepTestStudy(
      "  axes:\n    - {target: u0_mps, min: -0.15, max: 0.15, points: 9}\n    - {target: z0_m, min: -0.2, max: 0.2, "
      "points: 9}\n  inner_samples: 8\n  refinement_levels: 2\n  refine_halfwidth: 0.2\n");
  ExpectSameBoundary(RunBoth(study));
}

TEST(SweepTest, AdaptiveBoundaryMatchesUniformIn1d) {
  const Study study = LoadSweepTestStudy("  axes: [{target: u0_mps, min: -0.3, max: 0.3, points: 65}]\n"
                                         "  refinement_levels: 3\n");
  const Pair p = RunBoth(study);
  ExpectSameBoundary(p);
  for (const SuccessMap& m : p.uniform.maps) EXPECT_EQ(m.crossings.size(), 2u) << m.variant;  // one interval
}

// 1-D over u0 with the coarsest grid (only the two ends, refinement_levels 6 on 65 points): both
// ends fail the same way, too slow and too fast (one deterministic run each, rate 0), so the plain
// rule settles the whole line and misses the success interval between them; the linearised
// contact speed crosses U_min and U_max inside, so the seeded sweep refines and finds it.
TEST(SweepTest, SensitivitySeedFindsTheBandThePlainRuleMisses) {
  const Study seeded = LoadSweepTestStudy("  axes: [{target: u0_mps, min: -0.3, max: 0.3, points: 65}]\n"
                                          "  refinement_levels: 6\n");
  const Pair p = RunBoth(seeded);
  SweepResult plain;
  std::string error;
  SweepOptions options;
  options.adaptive = true;
  ASSERT_TRUE(RunSweep(WithoutSeed(seeded), options, &plain).ok());
  for (std::size_t k = 0; k < p.uniform.maps.size(); ++k) {
    EXPECT_EQ(p.uniform.maps[k].crossings.size(), 2u) << p.uniform.maps[k].variant;
    EXPECT_TRUE(plain.maps[k].crossings.empty()) << "the plain rule was expected to miss the band";
  }
  EXPECT_EQ(plain.nodes_evaluated, 2u);
  EXPECT_FALSE(plain.seeded);
  ASSERT_TRUE(p.adaptive.seeded);
  EXPECT_GT(p.adaptive.seed_only_squares, 0u);
  EXPECT_EQ(p.adaptive.seed_only_squares_per_level.front(), 1u);  // the single coarse square
  ExpectSameBoundary(p);  // and every evaluated point has the uniform grid's bits
}

// Without the seed, the counts the plain rule gave before the seed existed (recorded with the
// pre-seed build on these grids; the maps' bits were compared with that build's too: README).
TEST(SweepTest, WithoutSeedTheRefinementIsThePlainRules) {
  const Study d2 = LoadSweepTestStudy(
      "  axes:\n    - {target: u0_mps, min: -0.15, max: 0.15, points: 17}\n    - {target: z0_m, min: -0.2, max: 0.2, "
      "points: 17}\n  refinement_levels: 2\n");
  const Pair p = RunBoth(WithoutSeed(d2));
  ExpectSameBoundary(p);
  EXPECT_FALSE(p.adaptive.seeded);
  EXPECT_EQ(p.adaptive.seed_only_squares, 0u);
  EXPECT_EQ(p.adaptive.nodes_per_level, (std::vector<std::uint64_t>{25, 44, 87}));
  // The seeded sweep evaluates a superset of the plain one's points, with the same bits at each.
  SweepResult seeded;
  std::string error;
  SweepOptions options;
  options.adaptive = true;
  ASSERT_TRUE(RunSweep(d2, options, &seeded).ok());
  for (std::size_t n = 0; n < seeded.evaluated.size(); ++n) {
    if (p.adaptive.evaluated[n]) {
      EXPECT_TRUE(seeded.evaluated[n]) << n;
    }
    for (std::size_t k = 0; k < seeded.maps.size() && seeded.evaluated[n]; ++k) {
      EXPECT_EQ(seeded.maps[k].cells[n].success_rate, p.uniform.maps[k].cells[n].success_rate);
    }
  }
}

TEST(SweepTest, JsonCarriesRunCountsAndMaps) {
  const Study study = LoadSweepTestStudy("  axes: [{target: u0_mps, min: -0.3, max: 0.3, points: 9}]\n");
  SweepOptions options;
  options.adaptive = true;
  SweepResult result;
  std::string error;
  ASSERT_TRUE(RunSweep(study, options, &result).ok());
  const Grid grid(study, study.sweep);
  const nlohmann::json j = SweepJson(study, grid, options, result);
  EXPECT_EQ(j["mode"], "adaptive");
  EXPECT_EQ(j["uniform_runs"].get<std::uint64_t>(), 18u);
  EXPECT_EQ(j["runs"].get<std::uint64_t>(), result.samples * 2);
  EXPECT_EQ(j["variants"].size(), 2u);
  EXPECT_EQ(j["variants"][0]["success_rate"].size(), 9u);
  EXPECT_TRUE(j["variants"][0].contains("crossings_50"));
  EXPECT_EQ(j["seed_with_sensitivities"], true);
  EXPECT_EQ(j["sensitivity_seed"]["squares_refined_by_seed_only"].get<std::uint64_t>(), result.seed_only_squares);
  EXPECT_EQ(j["sensitivity_seed"]["variants"].size(), 2u);
  EXPECT_EQ(j["sensitivity_seed"]["variants"][0]["seeded"], true);
  EXPECT_TRUE(j["sensitivity_seed"]["variants"][0]["jacobian"].contains("u0_mps"));
  EXPECT_NE(SweepSummaryText(study, grid, options, result).find("sensitivity seed:"), std::string::npos);
}

// ---- Interrupted sweeps: a point that did not run reads as not run everywhere ----

// Raises the stop flag when the first evaluation (the coarse level, or the whole uniform grid)
// finishes, so that every later level is interrupted before it runs a sample.
class StopAfterFirstLevel : public ProgressReporter {
 public:
  explicit StopAfterFirstLevel(std::atomic<bool>* stop) : stop_(stop) {}
  void Start(const std::string&, std::uint64_t) override {}
  void Update(std::uint64_t) override {}
  void Finish(std::uint64_t) override { stop_->store(true); }

 private:
  std::atomic<bool>* stop_;
};

void ExpectNotRun(const MapCell& c, const std::string& where) {
  EXPECT_FALSE(c.evaluated) << where;
  EXPECT_TRUE(std::isnan(c.success_rate)) << where;
  EXPECT_TRUE(std::isnan(c.median_u_mps)) << where;
  EXPECT_EQ(c.most_failing, "") << where;
  EXPECT_EQ(c.samples, 0) << where;
}

TEST(SweepInterruptTest, AUniformSweepStoppedBeforeItRunsHasNoEvaluatedPoint) {
  const Study study = LoadSweepTestStudy("  axes: [{target: u0_mps, min: -0.3, max: 0.3, points: 5},\n"
                                         "         {target: z0_m, min: -0.03, max: 0.03, points: 3}]\n"
                                         "  refinement_levels: 1\n");
  std::atomic<bool> stop{true};
  SweepOptions options;
  options.control.stop = &stop;
  SweepResult result;
  std::string error;
  ASSERT_TRUE(RunSweep(study, options, &result).ok());
  EXPECT_TRUE(result.interrupted);
  EXPECT_EQ(result.nodes_evaluated, 0u);
  for (const SuccessMap& m : result.maps) {
    for (std::size_t n = 0; n < m.cells.size(); ++n) ExpectNotRun(m.cells[n], m.variant + " node " + std::to_string(n));
    EXPECT_TRUE(m.contour.empty()) << m.variant;
  }
  const Grid grid(study, study.sweep);
  const nlohmann::json j = SweepJson(study, grid, options, result);
  EXPECT_EQ(j["complete"], false);
  EXPECT_EQ(j["nodes_not_run"].get<std::uint64_t>(), 15u);
  EXPECT_TRUE(j["variants"][0]["success_rate"][0][0].is_null());
  EXPECT_TRUE(j["variants"][0]["most_failing"][0][0].is_null());
  EXPECT_EQ(j["variants"][0]["evaluated"][0][0], false);
  const std::string csv = SuccessMapsCsv(grid, result.maps);
  // controller,i,j,u0,z0,evaluated,samples,successes,success_rate,...,most_failing: all empty.
  EXPECT_NE(csv.find("\nGTC,0,0,-0.3,-0.03,0,0,0,,,,,,,,\n"), std::string::npos) << csv;
  EXPECT_EQ(csv.find(",none\n"), std::string::npos) << csv;
  const std::string text = SweepSummaryText(study, grid, options, result);
  EXPECT_NE(text.find("15 of 15 points not run"), std::string::npos) << text;
}

TEST(SweepInterruptTest, AnAdaptiveSweepStoppedAfterItsCoarseLevelKeepsOnlyThoseAsEvaluated) {
  const Study study = LoadSweepTestStudy("  axes: [{target: u0_mps, min: -0.3, max: 0.3, points: 9},\n"
                                         "         {target: z0_m, min: -0.03, max: 0.03, points: 5}]\n"
                                         "  refinement_levels: 2\n  seed_with_sensitivities: false\n");
  std::atomic<bool> stop{false};
  StopAfterFirstLevel progress(&stop);
  SweepOptions options;
  options.adaptive = true;
  options.control.stop = &stop;
  options.control.progress = &progress;
  SweepResult result;
  std::string error;
  ASSERT_TRUE(RunSweep(study, options, &result).ok());
  ASSERT_TRUE(result.interrupted);
  const Grid grid(study, study.sweep);
  std::size_t evaluated = 0;
  for (std::size_t n = 0; n < grid.node_count(); ++n) {
    const bool coarse = grid.I(n) % 4 == 0 && grid.J(n) % 4 == 0;
    EXPECT_EQ(result.evaluated[n], coarse) << n;
    evaluated += result.evaluated[n] ? 1 : 0;
    for (const SuccessMap& m : result.maps) {
      if (coarse) {
        EXPECT_TRUE(m.cells[n].evaluated);
        EXPECT_FALSE(std::isnan(m.cells[n].success_rate));
      } else if (!std::isnan(m.cells[n].success_rate)) {
        // Only a point of a settled coarse square may be filled in, and it says so.
        EXPECT_FALSE(m.cells[n].evaluated);
        EXPECT_NE(m.cells[n].most_failing, "");
      }
    }
  }
  EXPECT_EQ(evaluated, 6u);  // (0, 4, 8) x (0, 4)
  EXPECT_EQ(result.nodes_evaluated, 6u);
}

// The sensitivities are with respect to perturbations: a grid over a controller option refines by the
// plain rule, says so, and still finds the uniform grid's boundary.
TEST(SweepTest, ControllerOptionAxisRefinesByThePlainRuleWithANotice) {
  const Study study = LoadSweepTestStudy(
      "  axes:\n    - {target: controllers.Mod.position_gain_Npm, min: 1, max: 17, points: 9}\n"
      "    - {target: u0_mps, min: -0.3, max: 0.3, points: 9}\n  refinement_levels: 2\n");
  ASSERT_TRUE(study.sweep.seed_with_sensitivities);
  const Pair p = RunBoth(study);
  EXPECT_FALSE(p.adaptive.seeded);
  EXPECT_NE(p.adaptive.seed_notice.find("controllers.Mod.position_gain_Npm is a controller option; the refinement "
                                        "uses the plain rule"),
            std::string::npos)
      << p.adaptive.seed_notice;
  EXPECT_TRUE(p.uniform.seed_notice.empty());  // a uniform sweep does not refine
  ExpectSameBoundary(p);
  const Grid grid(study, study.sweep);
  const nlohmann::json j = SweepJson(study, grid, SweepOptions{.adaptive = true}, p.adaptive);
  EXPECT_EQ(j["axes"][0]["target"], "controllers.Mod.position_gain_Npm");
  EXPECT_EQ(j["axes"][0]["configured_value"], 5.875);
  EXPECT_EQ(j["axes"][0]["controller"], "Mod");
  EXPECT_FALSE(j["axes"][1].contains("configured_value"));
  EXPECT_EQ(j["sensitivity_seed_notice"], p.adaptive.seed_notice);
}

}  // namespace
}  // namespace perch
