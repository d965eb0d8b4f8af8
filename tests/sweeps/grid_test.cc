// Grids (sweeps/grid.h): node values, inner draws shared by every point, and evaluation that does
// not depend on the thread count or on which other points ran.
#include "sweeps/grid.h"

#include <gtest/gtest.h>

#include "tests/sweeps/sweep_test_study.h"

namespace perch {
namespace {

constexpr const char* kSweep =
    "  axes:\n    - {target: u0_mps, min: -0.1, max: 0.1, points: 5}\n    - {target: z0_m, min: -0.1, max: 0.1, "
    "points: 3}\n  inner_samples: 4\n  refinement_levels: 1\n";

TEST(GridTest, NodesCarryTheAxisValuesAndTheInnerDraws) {
  const Study study = LoadSweepTestStudy(kSweep);
  const Grid grid(study, study.sweep);
  EXPECT_EQ(grid.dimensions(), 2);
  EXPECT_EQ(grid.node_count(), 15u);
  EXPECT_EQ(grid.samples_per_node(), 4u);
  ASSERT_EQ(grid.inner_targets().size(), 1u);
  EXPECT_EQ(grid.inner_targets()[0], PerturbationTarget::kW0);
  const std::size_t node = grid.Node(4, 1);
  EXPECT_EQ(grid.I(node), 4);
  EXPECT_EQ(grid.J(node), 1);
  const Perturbation p = grid.Draw(node, 2);
  EXPECT_EQ(p[static_cast<std::size_t>(PerturbationTarget::kU0)], 0.1);
  EXPECT_EQ(p[static_cast<std::size_t>(PerturbationTarget::kZ0)], 0.0);
  // Common random numbers: inner sample 2 draws the same W0 at every point, inside its range.
  const double w = p[static_cast<std::size_t>(PerturbationTarget::kW0)];
  EXPECT_EQ(grid.Draw(grid.Node(0, 0), 2)[static_cast<std::size_t>(PerturbationTarget::kW0)], w);
  EXPECT_NE(grid.Draw(node, 3)[static_cast<std::size_t>(PerturbationTarget::kW0)], w);
  EXPECT_LE(std::abs(w), 0.05);
}

TEST(GridTest, DeterministicPointsLeaveOtherTargetsAtZero) {
  const Study study = LoadSweepTestStudy("  axes: [{target: u0_mps, min: -0.1, max: 0.1, points: 3}]\n  refinement_levels: 1\n");
  const Grid grid(study, study.sweep);
  EXPECT_EQ(grid.dimensions(), 1);
  EXPECT_EQ(grid.samples_per_node(), 1u);
  EXPECT_FALSE(grid.inner_monte_carlo());
  Perturbation expected{};
  expected[static_cast<std::size_t>(PerturbationTarget::kU0)] = -0.1;
  EXPECT_EQ(grid.Draw(grid.Node(0, 0), 0), expected);
}

TEST(GridTest, EvaluationIsIndependentOfThreadsAndOfOtherNodes) {
  const Study study = LoadSweepTestStudy(kSweep);
  const Grid grid(study, study.sweep);
  GridEvaluationOptions one;
  one.threads = 1;
  GridEvaluationOptions two = one;
  two.threads = 2;
  std::vector<std::size_t> all;
  for (std::size_t n = 0; n < grid.node_count(); ++n) all.push_back(n);
  std::vector<CellStats> a, b, c;
  EXPECT_EQ(EvaluateNodes(study, grid, all, one, &a).runs, 60u);
  EvaluateNodes(study, grid, all, two, &b);
  EvaluateNodes(study, grid, {7, 3}, two, &c);  // a subset, in another order
  ASSERT_EQ(a.size(), 30u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].successes, b[i].successes);
    EXPECT_EQ(a[i].contact_u_mps, b[i].contact_u_mps);  // bit for bit
  }
  for (std::size_t node : {3, 7}) {
    for (std::size_t k = 0; k < 2; ++k) {
      EXPECT_EQ(c[node * 2 + k].samples, 4);
      EXPECT_EQ(c[node * 2 + k].contact_u_mps, a[node * 2 + k].contact_u_mps);
      EXPECT_EQ(c[node * 2 + k].contact_abs_w_mps, a[node * 2 + k].contact_abs_w_mps);
    }
  }
  EXPECT_EQ(c[0].samples, 0);  // not asked for
}

// Regression: a point's runs were numbered by their place in the batch that evaluated them, and that
// number selects a discrete flight computer's sensor noise, so a point evaluated in a later batch
// (an adaptive level) got other noise, other bits and another records.csv sample than in a uniform
// sweep. Now the number is the point's (Grid::RunIndex), and replay maps it back (PointOf).
TEST(GridTest, RunsAreNumberedByPointSoNoiseDoesNotDependOnWhichPointsRan) {
  std::string yaml = SweepTestYaml(kSweep);
  yaml.insert(yaml.find("monte_carlo:"), "flight_computer: {rate_hz: 500, noise: {x_m: 0.002, u_mps: 0.02}}\n");
  Study study;
  std::string error;
  ASSERT_TRUE(LoadStudyFromText(yaml, "sweep_test.yaml", &study, &error)) << error;
  const Grid grid(study, study.sweep);
  std::vector<std::size_t> all;
  for (std::size_t n = 0; n < grid.node_count(); ++n) all.push_back(n);
  GridEvaluationOptions options;
  options.threads = 2;
  std::vector<std::uint64_t> numbered;
  options.on_block = [&](std::uint64_t first, std::span<const Perturbation> p, std::span<const RunResult>) {
    for (std::size_t j = 0; j < p.size(); ++j) numbered.push_back(first + j);
    return true;
  };
  std::vector<CellStats> a, c;
  EvaluateNodes(study, grid, all, options, &a);
  numbered.clear();
  EvaluateNodes(study, grid, {3, 7}, options, &c);
  EXPECT_EQ(numbered, (std::vector<std::uint64_t>{12, 13, 14, 15, 28, 29, 30, 31}));
  for (std::size_t node : {3, 7}) {
    for (std::size_t k = 0; k < 2; ++k) EXPECT_EQ(c[node * 2 + k].contact_u_mps, a[node * 2 + k].contact_u_mps);
  }
  std::size_t node = 0;
  std::uint64_t inner = 0;
  ASSERT_TRUE(grid.PointOf(grid.RunIndex(11, 3), &node, &inner));
  EXPECT_EQ(node, 11u);
  EXPECT_EQ(inner, 3u);
  EXPECT_FALSE(grid.PointOf(grid.node_count() * grid.samples_per_node(), &node, &inner));
}

}  // namespace
}  // namespace perch
