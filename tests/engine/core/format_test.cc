// Tests for engine/core/format.h: shortest round-trip decimals and the Ceres wording.
#include "engine/core/format.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

namespace perch {
namespace {

TEST(FormatTest, ShortestDecimalThatRoundTrips) {
  EXPECT_EQ(FormatDouble(0.1), "0.1");
  EXPECT_EQ(FormatDouble(1e-8), "1e-08");
  EXPECT_EQ(FormatDouble(-1.0), "-1");
  EXPECT_EQ(FormatDouble(3.0), "3");
  EXPECT_EQ(FormatDouble(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(FormatDouble(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(FormatDouble(-std::numeric_limits<double>::infinity()), "-inf");
  for (const double v : {1.0 / 3.0, std::nextafter(1.0, 2.0), 6.02214076e23, -4.9e-324, 0.40167829821300001}) {
    const std::string text = FormatDouble(v);
    double parsed = 0.0;
    std::from_chars(text.data(), text.data() + text.size(), parsed);
    EXPECT_EQ(parsed, v) << text;  // bit for bit
  }
}

TEST(FormatTest, ViolatedConstraintUsesTheCeresWording) {
  EXPECT_EQ(ViolatedConstraint("vehicle.mass_kg", -1.0, "mass_kg > 0"),
            "vehicle.mass_kg = -1. Violated constraint: mass_kg > 0");
}

}  // namespace
}  // namespace perch
