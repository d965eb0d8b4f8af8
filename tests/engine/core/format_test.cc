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

// One rule for zero (issue 25 item 13): -0 is read as 0 and a zero of either sign prints "0", so a
// study's -0.0 is echoed as 0 by validate, the resolved study and every message alike.
TEST(FormatTest, NegativeZeroIsReadAndPrintedAsZero) {
  EXPECT_EQ(FormatDouble(-0.0), "0");
  EXPECT_EQ(FormatDouble(0.0), "0");
  for (const char* text : {"-0", "-0.0", "-0e5", "-0.000"}) {
    double value = 1.0;
    std::string why;
    ASSERT_TRUE(ParseNumber(text, &value, &why)) << text;
    EXPECT_EQ(value, 0.0) << text;
    EXPECT_FALSE(std::signbit(value)) << text;
  }
}

// A p-value that underflowed (or lost its digits) prints its log10, never "0".
TEST(FormatTest, PValueTextShowsLog10BelowTheDoubleRange) {
  EXPECT_EQ(PValueText(0.0, -412.34), "p < 1e-300 (log10 p = -412.3)");
  EXPECT_EQ(PValueText(4.9e-324, -323.3), "p < 1e-300 (log10 p = -323.3)");
  EXPECT_EQ(PValueText(0.0123456, -1.9085), "p = 0.01235");
  EXPECT_EQ(PValueText(2e-300, -299.7, "%.3g"), "p = 2e-300");
  EXPECT_EQ(PValueText(1.0, 0.0), "p = 1");
}

TEST(FormatTest, ViolatedConstraintUsesTheCeresWording) {
  EXPECT_EQ(ViolatedConstraint("vehicle.mass_kg", -1.0, "mass_kg > 0"),
            "vehicle.mass_kg = -1. Violated constraint: mass_kg > 0");
}

// One parser for every number a user writes (YAML, cases files, options): decimal, whole text.
TEST(ParseNumberTest, FiniteDecimalsOnlyWithTheReasonOtherwise) {
  double v = 7.0;
  std::string why;
  EXPECT_TRUE(ParseNumber("+1.5e3", &v, &why));
  EXPECT_EQ(v, 1500.0);
  EXPECT_TRUE(ParseNumber("1e-310", &v, &why));  // subnormal, still representable
  EXPECT_FALSE(ParseNumber("1e-400", &v, &why));
  EXPECT_NE(why.find("underflows"), std::string::npos) << why;
  EXPECT_FALSE(ParseNumber("-1e400", &v, &why));
  EXPECT_NE(why.find("overflows"), std::string::npos) << why;
  for (const char* text : {"nan", "-.inf", "Infinity"}) {
    EXPECT_FALSE(ParseNumber(text, &v, &why)) << text;
    EXPECT_EQ(why, "Violated constraint: a finite number") << text;
  }
  for (const char* text : {"", "1,5", "0x10", "++1", "1e", " 1"}) {
    EXPECT_FALSE(ParseNumber(text, &v, &why)) << text;
    EXPECT_EQ(why, "Expected a number") << text;
  }
  EXPECT_EQ(v, 1e-310);  // untouched by the failures
}

TEST(ParseIntegerTest, DecimalLikeYamlNeverOctalOrHex) {
  std::int64_t v = 0;
  std::string why;
  EXPECT_TRUE(ParseInteger("010", &v, &why));
  EXPECT_EQ(v, 10);
  EXPECT_TRUE(ParseInteger("9223372036854775807", &v, &why));
  EXPECT_EQ(v, INT64_MAX);
  EXPECT_TRUE(ParseInteger("-9223372036854775808", &v, &why));
  EXPECT_EQ(v, INT64_MIN);
  EXPECT_FALSE(ParseInteger("9223372036854775808", &v, &why));
  EXPECT_NE(why.find("outside the 64-bit range"), std::string::npos) << why;
  for (const char* text : {"1e4", "0x10", "1.0", "", "-", "12abc"}) {
    EXPECT_FALSE(ParseInteger(text, &v, &why)) << text;
    EXPECT_EQ(why, "Expected an integer") << text;
  }
}

TEST(ParseUnsignedTest, TheWholeUint64Range) {
  std::uint64_t v = 0;
  std::string why;
  EXPECT_TRUE(ParseUnsigned("18446744073709551615", &v, &why));
  EXPECT_EQ(v, UINT64_MAX);
  EXPECT_TRUE(ParseUnsigned("9223372036854775808", &v, &why));  // 2^63: once clamped to 2^63 - 1
  EXPECT_EQ(v, std::uint64_t{1} << 63);
  EXPECT_FALSE(ParseUnsigned("18446744073709551616", &v, &why));
  EXPECT_NE(why.find("2^64 - 1"), std::string::npos) << why;
  EXPECT_FALSE(ParseUnsigned("-1", &v, &why));
  EXPECT_NE(why.find("0 <= value"), std::string::npos) << why;
  EXPECT_FALSE(ParseUnsigned("1e4", &v, &why));
  EXPECT_EQ(why, "Expected an integer");
}

}  // namespace
}  // namespace perch
