// Grids (sweeps/grid.h): node values, inner draws shared by every point, and evaluation that does
// not depend on the thread count or on which other points ran.
#include "sweeps/grid.h"

#include <cmath>

#include <gtest/gtest.h>

#include "sweeps/success_map.h"
#include "tests/sweeps/sweep_test_study.h"
#include "tests/status_testing.h"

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
  one.control.threads = 1;
  GridEvaluationOptions two = one;
  two.control.threads = 2;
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

// Regression: an invalid_sample (a dispersed plant that is not physical) counted as a failure in the
// sweep's rate, where perch mc keeps it out of every rate. Now each cell counts it apart.
TEST(GridTest, InvalidSamplesAreInNoRate) {
  constexpr const char* kSweepOf16 =
      "  axes:\n    - {target: u0_mps, min: -0.1, max: 0.1, points: 5}\n  inner_samples: 16\n  refinement_levels: 1\n";
  Study study;
  ASSERT_TRUE(IsOk(LoadStudyFromText(
      SweepTestYaml(kSweepOf16, "    w0_mps: !Uniform {min: -0.05, max: 0.05}\n    mass_kg: !Normal {mean: 0, stddev: 0.2}\n"),
      "sweep_test.yaml", &study)));
  const Grid grid(study, study.sweep);
  std::vector<std::size_t> all;
  for (std::size_t n = 0; n < grid.node_count(); ++n) all.push_back(n);
  GridEvaluationOptions options;
  options.control.threads = 2;
  std::vector<CellStats> cells;
  EvaluateNodes(study, grid, all, options, &cells);
  std::int64_t invalid = 0;
  for (const CellStats& c : cells) {
    EXPECT_EQ(c.samples + c.invalid, 16);  // inner_samples
    EXPECT_LE(c.successes + c.no_contact, c.samples);
    invalid += c.invalid;
    const MapCell cell = SummarizeCell(c);
    if (c.samples > 0) {
      EXPECT_EQ(cell.success_rate, static_cast<double>(c.successes) / static_cast<double>(c.samples));
    } else {
      EXPECT_TRUE(std::isnan(cell.success_rate));
      EXPECT_EQ(cell.most_failing, "invalid_sample");
    }
  }
  // P(mass <= 0) = P(Z < -0.235 / 0.2) = 0.12 per draw: of the 16 inner draws (the same at every
  // point) some are invalid.
  EXPECT_GT(invalid, 0);
  CellStats none;
  none.invalid = 4;
  const MapCell empty = SummarizeCell(none);
  EXPECT_TRUE(std::isnan(empty.success_rate));
  EXPECT_EQ(empty.most_failing, "invalid_sample");
}

// Regression: a point's runs were numbered by their place in the batch that evaluated them, and that
// number selects a discrete flight computer's sensor noise, so a point evaluated in a later batch
// (an adaptive level) got other noise, other bits and another records.csv sample than in a uniform
// sweep. Now the number is the point's (Grid::RunIndex), and replay maps it back (PointOf).
TEST(GridTest, RunsAreNumberedByPointSoNoiseDoesNotDependOnWhichPointsRan) {
  std::string yaml = SweepTestYaml(kSweep);
  yaml.insert(yaml.find("monte_carlo:"), "flight_computer: {rate_hz: 500, noise: {x_m: 0.002, u_mps: 0.02}}\n");
  Study study;
  ASSERT_TRUE(IsOk(LoadStudyFromText(yaml, "sweep_test.yaml", &study)));
  const Grid grid(study, study.sweep);
  std::vector<std::size_t> all;
  for (std::size_t n = 0; n < grid.node_count(); ++n) all.push_back(n);
  GridEvaluationOptions options;
  options.control.threads = 2;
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

// ---- An axis over a controller option: only that variant changes ----

std::vector<std::size_t> AllNodes(const Grid& grid) {
  std::vector<std::size_t> all;
  for (std::size_t n = 0; n < grid.node_count(); ++n) all.push_back(n);
  return all;
}

void ExpectSameCell(const CellStats& a, const CellStats& b, const std::string& where) {
  EXPECT_EQ(a.samples, b.samples) << where;
  EXPECT_EQ(a.successes, b.successes) << where;
  EXPECT_EQ(a.no_contact, b.no_contact) << where;
  EXPECT_EQ(a.criterion_failures, b.criterion_failures) << where;
  EXPECT_EQ(a.contact_u_mps, b.contact_u_mps) << where;  // bit for bit
  EXPECT_EQ(a.contact_abs_w_mps, b.contact_abs_w_mps) << where;
}

// Mod's k_p over {3.875, 5.875, 7.875} (5.875 is its configured value, exactly the middle point) times
// u0, against the 1-D sweep over u0 alone: GTC is bit-identical at every k_p, Mod at its own k_p is
// bit-identical too (the rebuilt controller is the configured one), and Mod changes with k_p.
TEST(GridTest, ControllerOptionAxisChangesOnlyThatVariant) {
  const std::string u0 = "    - {target: u0_mps, min: -0.15, max: 0.15, points: 5}\n";
  const Study gains = LoadSweepTestStudy("  axes:\n    - {target: controllers.Mod.position_gain_Npm, min: 3.875, max: "
                                         "7.875, points: 3}\n" + u0 + "  inner_samples: 6\n  refinement_levels: 1\n");
  const Study plain = LoadSweepTestStudy("  axes:\n" + u0 + "  inner_samples: 6\n  refinement_levels: 1\n");
  const Grid g(gains, gains.sweep), p(plain, plain.sweep);
  ASSERT_TRUE(g.sets_controller_options());
  ASSERT_FALSE(p.sets_controller_options());
  EXPECT_EQ(g.axes()[0].Value(1), 5.875);
  EXPECT_EQ(g.RecordColumns(), p.RecordColumns());  // the gain is no perturbation column
  GridEvaluationOptions options;
  options.control.threads = 2;
  std::vector<CellStats> a, b;
  EvaluateNodes(gains, g, AllNodes(g), options, &a);
  EvaluateNodes(plain, p, AllNodes(p), options, &b);
  const std::size_t gtc = 0, mod = 1;
  bool mod_changes = false;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 5; ++j) {
      const std::size_t n = g.Node(i, j), m = p.Node(j, 0);
      EXPECT_EQ(g.Draw(n, 2), p.Draw(m, 2));  // the same perturbations
      ExpectSameCell(a[n * 2 + gtc], b[m * 2 + gtc], "GTC at k_p index " + std::to_string(i));
      if (i == 1) ExpectSameCell(a[n * 2 + mod], b[m * 2 + mod], "Mod at its own k_p");
      mod_changes = mod_changes || a[g.Node(0, j) * 2 + mod].contact_u_mps != a[g.Node(2, j) * 2 + mod].contact_u_mps;
    }
  }
  EXPECT_TRUE(mod_changes) << "Mod's contacts must depend on its k_p";
  EXPECT_EQ(g.ControllersAt(g.Node(0, 0))[gtc].controller, gains.controllers[gtc].controller);  // not rebuilt
  EXPECT_NE(g.ControllersAt(g.Node(0, 0))[mod].controller, g.ControllersAt(g.Node(2, 0))[mod].controller);
  EXPECT_EQ(g.ControllersAt(g.Node(0, 0))[mod].controller, g.ControllersAt(g.Node(0, 4))[mod].controller);
}

TEST(GridTest, ControllerOptionGridIsIndependentOfThreads) {
  const Study study = LoadSweepTestStudy(
      "  axes:\n    - {target: controllers.Mod.position_gain_Npm, min: 3, max: 9, points: 3}\n"
      "    - {target: controllers.Mod.pitch_gain_Nmprad, min: 0.2, max: 0.6, points: 3}\n  inner_samples: 3\n"
      "  refinement_levels: 1\n");
  const Grid grid(study, study.sweep);
  GridEvaluationOptions one, two;
  one.control.threads = 1;
  two.control.threads = 2;
  std::vector<CellStats> a, b;
  EvaluateNodes(study, grid, AllNodes(grid), one, &a);
  EvaluateNodes(study, grid, AllNodes(grid), two, &b);
  ASSERT_EQ(a.size(), 18u);
  for (std::size_t i = 0; i < a.size(); ++i) ExpectSameCell(a[i], b[i], "cell " + std::to_string(i));
  // Both axes set Mod's options: nine distinct Mods, one per point.
  EXPECT_NE(grid.ControllersAt(grid.Node(1, 0))[1].controller, grid.ControllersAt(grid.Node(1, 2))[1].controller);
}

}  // namespace
}  // namespace perch
