// sweep.json and sweep_cells.csv written row by row (sweeps/sweep_files.h) hold exactly the bytes
// of the whole-grid forms (SweepJson(...).dump(1), SuccessMapsCsv), in 2-D and 1-D, adaptive with
// a seed and uniform.
#include "sweeps/sweep_files.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/sweeps/sweep_test_study.h"

namespace perch {
namespace {

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void ExpectSameBytes(const std::string& sweep, bool adaptive) {
  const Study study = LoadSweepTestStudy(sweep);
  SweepOptions options;
  options.adaptive = adaptive;
  SweepResult result;
  ASSERT_TRUE(RunSweep(study, options, &result).ok());
  const Grid grid(study, study.sweep);
  const std::string dir = ::testing::TempDir();
  const std::string json = dir + "/sweep_files_test.json", csv = dir + "/sweep_files_test.csv";
  ASSERT_TRUE(WriteSweepJson(json, study, grid, options, result).ok());
  ASSERT_TRUE(WriteSweepCellsCsv(csv, grid, result.maps).ok());
  EXPECT_EQ(Slurp(json), SweepJson(study, grid, options, result).dump(1) + "\n") << sweep;
  EXPECT_EQ(Slurp(csv), SuccessMapsCsv(grid, result.maps)) << sweep;
  std::filesystem::remove(json);
  std::filesystem::remove(csv);
}

TEST(SweepFilesTest, RowByRowIsTheWholeGridsBytesIn2d) {
  const std::string axes = "  axes: [{target: u0_mps, min: -0.3, max: 0.3, points: 9},\n"
                           "         {target: z0_m, min: -0.03, max: 0.03, points: 5}]\n";
  ExpectSameBytes(axes, false);
  ExpectSameBytes(axes, true);
  ExpectSameBytes(axes + "  inner_samples: 4\n", true);
}

TEST(SweepFilesTest, RowByRowIsTheWholeGridsBytesIn1d) {
  const std::string axes = "  axes: [{target: u0_mps, min: -0.3, max: 0.3, points: 9}]\n";
  ExpectSameBytes(axes, false);
  ExpectSameBytes(axes, true);
}

}  // namespace
}  // namespace perch
