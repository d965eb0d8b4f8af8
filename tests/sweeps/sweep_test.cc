// Sweeps (sweeps/sweep.h): an adaptive sweep finds the same success boundary as the uniform grid
// of the same resolution with fewer runs, on small grids in 2-D and 1-D, deterministic and with an
// inner Monte Carlo. (The full-size comparison is `perch sweep configs/sweep_u0_z0.yaml` with and
// without --adaptive; README "Sweeps" gives the numbers.)
#include "sweeps/sweep.h"

#include <gtest/gtest.h>

#include "tests/sweeps/sweep_test_study.h"

namespace perch {
namespace {

struct Pair {
  SweepResult uniform, adaptive;
};

Pair RunBoth(const Study& study) {
  Pair p;
  std::string error;
  SweepOptions options;
  options.quiet = true;
  EXPECT_TRUE(RunSweep(study, options, &p.uniform, &error)) << error;
  options.adaptive = true;
  EXPECT_TRUE(RunSweep(study, options, &p.adaptive, &error)) << error;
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
      if (a.cells[n].evaluated) EXPECT_EQ(a.cells[n].success_rate, u.cells[n].success_rate);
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

TEST(SweepTest, JsonCarriesRunCountsAndMaps) {
  const Study study = LoadSweepTestStudy("  axes: [{target: u0_mps, min: -0.3, max: 0.3, points: 9}]\n");
  SweepOptions options;
  options.quiet = true;
  options.adaptive = true;
  SweepResult result;
  std::string error;
  ASSERT_TRUE(RunSweep(study, options, &result, &error)) << error;
  const Grid grid(study, study.sweep);
  const nlohmann::json j = SweepJson(study, grid, options, result);
  EXPECT_EQ(j["mode"], "adaptive");
  EXPECT_EQ(j["uniform_runs"].get<std::uint64_t>(), 18u);
  EXPECT_EQ(j["runs"].get<std::uint64_t>(), result.samples * 2);
  EXPECT_EQ(j["variants"].size(), 2u);
  EXPECT_EQ(j["variants"][0]["success_rate"].size(), 9u);
  EXPECT_TRUE(j["variants"][0].contains("crossings_50"));
}

}  // namespace
}  // namespace perch
