// The sweep's memory bound (sweeps/sweep_memory.h, issue 25 item 4): a grid whose estimate does
// not fit a stated budget is refused before anything runs, with the estimate in the message; and
// what a finished sweep keeps per grid point stays within the documented bytes.
#include "sweeps/sweep_memory.h"

#include <atomic>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sweeps/sweep.h"
#include "tests/sweeps/sweep_test_study.h"

namespace perch {
namespace {

using ::testing::HasSubstr;

TEST(SweepMemoryTest, AGridTooLargeForTheBudgetIsRefusedWithItsEstimate) {
  const Study study = LoadSweepTestStudy("  axes: [{target: u0_mps, min: -0.3, max: 0.3, points: 4097},\n"
                                         "         {target: z0_m, min: -0.03, max: 0.03, points: 4097}]\n");
  const std::uint64_t estimate = EstimateSweepBytes(study);
  EXPECT_EQ(estimate, kSweepFixedBytes + std::uint64_t{4097} * 4097 *
                                             (kSweepBytesPerPoint + 2 * kSweepBytesPerPointAndController));
  const Status refused = CheckSweepMemory(study, std::uint64_t{1} << 30);  // a 1 GiB budget
  EXPECT_EQ(refused.code, StatusCode::kBadInput);
  EXPECT_THAT(refused.message, HasSubstr("4097 x 4097 with 2 controllers"));
  EXPECT_THAT(refused.message, HasSubstr("(" + std::to_string(estimate) + " bytes)"));
  EXPECT_THAT(refused.message, HasSubstr("memory budget of 1.0 GiB (1073741824 bytes)"));
  EXPECT_TRUE(CheckSweepMemory(study, estimate).ok());
  // RunSweep refuses it the same way before it builds anything.
  SweepOptions options;
  options.memory_budget_bytes = std::uint64_t{1} << 30;
  SweepResult result;
  const Status run = RunSweep(study, options, &result);
  EXPECT_EQ(run.code, StatusCode::kBadInput);
  EXPECT_EQ(run.message, refused.message);
  EXPECT_EQ(result.samples, 0u);
}

TEST(SweepMemoryTest, InnerSamplesCountForThePointInFlight) {
  const Study study = LoadSweepTestStudy("  axes: [{target: u0_mps, min: -0.3, max: 0.3, points: 5}]\n"
                                         "  inner_samples: 16777216\n");
  EXPECT_GE(EstimateSweepBytes(study), std::uint64_t{16777216} * 2 * kSweepBytesPerInnerSample);
  EXPECT_EQ(CheckSweepMemory(study, std::uint64_t{256} << 20).code, StatusCode::kBadInput);
}

// A stop raised before the grid's cells are laid out (2^18 points at a time) on a grid above
// kInterruptedMapPointLimit points ends the sweep with no cell touched: nothing ran, every point is not run, and the files
// of a grid that large leave the maps out (MapsLeftOut).
TEST(SweepMemoryTest, AStopWhileTheCellsAreLaidOutLeavesThemEmpty) {
  const Study study = LoadSweepTestStudy("  axes: [{target: u0_mps, min: -0.3, max: 0.3, points: 1025},\n"
                                         "         {target: z0_m, min: -0.03, max: 0.03, points: 1025}]\n");
  std::atomic<bool> stop{true};
  SweepOptions options;
  options.control.stop = &stop;
  SweepResult result;
  ASSERT_TRUE(RunSweep(study, options, &result).ok());
  EXPECT_TRUE(result.interrupted);
  EXPECT_EQ(result.samples, 0u);
  ASSERT_EQ(result.maps.size(), 2u);
  EXPECT_TRUE(result.maps[0].cells.empty());
  EXPECT_TRUE(result.maps[0].contour.empty());
  const Grid grid(study, study.sweep);
  EXPECT_TRUE(MapsLeftOut(grid, result));
  const nlohmann::json j = SweepJson(study, grid, options, result);
  EXPECT_EQ(j["nodes_not_run"].get<std::uint64_t>(), 1025u * 1025u);
  EXPECT_TRUE(j.contains("maps_left_out"));
  EXPECT_FALSE(j["variants"][0].contains("success_rate"));
  EXPECT_NE(SweepSummaryText(study, grid, options, result).find("1050625 of 1050625 points not run"),
            std::string::npos);
}

// The bytes a finished sweep's maps hold: each cell (its most_failing beyond the string's own
// buffer included) and each boundary segment, by capacity, not by count.
std::uint64_t MapBytes(const SuccessMap& m) {
  std::uint64_t bytes = m.cells.capacity() * sizeof(MapCell) + m.contour.capacity() * sizeof(ContourSegment) +
                        m.crossings.capacity() * sizeof(double);
  for (const MapCell& c : m.cells) bytes += c.most_failing.capacity() > 15 ? c.most_failing.capacity() + 1 : 0;
  return bytes;
}

TEST(SweepMemoryTest, WhatASweepKeepsPerPointStaysWithinTheDocumentedBound) {
  for (const char* inner : {"0", "8"}) {
    const Study study = LoadSweepTestStudy("  axes: [{target: u0_mps, min: -0.3, max: 0.3, points: 17},\n"
                                           "         {target: z0_m, min: -0.03, max: 0.03, points: 17}]\n"
                                           "  inner_samples: " + std::string(inner) + "\n");
    for (bool adaptive : {false, true}) {
      SweepOptions options;
      options.adaptive = adaptive;
      SweepResult result;
      ASSERT_TRUE(RunSweep(study, options, &result).ok());
      std::uint64_t bytes = result.evaluated.capacity() / 8 + 1;
      for (const SuccessMap& m : result.maps) bytes += MapBytes(m);
      const std::uint64_t points = 17 * 17;
      EXPECT_LE(bytes, points * (kSweepBytesPerPoint + study.controllers.size() * kSweepBytesPerPointAndController))
          << "inner_samples " << inner << (adaptive ? " adaptive" : " uniform");
      // A cell, its rate in the boundary's input and two boundary segments (a saddle's worst case).
      EXPECT_LE(sizeof(MapCell) + sizeof(double) + 2 * sizeof(ContourSegment), kSweepBytesPerPointAndController);
    }
  }
}

}  // namespace
}  // namespace perch
