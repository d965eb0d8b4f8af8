// Tests for engine/sampling/distribution.h: quantiles against closed forms and a 50-digit reference,
// moments against quadrature, each rejected input and its message, text round trips.
#include "engine/sampling/distribution.h"

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <boost/math/distributions/normal.hpp>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/multiprecision/cpp_bin_float.hpp>
#include <gtest/gtest.h>

#include "tests/status_testing.h"

namespace perch {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// Phi^{-1}(0.975) to 16 digits (e.g. Abramowitz & Stegun 26.2; 1.95996398454005423552...).
constexpr double kZ975 = 1.959963984540054;
// Phi(1) = 0.84134474606854292578...
constexpr double kPhiOne = 0.8413447460685429;

TEST(DistributionKindTest, ToStringFromStringRoundTrip) {
  for (const DistributionKind kind :
       {DistributionKind::kFixed, DistributionKind::kUniform, DistributionKind::kNormal,
        DistributionKind::kTruncatedNormal}) {
    DistributionKind parsed = DistributionKind::kFixed;
    ASSERT_TRUE(FromString(ToString(kind), &parsed)) << ToString(kind);
    EXPECT_EQ(parsed, kind);
  }
  EXPECT_EQ(ToString(DistributionKind::kTruncatedNormal), "truncated_normal");
}

TEST(DistributionKindTest, FromStringRejectsUnknownAndLeavesOutputUntouched) {
  DistributionKind kind = DistributionKind::kNormal;
  EXPECT_FALSE(FromString("gaussian", &kind));
  EXPECT_FALSE(FromString("Uniform", &kind));  // exact match only
  EXPECT_FALSE(FromString("", &kind));
  EXPECT_EQ(kind, DistributionKind::kNormal);
}

TEST(DistributionTest, FixedIgnoresU) {
  const Distribution d = Distribution::Fixed(2.5);
  EXPECT_TRUE(d.IsFixed());
  EXPECT_FALSE(Distribution::Uniform(0, 1).IsFixed());
  for (const double u : {1e-300, 0.3, 1.0 - 1e-16, 0.0, 1.0, kNan}) EXPECT_EQ(d.Quantile(u), 2.5);
  EXPECT_EQ(d.Mean(), 2.5);
  EXPECT_EQ(d.StdDev(), 0.0);
}

TEST(DistributionTest, UniformQuantileMatchesClosedForm) {
  const Distribution d = Distribution::Uniform(-0.3, 0.3);
  EXPECT_DOUBLE_EQ(d.Quantile(0.5), 0.0 + 0.0);
  EXPECT_NEAR(d.Quantile(0.25), -0.15, 1e-16);
  EXPECT_NEAR(d.Quantile(0.9), 0.24, 1e-16);
  const Distribution e = Distribution::Uniform(2.0, 5.0);
  EXPECT_NEAR(e.Quantile(0.1), 2.3, 4e-16);
  EXPECT_NEAR(e.Quantile(0.7), 4.1, 8e-16);
  // The largest u a sampler produces must not round past max.
  const double u_top = 1.0 - std::ldexp(1.0, -53);
  EXPECT_LE(d.Quantile(u_top), 0.3);
  EXPECT_LE(e.Quantile(u_top), 5.0);
  EXPECT_GE(e.Quantile(std::ldexp(1.0, -53)), 2.0);
  EXPECT_DOUBLE_EQ(e.Mean(), 3.5);
  EXPECT_DOUBLE_EQ(e.StdDev(), 3.0 / std::sqrt(12.0));
}

TEST(DistributionTest, NormalQuantileMatchesKnownValues) {
  const Distribution standard = Distribution::Normal(0.0, 1.0);
  EXPECT_NEAR(standard.Quantile(0.975), kZ975, 2e-15);
  EXPECT_NEAR(standard.Quantile(0.025), -kZ975, 2e-15);
  EXPECT_EQ(standard.Quantile(0.5), 0.0);
  EXPECT_NEAR(standard.Quantile(kPhiOne), 1.0, 1e-15);
  const Distribution shifted = Distribution::Normal(10.0, 2.0);
  EXPECT_NEAR(shifted.Quantile(0.975), 10.0 + 2.0 * kZ975, 4e-15);
  EXPECT_NEAR(shifted.Quantile(1.0 - kPhiOne), 8.0, 4e-15);
  EXPECT_EQ(shifted.Mean(), 10.0);
  EXPECT_EQ(shifted.StdDev(), 2.0);
  // Far tails stay finite (the samplers' extreme u is 2^-53).
  EXPECT_NEAR(standard.Quantile(1e-15), -7.941345326170997, 1e-13);
  EXPECT_TRUE(std::isfinite(standard.Quantile(std::ldexp(1.0, -53))));
  EXPECT_TRUE(std::isfinite(standard.Quantile(1.0 - std::ldexp(1.0, -53))));
}

TEST(DistributionTest, QuantileRejectsUOutsideOpenUnitInterval) {
  for (const Distribution& d :
       {Distribution::Uniform(0, 1), Distribution::Normal(0, 1),
        Distribution::TruncatedNormal(0, 1, -1, 1)}) {
    for (const double u : {0.0, 1.0, -0.1, 1.5, kNan}) {
      EXPECT_THROW(d.Quantile(u), std::domain_error) << d.ToString() << " u = " << u;
    }
  }
}

// Truncated normals chosen to exercise every branch: centred, both bounds in the upper tail,
// both in the lower tail, straddling 0 with one bound far out, mass near the 1e-12 limit,
// and a narrow interval.
std::vector<Distribution> TruncatedCases() {
  return {
      Distribution::TruncatedNormal(0.0, 1.0, -2.0, 2.0),
      Distribution::TruncatedNormal(0.0, 1.0, 5.0, 7.0),
      Distribution::TruncatedNormal(0.0, 1.0, -7.0, -5.0),
      Distribution::TruncatedNormal(0.0, 1.0, -1.0, 7.0),
      Distribution::TruncatedNormal(0.0, 1.0, -7.0, 1.0),
      Distribution::TruncatedNormal(3.0, 0.5, -10.0, 0.0),  // standardised [-26, -6]
      Distribution::TruncatedNormal(0.0, 1.0, 6.5, 7.0),    // mass 4e-11
      Distribution::TruncatedNormal(1.0, 2.0, 1.0, 1.01),   // width 0.005 stddev
      Distribution::TruncatedNormal(-0.2, 0.05, -0.1, 0.3), // mean outside [min, max]
      Distribution::TruncatedNormal(0.0, 1.0, 0.049, 0.1),  // just wider than the narrow branch
      Distribution::TruncatedNormal(0.0, 1.0, 6.5, 6.54),   // narrow and in the tail
      Distribution::TruncatedNormal(0.0, 1.0, 7.0, 8.0),    // mass 1.28e-12, at the limit
  };
}

// x = mean + stddev * Phi^{-1}(Phi(a) + u (Phi(b) - Phi(a))) in 50 significant digits, where
// the textbook formula has no cancellation problem left.
double ReferenceTruncatedQuantile(const Distribution& d, double u) {
  using Big = boost::multiprecision::cpp_bin_float_50;
  const boost::math::normal_distribution<Big> normal;
  const Big a = (Big(d.min) - d.mean) / d.stddev;
  const Big b = (Big(d.max) - d.mean) / d.stddev;
  const Big phi_a = boost::math::cdf(normal, a);
  const Big phi_b = boost::math::cdf(normal, b);
  const Big x = boost::math::quantile(normal, phi_a + Big(u) * (phi_b - phi_a));
  return static_cast<double>(Big(d.mean) + Big(d.stddev) * x);
}

TEST(DistributionTest, TruncatedNormalQuantileStaysInBoundsAndIsMonotone) {
  const std::vector<double> us = {std::ldexp(1.0, -53), 1e-15, 1e-10, 0.1, 0.5, 0.9,
                                  1.0 - 1e-10, 1.0 - 1e-15, 1.0 - std::ldexp(1.0, -53)};
  for (const Distribution& d : TruncatedCases()) {
    ASSERT_TRUE(IsOk(d.IsValid())) << d.ToString();
    double previous = -kInf;
    for (const double u : us) {
      const double x = d.Quantile(u);
      EXPECT_GE(x, d.min) << d.ToString() << " u = " << u;
      EXPECT_LE(x, d.max) << d.ToString() << " u = " << u;
      EXPECT_GE(x, previous) << d.ToString() << " u = " << u;
      previous = x;
    }
  }
}

TEST(DistributionTest, TruncatedNormalQuantileMatchesFiftyDigitReference) {
  // Measured: every case agrees to <= 3.1e-16 of the scale (stddev, or |x - mean| if larger).
  // A textbook double implementation, Phi^{-1}(Phi(a) + u Z) without complements, misses
  // [5, 7] and [6.5, 7] by 8e-7, [-1, 7] by 1.6e-6, [7, 8] by 1e-3 and the mean-outside-bounds
  // case by 0.19, so a tolerance of 2e-15 (about ten ulps) separates the two cleanly.
  for (const Distribution& d : TruncatedCases()) {
    for (const double u : {1e-15, 1e-10, 0.01, 0.3, 0.5, 0.7, 0.99, 1.0 - 1e-10, 1.0 - 1e-15}) {
      const double expected = ReferenceTruncatedQuantile(d, u);
      const double scale = d.stddev * std::max(1.0, std::abs((expected - d.mean) / d.stddev));
      EXPECT_NEAR(d.Quantile(u), expected, 2e-15 * scale) << d.ToString() << " u = " << u;
    }
  }
}

// Mean and standard deviation by adaptive Gauss-Kronrod in long double: independent of the
// closed forms (and of the Gauss-Legendre branch) under test.
struct Moments {
  double mean;
  double stddev;
};

Moments IntegratedMoments(const Distribution& d) {
  using boost::math::quadrature::gauss_kronrod;
  const long double mu = d.mean, sigma = d.stddev;
  const auto density = [&](long double x) {
    const long double z = (x - mu) / sigma;
    return std::exp(-0.5L * z * z);
  };
  const long double lo = d.min, hi = d.max;
  const long double z0 = gauss_kronrod<long double, 61>::integrate(density, lo, hi, 15, 1e-18L);
  const long double m = gauss_kronrod<long double, 61>::integrate(
                            [&](long double x) { return x * density(x); }, lo, hi, 15, 1e-18L) /
                        z0;
  const long double v = gauss_kronrod<long double, 61>::integrate(
                            [&](long double x) { return (x - m) * (x - m) * density(x); }, lo,
                            hi, 15, 1e-18L) /
                        z0;
  return {static_cast<double>(m), static_cast<double>(std::sqrt(v))};
}

TEST(DistributionTest, TruncatedNormalMomentsMatchQuadrature) {
  // Measured: Mean within 9e-15 (relative to max(1, |mean|)), StdDev within 2.8e-12 relative
  // (tail cases, where the closed-form variance cancels by a factor ~ alpha^2).
  for (const Distribution& d : TruncatedCases()) {
    const Moments reference = IntegratedMoments(d);
    EXPECT_NEAR(d.Mean(), reference.mean, 1e-13 * std::max(1.0, std::abs(reference.mean)))
        << d.ToString();
    EXPECT_NEAR(d.StdDev(), reference.stddev, 5e-12 * reference.stddev) << d.ToString();
  }
  // Known values: the standard normal truncated to [-2, 2] has variance
  // 1 - 4 phi(2) / (2 Phi(2) - 1) = 0.773741...
  const Distribution centred = Distribution::TruncatedNormal(0.0, 1.0, -2.0, 2.0);
  EXPECT_NEAR(centred.Mean(), 0.0, 1e-16);
  const double phi2 = std::exp(-2.0) / std::sqrt(2.0 * std::numbers::pi);
  const double z = std::erf(2.0 / std::sqrt(2.0));
  EXPECT_NEAR(centred.StdDev(), std::sqrt(1.0 - 4.0 * phi2 / z), 1e-15);
}

TEST(DistributionTest, QuantileAveragesReproduceMeanAndStdDev) {
  // Midpoint rule over u: the mean and spread of Quantile(u_i), u_i = (i + 0.5) / n, converge
  // to the distribution's moments (the quantile function is bounded here), which ties Quantile
  // to Mean/StdDev. The rule converges slowly where the quantile is steep (for [5, 7] the
  // density falls by e^-12 towards max): measured errors at n = 2e5 are <= 2.5e-6 stddev, so
  // the tolerance is 1e-5 stddev; any mistake in a tail branch of Quantile is far larger.
  constexpr int n = 200000;
  for (const Distribution& d :
       {Distribution::TruncatedNormal(0.0, 1.0, -2.0, 2.0),
        Distribution::TruncatedNormal(0.0, 1.0, 5.0, 7.0),
        Distribution::TruncatedNormal(0.0, 1.0, -1.0, 7.0),
        Distribution::TruncatedNormal(1.0, 2.0, 1.0, 1.01), Distribution::Uniform(-0.3, 0.3)}) {
    double sum = 0.0;
    for (int i = 0; i < n; ++i) sum += d.Quantile((i + 0.5) / n);
    const double mean = sum / n;
    double squares = 0.0;
    for (int i = 0; i < n; ++i) squares += std::pow(d.Quantile((i + 0.5) / n) - mean, 2);
    const double stddev = std::sqrt(squares / n);
    EXPECT_NEAR(mean, d.Mean(), 1e-5 * d.StdDev()) << d.ToString();
    EXPECT_NEAR(stddev, d.StdDev(), 1e-5 * d.StdDev()) << d.ToString();
  }
}

// One test per rejected input, each asserting the message names the violated constraint.
void ExpectInvalid(const Distribution& d, const std::string& message) {
  Status status;
  EXPECT_FALSE(IsOk(status = d.IsValid())) << d.ToString();
  EXPECT_EQ(status.message, message) << d.ToString();
  EXPECT_TRUE(HasCode(status, StatusCode::kBadInput)) << d.ToString();
}

TEST(DistributionIsValidTest, AcceptsGoodInput) {
  for (const Distribution& d :
       {Distribution::Fixed(0.0), Distribution::Uniform(-0.3, 0.3), Distribution::Normal(1, 1e-9),
        Distribution::TruncatedNormal(0.0, 1.0, 7.0, 8.0)}) {  // mass 1.28e-12, just above
    const Status status = d.IsValid();
    EXPECT_TRUE(IsOk(status)) << d.ToString();
    EXPECT_EQ(status.message, "");
  }
}

TEST(DistributionIsValidTest, RejectsNonFiniteFixedValue) {
  ExpectInvalid(Distribution::Fixed(kNan), "value = nan. Violated constraint: value is finite");
}

TEST(DistributionIsValidTest, RejectsUniformWithMinNotBelowMax) {
  ExpectInvalid(Distribution::Uniform(1.0, 0.0),
                "min = 1, max = 0. Violated constraint: min < max");
  ExpectInvalid(Distribution::Uniform(0.5, 0.5),
                "min = 0.5, max = 0.5. Violated constraint: min < max");
}

TEST(DistributionIsValidTest, RejectsUniformWithInfiniteBound) {
  ExpectInvalid(Distribution::Uniform(0.0, kInf), "max = inf. Violated constraint: max is finite");
  ExpectInvalid(Distribution::Uniform(-kInf, 0.0),
                "min = -inf. Violated constraint: min is finite");
}

TEST(DistributionIsValidTest, RejectsUniformWhoseWidthOverflows) {
  ExpectInvalid(Distribution::Uniform(-1e308, 1e308),
                "max - min = inf. Violated constraint: max - min is finite");
}

TEST(DistributionIsValidTest, RejectsNonPositiveStddev) {
  ExpectInvalid(Distribution::Normal(0.0, -1.0), "stddev = -1. Violated constraint: stddev > 0");
  ExpectInvalid(Distribution::Normal(0.0, 0.0), "stddev = 0. Violated constraint: stddev > 0");
  ExpectInvalid(Distribution::TruncatedNormal(0.0, -0.5, -1.0, 1.0),
                "stddev = -0.5. Violated constraint: stddev > 0");
}

TEST(DistributionIsValidTest, RejectsNonFiniteNormalParameters) {
  ExpectInvalid(Distribution::Normal(kNan, 1.0), "mean = nan. Violated constraint: mean is finite");
  ExpectInvalid(Distribution::Normal(0.0, kInf),
                "stddev = inf. Violated constraint: stddev is finite");
}

TEST(DistributionIsValidTest, RejectsTruncatedNormalWithMinNotBelowMax) {
  ExpectInvalid(Distribution::TruncatedNormal(0.0, 1.0, 2.0, 1.0),
                "min = 2, max = 1. Violated constraint: min < max");
}

TEST(DistributionIsValidTest, RejectsTruncatedNormalWithNegligibleMass) {
  // Q(8) - Q(9) = 6.2e-16: bounds eight standard deviations out are a unit error, not a design.
  Status status;
  EXPECT_FALSE(IsOk(status = Distribution::TruncatedNormal(0.0, 1.0, 8.0, 9.0).IsValid()));
  EXPECT_EQ(status.message.rfind("probability mass of Normal{mean: 0, stddev: 1} in [min, max] = 6.", 0),
            0u)
      << status.message;
  EXPECT_NE(status.message.find(". Violated constraint: mass >= 1e-12"), std::string::npos) << status.message;
  // The mirror image in the lower tail, and mass that underflows to 0.
  EXPECT_FALSE(IsOk(status = Distribution::TruncatedNormal(0.0, 1.0, -9.0, -8.0).IsValid()));
  EXPECT_NE(status.message.find("Violated constraint: mass >= 1e-12"), std::string::npos) << status.message;
  ExpectInvalid(Distribution::TruncatedNormal(0.0, 1.0, 50.0, 60.0),
                "probability mass of Normal{mean: 0, stddev: 1} in [min, max] = 0. "
                "Violated constraint: mass >= 1e-12");
}

TEST(DistributionIsValidTest, RejectsUnknownKind) {
  Distribution d;
  d.kind = static_cast<DistributionKind>(17);
  ExpectInvalid(d, "kind = 17. Violated constraint: kind is a DistributionKind");
}

TEST(DistributionTest, ToStringFormats) {
  EXPECT_EQ(Distribution::Fixed(1.0).ToString(), "Fixed{value: 1}");
  EXPECT_EQ(Distribution::Uniform(-0.3, 0.3).ToString(), "Uniform{min: -0.3, max: 0.3}");
  EXPECT_EQ(Distribution::Normal(0.0, 0.1).ToString(), "Normal{mean: 0, stddev: 0.1}");
  EXPECT_EQ(Distribution::TruncatedNormal(1.0, 2.0, -3.0, 4.5).ToString(),
            "TruncatedNormal{mean: 1, stddev: 2, min: -3, max: 4.5}");
}

TEST(DistributionTest, ToStringNumbersRoundTripExactly) {
  for (const double v : {0.1, 1.0 / 3.0, -2.2250738585072014e-308, 1e-300, 6.02214076e23,
                         std::nextafter(1.0, 2.0), 5e-324, 123456789.123456789}) {
    const std::string text = Distribution::Fixed(v).ToString();  // "Fixed{value: V}"
    const std::string number = text.substr(13, text.size() - 14);
    double parsed = 0.0;
    const auto result = std::from_chars(number.data(), number.data() + number.size(), parsed);
    ASSERT_EQ(result.ec, std::errc()) << text;
    EXPECT_EQ(result.ptr, number.data() + number.size()) << text;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(parsed), std::bit_cast<std::uint64_t>(v)) << text;
  }
  // Zero of either sign is 0 (engine/core/format.h): a study never echoes -0.
  EXPECT_EQ(Distribution::Fixed(-0.0).ToString(), "Fixed{value: 0}");
}

TEST(DistributionScaledTest, MultipliesEveryParameterOfItsKind) {
  const Distribution t = Distribution::TruncatedNormal(0.1, 0.2, -0.3, 0.4).Scaled(2.0);
  EXPECT_EQ(t.mean, 0.2);
  EXPECT_EQ(t.stddev, 0.4);
  EXPECT_EQ(t.min, -0.6);
  EXPECT_EQ(t.max, 0.8);
  EXPECT_EQ(Distribution::Fixed(0.5).Scaled(0.5).value, 0.25);
  const Distribution u = Distribution::Uniform(-1, 3).Scaled(0.25);
  EXPECT_EQ(u.min, -0.25);
  EXPECT_EQ(u.max, 0.75);
  EXPECT_EQ(u.mean, 0.0);  // not a parameter of a uniform: untouched
}

TEST(DistributionScaledTest, NamesTheParametersOfEachKind) {
  for (const auto& entry : kDistributionKindNames) {
    Distribution d;
    d.kind = entry.value;
    EXPECT_FALSE(ParameterNames(entry.value).empty()) << entry.name;
    for (const std::string_view name : ParameterNames(entry.value)) EXPECT_NE(ParameterOf(&d, name), nullptr) << name;
  }
  Distribution normal = Distribution::Normal(0, 1);
  EXPECT_EQ(ParameterOf(&normal, "min"), nullptr);
  EXPECT_EQ(ParameterOf(&normal, "stddev"), &normal.stddev);
}

}  // namespace
}  // namespace perch
