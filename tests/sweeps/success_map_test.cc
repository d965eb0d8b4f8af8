// Success maps (sweeps/success_map.h): the 50 % boundary by marching squares against closed forms,
// the saddle rule, 1-D crossings, and the per-cell statistics.
#include "sweeps/success_map.h"

#include <cmath>

#include <gtest/gtest.h>

namespace perch {
namespace {

std::vector<double> Linspace(double a, double b, int n) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(a + (b - a) * i / (n - 1));
  return v;
}

TEST(MarchingSquaresTest, LinearFieldContourIsExactLine) {
  // Linear interpolation of a linear field is exact: every end lies on x + 2 y = 0.3.
  const auto xs = Linspace(-1, 1, 11), ys = Linspace(-1, 1, 7);
  std::vector<double> v;
  for (double x : xs) for (double y : ys) v.push_back(x + 2 * y);
  const auto segments = MarchingSquares(xs, ys, v, 0.3);
  ASSERT_FALSE(segments.empty());
  for (const ContourSegment& s : segments) {
    EXPECT_NEAR(s.a[0] + 2 * s.a[1], 0.3, 1e-12);
    EXPECT_NEAR(s.b[0] + 2 * s.b[1], 0.3, 1e-12);
  }
}

TEST(MarchingSquaresTest, CircleContourIsClosedAndNearTheCircle) {
  const auto xs = Linspace(-1, 1, 41), ys = Linspace(-1, 1, 41);
  std::vector<double> v;
  for (double x : xs) for (double y : ys) v.push_back(1.0 - (x * x + y * y) / (2 * 0.61 * 0.61));  // 0.5 at r = 0.61, between nodes
  const auto segments = MarchingSquares(xs, ys, v, 0.5);
  ASSERT_GT(segments.size(), 40u);
  double length = 0.0;
  for (const ContourSegment& s : segments) {
    for (const auto& p : {s.a, s.b}) EXPECT_NEAR(std::hypot(p[0], p[1]), 0.61, 0.61 * 0.01);
    length += std::hypot(s.a[0] - s.b[0], s.a[1] - s.b[1]);
  }
  EXPECT_NEAR(length, 2 * M_PI * 0.61, 0.02);  // a closed curve as long as the circle
  // Closed: every end point is shared by exactly two segments.
  for (const ContourSegment& s : segments) {
    for (const auto& p : {s.a, s.b}) {
      int shared = 0;
      for (const ContourSegment& o : segments) shared += (o.a == p) + (o.b == p);
      EXPECT_EQ(shared, 2);
    }
  }
}

TEST(MarchingSquaresTest, SaddleFollowsTheCellMean) {
  const std::vector<double> xs = {0, 1}, ys = {0, 1};
  // v(0,0) = 1, v(0,1) = 0, v(1,0) = 0, v(1,1) = 1: corners 0 and 2 high.
  const auto high_centre = MarchingSquares(xs, ys, {1, 0, 0, 1}, 0.5);  // mean 0.5 >= level: joined
  ASSERT_EQ(high_centre.size(), 2u);
  // The two segments cut off the low corners (1, 0) and (0, 1).
  for (const ContourSegment& s : high_centre) {
    const double cx = (s.a[0] + s.b[0]) / 2, cy = (s.a[1] + s.b[1]) / 2;
    EXPECT_TRUE((cx > 0.5 && cy < 0.5) || (cx < 0.5 && cy > 0.5)) << cx << " " << cy;
  }
  const auto low_centre = MarchingSquares(xs, ys, {0.6, 0, 0, 0.6}, 0.5);  // mean 0.3: separate
  ASSERT_EQ(low_centre.size(), 2u);
  for (const ContourSegment& s : low_centre) {
    const double cx = (s.a[0] + s.b[0]) / 2, cy = (s.a[1] + s.b[1]) / 2;
    EXPECT_TRUE((cx < 0.5 && cy < 0.5) || (cx > 0.5 && cy > 0.5)) << cx << " " << cy;
  }
}

TEST(LevelCrossingsTest, InterpolatesEachSignChange) {
  const auto c = LevelCrossings({0, 1, 2, 3}, {0, 1, 1, 0.25}, 0.5);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_DOUBLE_EQ(c[0], 0.5);
  EXPECT_DOUBLE_EQ(c[1], 2 + 0.5 / 0.75);
}

TEST(SummarizeCellTest, RatesQuantilesAndMostFailing) {
  CellStats s;
  s.samples = 10;
  s.successes = 7;
  s.no_contact = 1;
  s.criterion_failures[static_cast<std::size_t>(Criterion::kHeight)] = 2;
  s.criterion_failures[static_cast<std::size_t>(Criterion::kPitch)] = 2;
  for (int i = 0; i < 9; ++i) {
    s.contact_u_mps.push_back(1.0 - 0.1 * i);  // 1.0 ... 0.2, unsorted on purpose
    s.contact_abs_w_mps.push_back(0.01 * i);
  }
  const MapCell c = SummarizeCell(s);
  EXPECT_TRUE(c.evaluated);
  EXPECT_DOUBLE_EQ(c.success_rate, 0.7);
  EXPECT_DOUBLE_EQ(c.median_u_mps, 0.6);
  EXPECT_NEAR(c.p95_u_mps, 0.2 + 0.8 * 0.95, 1e-12);  // type 7 on 9 equally spaced values
  EXPECT_DOUBLE_EQ(c.median_abs_w_mps, 0.04);
  EXPECT_LT(c.wilson_lower, 0.7);
  EXPECT_GT(c.wilson_upper, 0.7);
  EXPECT_EQ(c.most_failing, "pitch");  // tie with height: the first in criterion order
  s.no_contact = 3;
  EXPECT_EQ(SummarizeCell(s).most_failing, "no_contact");
  CellStats all_good;
  all_good.samples = all_good.successes = 4;
  EXPECT_EQ(SummarizeCell(all_good).most_failing, "none");
  EXPECT_TRUE(std::isnan(SummarizeCell(all_good).median_u_mps));  // no contact values given
}

}  // namespace
}  // namespace perch
