// Tests for engine/core/statistics.h against published values, hand-computable sums and independent
// direct binomial computations; plus one test per rejected input, asserting its message.
#include "engine/core/statistics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <boost/math/special_functions/erf.hpp>
#include <gtest/gtest.h>

#include "tests/status_testing.h"

namespace perch {
namespace {

// Published tables give four decimals; a correct implementation rounds to them.
constexpr double kFourDecimals = 0.5e-4 + 1e-12;

// Independent reference: Binomial(n, q) pmf summed directly in log space with long double
// lgamma, term by term. Deliberately a different route from the library's incomplete beta.
long double BinomialLogPmf(std::int64_t k, std::int64_t n, long double q) {
  const long double kd = static_cast<long double>(k);
  const long double nd = static_cast<long double>(n);
  long double log_pmf = std::lgamma(nd + 1.0L) - std::lgamma(kd + 1.0L) -
                        std::lgamma(nd - kd + 1.0L);
  if (k > 0) log_pmf += kd * std::log(q);
  if (k < n) log_pmf += (nd - kd) * std::log1p(-q);
  return log_pmf;
}

// P(first <= X <= last) for X ~ Binomial(n, q), 0 < q < 1.
long double BinomialRangeProbability(std::int64_t first, std::int64_t last, std::int64_t n,
                                     long double q) {
  long double sum = 0.0L;
  for (std::int64_t k = std::max<std::int64_t>(first, 0); k <= std::min(last, n); ++k) {
    sum += std::exp(BinomialLogPmf(k, n, q));
  }
  return sum;
}

// Values 1, 2, ..., n, so that an order statistic x_(r) is its own rank r.
std::vector<double> Ranks(std::int64_t n) {
  std::vector<double> values(static_cast<std::size_t>(n));
  std::iota(values.begin(), values.end(), 1.0);
  return values;
}

template <typename Function>
std::string InvalidArgumentMessage(Function&& function) {
  try {
    function();
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "<no std::invalid_argument thrown>";
}

// ---------------------------------------------------------------------------------------------
// Single proportion.

// Newcombe RG (1998). Two-sided confidence intervals for the single proportion: comparison of
// seven methods. Statistics in Medicine 17:857-872, Table I, method 3 (Wilson score, no
// continuity correction), 95%.
TEST(WilsonIntervalTest, MatchesNewcombe1998TableI) {
  struct Case {
    std::int64_t successes, trials;
    double lower, upper;
  };
  const Case cases[] = {
      {81, 263, 0.2553, 0.3662},
      {15, 148, 0.0624, 0.1605},
      {0, 20, 0.0000, 0.1611},
      {1, 29, 0.0061, 0.1718},
  };
  for (const Case& c : cases) {
    const Interval interval = WilsonInterval(c.successes, c.trials);
    EXPECT_NEAR(interval.lower, c.lower, kFourDecimals) << c.successes << "/" << c.trials;
    EXPECT_NEAR(interval.upper, c.upper, kFourDecimals) << c.successes << "/" << c.trials;
  }
}

// Edge cases are exact, not merely close: 0/n has lower 0 and n/n has upper 1. The mirrored
// 20/20 follows from 0/20 of Table I above by the symmetry p -> 1 - p.
TEST(WilsonIntervalTest, EdgesAreExactAndSymmetric) {
  const Interval none = WilsonInterval(0, 20);
  const Interval all = WilsonInterval(20, 20);
  EXPECT_EQ(none.lower, 0.0);
  EXPECT_EQ(all.upper, 1.0);
  EXPECT_NEAR(all.lower, 1.0 - 0.1611, kFourDecimals);
  EXPECT_NEAR(all.lower, 1.0 - none.upper, 1e-15);

  // In these cases center -/+ half_width do not cancel exactly in floating point (they leave
  // a few 1e-17), so they check that the limits are pinned rather than merely clamped.
  EXPECT_EQ(WilsonInterval(0, 2).lower, 0.0);
  EXPECT_EQ(WilsonInterval(0, 22, 0.99).lower, 0.0);
  EXPECT_EQ(WilsonInterval(1, 1).upper, 1.0);
  EXPECT_EQ(WilsonInterval(2, 2, 0.99).upper, 1.0);

  const Interval no_trials = WilsonInterval(0, 0);
  EXPECT_EQ(no_trials.lower, 0.0);
  EXPECT_EQ(no_trials.upper, 1.0);
}

// Newcombe (1998), Table I as above, method 5 (Clopper-Pearson "exact"), 95%.
TEST(ClopperPearsonIntervalTest, MatchesNewcombe1998TableI) {
  struct Case {
    std::int64_t successes, trials;
    double lower, upper;
  };
  const Case cases[] = {
      {81, 263, 0.2527, 0.3676},
      {15, 148, 0.0578, 0.1617},
      {0, 20, 0.0000, 0.1684},
      {1, 29, 0.0009, 0.1776},
  };
  for (const Case& c : cases) {
    const Interval interval = ClopperPearsonInterval(c.successes, c.trials);
    EXPECT_NEAR(interval.lower, c.lower, kFourDecimals) << c.successes << "/" << c.trials;
    EXPECT_NEAR(interval.upper, c.upper, kFourDecimals) << c.successes << "/" << c.trials;
  }
}

// The defining property, to far more digits than the table: at the lower limit
// P(X >= k) = alpha / 2 and at the upper limit P(X <= k) = alpha / 2, checked with the direct
// pmf sum (k = 15, n = 148 from Table I; alpha = 0.05).
TEST(ClopperPearsonIntervalTest, LimitsInvertTheBinomialTails) {
  const std::int64_t k = 15;
  const std::int64_t n = 148;
  const Interval interval = ClopperPearsonInterval(k, n);
  EXPECT_NEAR(static_cast<double>(BinomialRangeProbability(k, n, n, interval.lower)), 0.025,
              1e-12);
  EXPECT_NEAR(static_cast<double>(BinomialRangeProbability(0, k, n, interval.upper)), 0.025,
              1e-12);
}

// 0/n: lower exactly 0 and the upper limit solves (1 - p)^n = alpha / 2 in closed form;
// n/n mirrors it with upper exactly 1. trials == 0 gives [0, 1].
TEST(ClopperPearsonIntervalTest, EdgesAreExactAndClosedForm) {
  const Interval none = ClopperPearsonInterval(0, 20);
  EXPECT_EQ(none.lower, 0.0);
  EXPECT_NEAR(none.upper, 1.0 - std::pow(0.025, 1.0 / 20.0), 1e-15);
  const Interval all = ClopperPearsonInterval(20, 20);
  EXPECT_EQ(all.upper, 1.0);
  EXPECT_NEAR(all.lower, std::pow(0.025, 1.0 / 20.0), 1e-15);
  const Interval no_trials = ClopperPearsonInterval(0, 0);
  EXPECT_EQ(no_trials.lower, 0.0);
  EXPECT_EQ(no_trials.upper, 1.0);
}

TEST(ProportionIntervalTest, RejectsBadArguments) {
  EXPECT_EQ(InvalidArgumentMessage([] { WilsonInterval(5, 3); }),
            "WilsonInterval: invalid argument. successes = 5, trials = 3. Violated constraint: "
            "0 <= successes <= trials");
  EXPECT_EQ(InvalidArgumentMessage([] { WilsonInterval(-1, 3); }),
            "WilsonInterval: invalid argument. successes = -1, trials = 3. Violated "
            "constraint: 0 <= successes <= trials");
  EXPECT_EQ(InvalidArgumentMessage([] { WilsonInterval(1, 3, 1.0); }),
            "WilsonInterval: invalid argument. confidence = 1. Violated constraint: "
            "0 < confidence < 1");
  EXPECT_EQ(InvalidArgumentMessage([] { ClopperPearsonInterval(1, 3, 95.0); }),
            "ClopperPearsonInterval: invalid argument. confidence = 95. Violated constraint: "
            "0 < confidence < 1");
  EXPECT_EQ(InvalidArgumentMessage([] { ClopperPearsonInterval(4, 3); }),
            "ClopperPearsonInterval: invalid argument. successes = 4, trials = 3. Violated "
            "constraint: 0 <= successes <= trials");
  EXPECT_EQ(InvalidArgumentMessage(
                [] { WilsonInterval(1, 3, std::numeric_limits<double>::quiet_NaN()); }),
            "WilsonInterval: invalid argument. confidence = nan. Violated constraint: "
            "0 < confidence < 1");
}

// ---------------------------------------------------------------------------------------------
// McNemar's exact test.

// Hand-computed: n = 10 discordant pairs, X ~ Binomial(10, 1/2).
//   P(X >= 9) = (C(10,9) + C(10,10)) / 2^10 = 11 / 1024,
//   P(X >= 1) = 1 - 1 / 1024 = 1023 / 1024,
//   two-sided = 2 * 11 / 1024 = 0.021484375.
TEST(McNemarExactTest, SmallCountsMatchHandComputedBinomialSums) {
  const McNemarResult result = McNemarExact(1, 9);
  EXPECT_EQ(result.only_a, 1);
  EXPECT_EQ(result.only_b, 9);
  EXPECT_NEAR(result.p_two_sided, 0.021484375, 1e-15);
  EXPECT_NEAR(result.p_b_better, 11.0 / 1024.0, 1e-15);
  EXPECT_NEAR(result.p_a_better, 1023.0 / 1024.0, 1e-15);
}

// Hand-computed: 5 vs 5 of 10. P(X >= 5) = (252 + 210 + 120 + 45 + 10 + 1) / 1024 = 638 / 1024;
// twice that exceeds 1, so the two-sided p-value is clamped to 1. 0 vs 5: P(X >= 5 | n = 5)
// = 1 / 32, two-sided 1 / 16.
TEST(McNemarExactTest, TiesClampToOneAndAllOnOneSide) {
  const McNemarResult tie = McNemarExact(5, 5);
  EXPECT_NEAR(tie.p_a_better, 638.0 / 1024.0, 1e-15);
  EXPECT_NEAR(tie.p_b_better, 638.0 / 1024.0, 1e-15);
  EXPECT_EQ(tie.p_two_sided, 1.0);

  const McNemarResult one_sided = McNemarExact(0, 5);
  EXPECT_EQ(one_sided.p_a_better, 1.0);
  EXPECT_NEAR(one_sided.p_b_better, 1.0 / 32.0, 1e-16);
  EXPECT_NEAR(one_sided.p_two_sided, 1.0 / 16.0, 1e-16);
}

TEST(McNemarExactTest, NoDiscordantPairsGivesPOne) {
  const McNemarResult result = McNemarExact(0, 0);
  EXPECT_EQ(result.p_two_sided, 1.0);
  EXPECT_EQ(result.p_a_better, 1.0);
  EXPECT_EQ(result.p_b_better, 1.0);
}

// Medium counts against the independent log-space pmf sum: P(X >= 4300 | n = 8300, 1/2).
TEST(McNemarExactTest, MediumCountsMatchDirectLogSpaceSum) {
  const McNemarResult result = McNemarExact(4000, 4300);
  const double expected_b_better =
      static_cast<double>(BinomialRangeProbability(4300, 8300, 8300, 0.5L));
  ASSERT_GT(expected_b_better, 1e-4);  // Guard: the case must be a non-trivial tail.
  EXPECT_NEAR(result.p_b_better / expected_b_better, 1.0, 1e-9);
  EXPECT_NEAR(result.p_two_sided / (2.0 * expected_b_better), 1.0, 1e-9);
}

// Counts in the millions against the normal approximation with continuity correction,
// z = (|b - c| - 1) / sqrt(b + c), two-sided p = erfc(z / sqrt(2)). At n = 2,002,900 the
// approximation error is far below the 1e-4 relative tolerance (scipy.stats.binom gives the
// exact two-sided value 0.040519033258131 against 0.040519059925114 from the approximation).
TEST(McNemarExactTest, MillionsOfPairsMatchNormalApproximation) {
  const std::int64_t only_a = 1000000;
  const std::int64_t only_b = 1002900;
  const McNemarResult result = McNemarExact(only_a, only_b);
  const double z = (static_cast<double>(only_b - only_a) - 1.0) /
                   std::sqrt(static_cast<double>(only_a + only_b));
  const double normal_two_sided = std::erfc(z / std::sqrt(2.0));
  EXPECT_NEAR(result.p_two_sided / normal_two_sided, 1.0, 1e-4);
  EXPECT_NEAR(result.p_two_sided, 0.040519033258131, 1e-12);
  EXPECT_GT(result.p_a_better, 0.97);
}

// Tails far beyond double's range underflow to 0 rather than throwing or returning NaN.
TEST(McNemarExactTest, ExtremeTailUnderflowsToZero) {
  const McNemarResult result = McNemarExact(0, 2000000);
  EXPECT_EQ(result.p_b_better, 0.0);
  EXPECT_EQ(result.p_two_sided, 0.0);
  EXPECT_EQ(result.p_a_better, 1.0);
}

// log10 p against closed forms. All discordant pairs one way: P(X >= n | n) = 2^-n; all but one:
// P(X >= n - 1 | n) = (n + 1) 2^-n. n = 2000 and 3000 underflow double (2^-2000 ~ 1e-602).
TEST(McNemarExactTest, Log10PMatchesClosedFormsBeyondUnderflow) {
  const McNemarResult all = McNemarExact(0, 2000);
  EXPECT_EQ(all.p_b_better, 0.0);
  EXPECT_NEAR(all.log10_p_b_better, -2000.0 * std::log10(2.0), 1e-9);
  EXPECT_NEAR(all.log10_p_two_sided, -1999.0 * std::log10(2.0), 1e-9);
  EXPECT_EQ(all.log10_p_a_better, 0.0);

  const McNemarResult all_but_one = McNemarExact(1, 2999);
  EXPECT_NEAR(all_but_one.log10_p_b_better, std::log10(3001.0) - 3000.0 * std::log10(2.0), 1e-9);
  EXPECT_NEAR(all_but_one.log10_p_a_better, 0.0, 1e-15);  // P(X >= 1) = 1 - 2^-3000

  // A normal-range tail: log10 of the p-value itself (11 / 1024, as above).
  const McNemarResult small = McNemarExact(1, 9);
  EXPECT_NEAR(small.log10_p_b_better, std::log10(11.0 / 1024.0), 1e-14);
  EXPECT_NEAR(small.log10_p_two_sided, std::log10(2.0 * 11.0 / 1024.0), 1e-14);
}

// Large counts against the Bahadur-Rao asymptote of the binomial tail, a closed form independent
// of the term sum: with a = k / n > 1/2 and D = a ln(2a) + (1 - a) ln(2(1 - a)),
//   ln P(X >= k) = -n D - ln(2 pi n a (1 - a)) / 2 - ln(1 - (1 - a) / a) + O(1 / (n (2a - 1)^2)),
// so the tolerance is a few times that order. And against 30-digit values from mpmath:
// log10(binomial(n, k) 2^-n hyp2f1(1, k - n; k + 1; -1)), the exact tail.
TEST(McNemarExactTest, Log10PMatchesLargeDeviationAsymptoteForMillions) {
  struct Case {
    std::int64_t lost, gained;
    double mpmath_log10_p;  // NaN: not pinned
  };
  const double kNotPinned = std::numeric_limits<double>::quiet_NaN();
  for (const Case& c : {Case{700000, 300000, -35737.8172531572923}, Case{1500000, 1200000, -7255.82099007663766},
                        Case{2000000, 0, kNotPinned}}) {
    const double n = static_cast<double>(c.lost + c.gained);
    const double a = static_cast<double>(c.lost) / n;
    double log_p = -n * std::log(2.0);  // exact when gained = 0: 2^-n
    double tolerance = 1e-9;
    if (c.gained > 0) {
      const double d = a * std::log(2.0 * a) + (1.0 - a) * std::log(2.0 * (1.0 - a));
      log_p = -n * d - 0.5 * std::log(2.0 * M_PI * n * a * (1.0 - a)) - std::log(1.0 - (1.0 - a) / a);
      tolerance = 3.0 / (n * (2.0 * a - 1.0) * (2.0 * a - 1.0));
    }
    const McNemarResult m = McNemarExact(c.gained, c.lost);
    EXPECT_EQ(m.p_b_better, 0.0) << c.lost << " vs " << c.gained;
    EXPECT_NEAR(m.log10_p_b_better, log_p / std::log(10.0), tolerance) << c.lost << " vs " << c.gained;
    if (!std::isnan(c.mpmath_log10_p)) EXPECT_NEAR(m.log10_p_b_better, c.mpmath_log10_p, 1e-7);
  }
}

TEST(McNemarExactTest, Log10PRejectsCountsOutOfRange) {
  EXPECT_EQ(InvalidArgumentMessage([] { Log10BinomialUpperTailHalf(5, 4); }),
            "Log10BinomialUpperTailHalf: invalid argument. k = 5, n = 4. Violated constraint: 0 <= k <= n");
}

TEST(McNemarExactTest, RejectsNegativeCounts) {
  EXPECT_EQ(InvalidArgumentMessage([] { McNemarExact(-1, 4); }),
            "McNemarExact: invalid argument. only_a = -1. Violated constraint: only_a >= 0");
  EXPECT_EQ(InvalidArgumentMessage([] { McNemarExact(4, -2); }),
            "McNemarExact: invalid argument. only_b = -2. Violated constraint: only_b >= 0");
  EXPECT_EQ(InvalidArgumentMessage([] {
              McNemarExact(std::numeric_limits<std::int64_t>::max(), 1);
            }),
            "McNemarExact: invalid argument. only_a = 9223372036854775807, only_b = 1. "
            "Violated constraint: only_a + only_b fits in std::int64_t");
}

// ---------------------------------------------------------------------------------------------
// Paired table.

TEST(TabulateTest, CountsEachCell) {
  const std::array<bool, 7> a = {true, true, false, false, true, false, true};
  const std::array<bool, 7> b = {true, false, true, false, true, false, false};
  const PairedTable table = Tabulate(a, b);
  EXPECT_EQ(table.both, 2);
  EXPECT_EQ(table.only_a, 2);
  EXPECT_EQ(table.only_b, 1);
  EXPECT_EQ(table.neither, 2);
}

TEST(TabulateTest, RejectsLengthMismatch) {
  const std::array<bool, 3> a = {true, false, true};
  const std::array<bool, 2> b = {true, false};
  EXPECT_EQ(InvalidArgumentMessage([&] { Tabulate(a, b); }),
            "Tabulate: invalid argument. a.size() = 3, b.size() = 2. Violated constraint: "
            "a.size() == b.size()");
}

// ---------------------------------------------------------------------------------------------
// Quantiles.

// Expected values from numpy 1.24.2 (the default method="linear", Hyndman-Fan type 7):
//   python3 -c 'import numpy as np; x = np.array([3.1, -0.4, 7.25, 2.0, 2.0, 10.5, 5.5, 0.125,
//     4.75, 1.0]); print([repr(float(np.quantile(x, q))) for q in [0, 0.07, 0.09, 0.1, 0.11,
//     0.25, 0.37, 0.5, 0.63, 0.9, 0.95, 0.99, 1.0]])'
// By hand, e.g. q = 0.25: h = 9 * 0.25 = 2.25 between sorted x[2] = 1 and x[3] = 2, 1.25.
// Compared bit for bit: the implementation follows numpy's interpolation arithmetic (from the
// nearer end point) and the project builds with -ffp-contract=off. q = 0.07, 0.09 and 0.11 are
// cases where the naive x[j] + gamma (x[j+1] - x[j]) differs from numpy in the last bits.
constexpr std::array<double, 10> kNumpyValues = {3.1, -0.4, 7.25, 2.0,   2.0,
                                                 10.5, 5.5, 0.125, 4.75, 1.0};
constexpr std::array<double, 13> kNumpyProbabilities = {0,    0.07, 0.09, 0.1,  0.11, 0.25, 0.37,
                                                        0.5,  0.63, 0.9,  0.95, 0.99, 1.0};
constexpr std::array<double, 13> kNumpyQuantiles = {
    -0.4,   -0.06924999999999995, 0.025249999999999967, 0.07250000000000001, 0.11975,
    1.25,   2.0,                  2.55,                 4.2055,              7.574999999999999,
    9.037499999999996, 10.2075,   10.5};

TEST(EstimateQuantileTest, PointEstimateMatchesNumpyType7) {
  std::vector<double> sorted(kNumpyValues.begin(), kNumpyValues.end());
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < kNumpyProbabilities.size(); ++i) {
    const QuantileEstimate estimate = EstimateQuantile(sorted, kNumpyProbabilities[i]);
    EXPECT_EQ(estimate.probability, kNumpyProbabilities[i]);
    EXPECT_EQ(estimate.value, kNumpyQuantiles[i]) << "probability " << kNumpyProbabilities[i];
  }
}

// The textbook case n = 100, p = 0.5, 95%: [x_(40), x_(61)]. Checked against the direct
// binomial sums: P(B <= 39) = 0.0176 <= 0.025 < P(B <= 40) = 0.0284 and, by symmetry, the same
// for P(B >= 61) and P(B >= 60); coverage P(40 <= B <= 60) = 0.9648.
TEST(EstimateQuantileTest, MedianOfHundredUsesRanks40And61) {
  const std::vector<double> values = Ranks(100);
  const QuantileEstimate estimate = EstimateQuantile(values, 0.5);
  EXPECT_EQ(estimate.value, 50.5);
  EXPECT_EQ(estimate.lower, 40.0);
  EXPECT_EQ(estimate.upper, 61.0);
  EXPECT_TRUE(estimate.interval_exact);

  EXPECT_LE(BinomialRangeProbability(0, 39, 100, 0.5L), 0.025L);
  EXPECT_GT(BinomialRangeProbability(0, 40, 100, 0.5L), 0.025L);
  EXPECT_LE(BinomialRangeProbability(61, 100, 100, 0.5L), 0.025L);
  EXPECT_GT(BinomialRangeProbability(60, 100, 100, 0.5L), 0.025L);
  EXPECT_GE(BinomialRangeProbability(40, 60, 100, 0.5L), 0.95L);
}

// The rank bisection against closed forms: n = 10, p = 0.5 has P(B = k) = C(10, k) / 1024, so
// P(B <= 1) = 11/1024 = 0.0107 <= 0.025 < P(B <= 2) = 56/1024 = 0.0547 gives l = 2, and by symmetry
// P(B >= 9) = 11/1024 <= 0.025 < P(B >= 8) gives u = 9; coverage 1 - 22/1024 = 0.9785.
TEST(EstimateQuantileTest, TenFairCoinRanksMatchClosedForm) {
  const QuantileEstimate estimate = EstimateQuantile(Ranks(10), 0.5);
  EXPECT_EQ(estimate.lower, 2.0);
  EXPECT_EQ(estimate.upper, 9.0);
  EXPECT_TRUE(estimate.interval_exact);
}

// The lower and upper rank searches are one bisection run from opposite sides: B ~ Binomial(n, p)
// and n - B ~ Binomial(n, 1 - p), so the lower rank at p mirrors the upper rank at 1 - p,
// l(p) = n + 1 - u(1 - p) (p and 1 - p exact in binary here).
TEST(EstimateQuantileTest, LowerAndUpperRanksMirror) {
  for (const std::int64_t n : {7, 10, 64, 101, 1000}) {
    const std::vector<double> values = Ranks(n);
    for (const double p : {0.125, 0.25, 0.375, 0.5}) {
      SCOPED_TRACE("n = " + std::to_string(n) + ", p = " + std::to_string(p));
      const QuantileEstimate low = EstimateQuantile(values, p);
      const QuantileEstimate high = EstimateQuantile(values, 1.0 - p);
      EXPECT_EQ(low.lower, static_cast<double>(n + 1) - high.upper);
      EXPECT_EQ(low.upper, static_cast<double>(n + 1) - high.lower);
    }
  }
}

// For a grid of (n, p), against the direct binomial sums: whenever the interval is flagged
// exact its coverage P(l <= B <= u - 1) reaches the confidence; when both ends are interior
// each tail is at most alpha / 2 and moving either end inward would break that (the
// equal-tailed choice); and the flag is false exactly when even [x_(1), x_(n)] falls short,
// i.e. when P(B = 0) + P(B = n) > alpha.
TEST(EstimateQuantileTest, RanksAgreeWithDirectBinomialComputation) {
  const double confidence = 0.95;
  const long double alpha = 1.0L - confidence;
  for (const std::int64_t n : {5, 10, 20, 30, 59, 100, 300, 1000}) {
    const std::vector<double> values = Ranks(n);
    for (const double p : {0.01, 0.05, 0.1, 0.25, 0.5, 0.75, 0.9, 0.95, 0.99}) {
      SCOPED_TRACE("n = " + std::to_string(n) + ", p = " + std::to_string(p));
      const QuantileEstimate estimate = EstimateQuantile(values, p, confidence);
      const auto l = static_cast<std::int64_t>(estimate.lower);
      const auto u = static_cast<std::int64_t>(estimate.upper);
      ASSERT_LE(l, u);
      const long double coverage = BinomialRangeProbability(l, u - 1, n, p);
      const long double extremes = BinomialRangeProbability(0, 0, n, p) +
                                   BinomialRangeProbability(n, n, n, p);
      EXPECT_EQ(estimate.interval_exact, extremes <= alpha);
      if (estimate.interval_exact) {
        EXPECT_GE(coverage, confidence);
      }
      const long double lower_tail = BinomialRangeProbability(0, l - 1, n, p);
      const long double upper_tail = BinomialRangeProbability(u, n, n, p);
      if (estimate.interval_exact && l > 1 && u < n) {
        EXPECT_LE(lower_tail, alpha / 2);
        EXPECT_LE(upper_tail, alpha / 2);
        EXPECT_GT(BinomialRangeProbability(0, l, n, p), alpha / 2);
        EXPECT_GT(BinomialRangeProbability(u - 1, n, n, p), alpha / 2);
      }
    }
  }
}

// n = 5, p = 0.99: P(B = 5) = 0.99^5 = 0.951, so no upper order statistic reaches 95%; the upper
// end is the sample max and the flag is false. The lower end keeps its alpha / 2 rank:
// P(B <= 3) = 0.00098 <= 0.025 < P(B <= 4) = 0.049, so x_(4).
TEST(EstimateQuantileTest, SmallSampleExtremeQuantileIsFlaggedInexact) {
  const std::vector<double> values = Ranks(5);
  const QuantileEstimate estimate = EstimateQuantile(values, 0.99);
  EXPECT_FALSE(estimate.interval_exact);
  EXPECT_EQ(estimate.lower, 4.0);
  EXPECT_EQ(estimate.upper, 5.0);
}

// n = 30, p = 0.9: P(B = 30) = 0.9^30 = 0.0424 > 0.025, so the upper end is the sample max and
// the lower tail gets the remaining 0.05 - 0.0424 = 0.0076: P(B <= 21) = 0.0020 <= 0.0076 <
// P(B <= 22) = 0.0078, so x_(22). Coverage 1 - 0.0020 - 0.0424 = 0.9556: exact.
// (Tail values from scipy.stats.binom, re-checked here with the direct sum.)
TEST(EstimateQuantileTest, UnreachableTailHandsItsBudgetToTheOther) {
  const std::vector<double> values = Ranks(30);
  const QuantileEstimate estimate = EstimateQuantile(values, 0.9);
  EXPECT_TRUE(estimate.interval_exact);
  EXPECT_EQ(estimate.lower, 22.0);
  EXPECT_EQ(estimate.upper, 30.0);
  EXPECT_GE(BinomialRangeProbability(22, 29, 30, 0.9L), 0.95L);
  EXPECT_LT(BinomialRangeProbability(23, 29, 30, 0.9L), 0.95L);
}

// A million samples (the scale of a large batch): ranks from scipy.stats.binom,
// P(B <= 499019) = 0.024939 <= 0.025 < P(B <= 499020) = 0.025056 and symmetrically u = 500981;
// re-checked with the direct sum.
TEST(EstimateQuantileTest, MillionSamplesMedianRanks) {
  const std::int64_t n = 1000000;
  const std::vector<double> values = Ranks(n);
  const QuantileEstimate estimate = EstimateQuantile(values, 0.5);
  EXPECT_TRUE(estimate.interval_exact);
  EXPECT_EQ(estimate.lower, 499020.0);
  EXPECT_EQ(estimate.upper, 500981.0);
  EXPECT_LE(BinomialRangeProbability(0, 499019, n, 0.5L), 0.025L);
  EXPECT_GT(BinomialRangeProbability(0, 499020, n, 0.5L), 0.025L);
}

// p = 0 and p = 1 cannot have a distribution-free interval; a single value neither.
TEST(EstimateQuantileTest, DegenerateCasesAreInexact) {
  const std::vector<double> values = Ranks(50);
  const QuantileEstimate minimum = EstimateQuantile(values, 0.0);
  EXPECT_EQ(minimum.value, 1.0);
  EXPECT_FALSE(minimum.interval_exact);
  const QuantileEstimate maximum = EstimateQuantile(values, 1.0);
  EXPECT_EQ(maximum.value, 50.0);
  EXPECT_FALSE(maximum.interval_exact);
  const std::array<double, 1> single = {7.0};
  const QuantileEstimate one = EstimateQuantile(single, 0.5);
  EXPECT_EQ(one.value, 7.0);
  EXPECT_EQ(one.lower, 7.0);
  EXPECT_EQ(one.upper, 7.0);
  EXPECT_FALSE(one.interval_exact);
}

TEST(EstimateQuantileTest, RejectsUnsortedValues) {
  const std::array<double, 4> values = {1.0, 3.0, 2.0, 4.0};
  EXPECT_EQ(InvalidArgumentMessage([&] { EstimateQuantile(values, 0.5); }),
            "EstimateQuantile: invalid argument. sorted_values[2] = 2 < sorted_values[1] = 3. "
            "Violated constraint: sorted_values is sorted ascending");
}

TEST(EstimateQuantileTest, RejectsNonFiniteValues) {
  const std::array<double, 3> values = {1.0, 2.0, std::numeric_limits<double>::infinity()};
  EXPECT_EQ(InvalidArgumentMessage([&] { EstimateQuantile(values, 0.5); }),
            "EstimateQuantile: invalid argument. sorted_values[2] = inf. Violated constraint: "
            "every value is finite");
  const std::array<double, 2> with_nan = {std::numeric_limits<double>::quiet_NaN(), 1.0};
  EXPECT_EQ(InvalidArgumentMessage([&] { EstimateQuantile(with_nan, 0.5); }),
            "EstimateQuantile: invalid argument. sorted_values[0] = nan. Violated constraint: "
            "every value is finite");
}

TEST(EstimateQuantileTest, RejectsEmptyValues) {
  EXPECT_EQ(InvalidArgumentMessage([] { EstimateQuantile({}, 0.5); }),
            "EstimateQuantile: invalid argument. sorted_values.size() = 0. Violated "
            "constraint: sorted_values is not empty");
}

TEST(EstimateQuantileTest, RejectsProbabilityOutsideUnitInterval) {
  const std::array<double, 2> values = {1.0, 2.0};
  EXPECT_EQ(InvalidArgumentMessage([&] { EstimateQuantile(values, 1.5); }),
            "EstimateQuantile: invalid argument. probability = 1.5. Violated constraint: "
            "0 <= probability <= 1");
  EXPECT_EQ(InvalidArgumentMessage([&] { EstimateQuantile(values, 0.5, 0.0); }),
            "EstimateQuantile: invalid argument. confidence = 0. Violated constraint: "
            "0 < confidence < 1");
}

// ---------------------------------------------------------------------------------------------
// Envelope.

TEST(SummarizeEnvelopeTest, SortsACopyAndMatchesNumpy) {
  const std::vector<double> values(kNumpyValues.begin(), kNumpyValues.end());
  const Envelope envelope = SummarizeEnvelope(values, kNumpyProbabilities);
  EXPECT_EQ(envelope.count, 10);
  EXPECT_EQ(envelope.min, -0.4);
  EXPECT_EQ(envelope.max, 10.5);
  ASSERT_EQ(envelope.quantiles.size(), kNumpyProbabilities.size());
  for (std::size_t i = 0; i < kNumpyProbabilities.size(); ++i) {
    EXPECT_EQ(envelope.quantiles[i].probability, kNumpyProbabilities[i]);
    EXPECT_EQ(envelope.quantiles[i].value, kNumpyQuantiles[i]);
  }
  // n = 10, median: P(B <= 1) = 11/1024 <= 0.025 < P(B <= 2) = 56/1024, so ranks 2 and 9 of
  // the sorted values {-0.4, 0.125, 1, 2, 2, 3.1, 4.75, 5.5, 7.25, 10.5}.
  const QuantileEstimate& median = envelope.quantiles[7];
  ASSERT_EQ(median.probability, 0.5);
  EXPECT_EQ(median.lower, 0.125);
  EXPECT_EQ(median.upper, 7.25);
  EXPECT_TRUE(median.interval_exact);
}

TEST(SummarizeEnvelopeTest, EmptyInputGivesNaNAndNoQuantiles) {
  const std::array<double, 2> probabilities = {0.5, 0.95};
  const Envelope envelope = SummarizeEnvelope({}, probabilities);
  EXPECT_EQ(envelope.count, 0);
  EXPECT_TRUE(std::isnan(envelope.min));
  EXPECT_TRUE(std::isnan(envelope.max));
  EXPECT_TRUE(envelope.quantiles.empty());
}

TEST(SummarizeEnvelopeTest, RejectsBadInputs) {
  const std::array<double, 2> good_probabilities = {0.5, 0.9};
  EXPECT_EQ(InvalidArgumentMessage([&] {
              SummarizeEnvelope({1.0, std::numeric_limits<double>::quiet_NaN()},
                                good_probabilities);
            }),
            "SummarizeEnvelope: invalid argument. values[1] = nan. Violated constraint: every "
            "value is finite");
  const std::array<double, 2> bad_probabilities = {0.5, -0.1};
  EXPECT_EQ(InvalidArgumentMessage([&] { SummarizeEnvelope({}, bad_probabilities); }),
            "SummarizeEnvelope: invalid argument. probabilities[1] = -0.1. Violated "
            "constraint: 0 <= probabilities[1] <= 1");
}

// The selection from repeated scans against the sort of all values, bit for bit: streams of every
// size from 0 to past the collect threshold, ties, negative values, values in one octave (where
// the top 12 bits of the key say nothing), a scan that hands the values over in odd chunks.
RepeatableScan ChunkedScan(const std::vector<std::vector<double>>& streams, std::size_t chunk) {
  return [&streams, chunk](const StreamChunkVisitor& visit) {
    for (std::size_t start = 0;; start += chunk) {
      bool any = false;
      for (std::size_t s = 0; s < streams.size(); ++s) {
        if (start >= streams[s].size()) continue;
        any = true;
        const std::size_t n = std::min(chunk, streams[s].size() - start);
        visit(s, std::span<const double>(streams[s]).subspan(start, n));
      }
      if (!any) return Status::Ok();
    }
  };
}

TEST(SummarizeEnvelopesTest, MatchesTheSortOfAllValuesBitForBit) {
  std::uint64_t state = 12345;
  const auto next = [&] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) * 0x1.0p-53;
  };
  std::vector<std::vector<double>> streams(7);
  for (double& v : streams[1] = std::vector<double>(1)) v = 0.3;
  for (double& v : streams[2] = std::vector<double>(3)) v = next() - 0.5;
  for (double& v : streams[3] = std::vector<double>(5000)) v = 1.0 + next();           // one octave
  for (double& v : streams[4] = std::vector<double>(120000)) v = 0.5 + 0.5 * next();   // one octave, many
  for (double& v : streams[5] = std::vector<double>(60000)) v = std::floor(10.0 * next()) - 4.0;  // ties
  for (double& v : streams[6] = std::vector<double>(30000)) v = (next() - 0.5) * std::exp(40.0 * next());
  const std::array<double, 5> probabilities = {0.01, 0.05, 0.5, 0.95, 0.99};
  std::vector<Envelope> selected;
  Status status;
  ASSERT_TRUE(IsOk(status = SummarizeEnvelopes(streams.size(), ChunkedScan(streams, 777), probabilities, &selected)));
  ASSERT_EQ(selected.size(), streams.size());
  for (std::size_t s = 0; s < streams.size(); ++s) {
    const Envelope sorted = SummarizeEnvelope(streams[s], probabilities);
    EXPECT_EQ(selected[s].count, sorted.count) << s;
    if (sorted.count == 0) {
      EXPECT_TRUE(std::isnan(selected[s].min) && selected[s].quantiles.empty()) << s;
      continue;
    }
    EXPECT_EQ(selected[s].min, sorted.min) << s;
    EXPECT_EQ(selected[s].max, sorted.max) << s;
    ASSERT_EQ(selected[s].quantiles.size(), sorted.quantiles.size()) << s;
    for (std::size_t i = 0; i < probabilities.size(); ++i) {
      EXPECT_EQ(selected[s].quantiles[i].value, sorted.quantiles[i].value) << s << " p " << probabilities[i];
      EXPECT_EQ(selected[s].quantiles[i].lower, sorted.quantiles[i].lower) << s << " p " << probabilities[i];
      EXPECT_EQ(selected[s].quantiles[i].upper, sorted.quantiles[i].upper) << s << " p " << probabilities[i];
      EXPECT_EQ(selected[s].quantiles[i].interval_exact, sorted.quantiles[i].interval_exact) << s;
    }
  }
}

TEST(SummarizeEnvelopesTest, RefusesNonFiniteValuesAndAScanThatChanges) {
  const std::array<double, 1> probabilities = {0.5};
  std::vector<Envelope> envelopes;
  Status status;
  const std::vector<double> bad = {1.0, std::numeric_limits<double>::infinity()};
  const RepeatableScan with_inf = [&](const StreamChunkVisitor& visit) {
    visit(0, bad);
    return Status::Ok();
  };
  EXPECT_FALSE(IsOk(status = SummarizeEnvelopes(1, with_inf, probabilities, &envelopes)));
  EXPECT_EQ(status.message, "stream 0 holds a value that is not finite (expected finite values only)");
  EXPECT_TRUE(HasCode(status, StatusCode::kBadInput));
  std::vector<double> growing(5000, 1.0);
  for (std::size_t i = 0; i < growing.size(); ++i) growing[i] += static_cast<double>(i) * 1e-3;
  const RepeatableScan changing = [&](const StreamChunkVisitor& visit) {
    visit(0, growing);
    growing.push_back(2.0);
    return Status::Ok();
  };
  EXPECT_FALSE(IsOk(status = SummarizeEnvelopes(1, changing, probabilities, &envelopes)));
  EXPECT_EQ(status.message, "stream 0 passed 5001 values, 5000 the first time (expected the same values on every scan)");
  const RepeatableScan failing = [](const StreamChunkVisitor&) { return Status::Failure("contacts.bin: read failed"); };
  EXPECT_FALSE(IsOk(status = SummarizeEnvelopes(1, failing, probabilities, &envelopes)));
  EXPECT_EQ(status.message, "contacts.bin: read failed");
  EXPECT_TRUE(HasCode(status, StatusCode::kFailure));  // the scan's own Status, passed on
}

// ---------------------------------------------------------------------------------------------
// Two independent proportions.

// Newcombe RG (1998). Interval estimation for the difference between independent proportions:
// comparison of eleven methods. Statistics in Medicine 17:873-890, Table II, method 10 (hybrid
// score), 95% two-sided. The upper limit is our one-sided bound at 0.975; the lower limit is
// minus the bound with the arms swapped.
TEST(TwoProportionUpperBoundOnDropTest, MatchesNewcombe1998Method10) {
  struct Case {
    std::int64_t s1, n1, s2, n2;
    double lower, upper;
  };
  const Case cases[] = {
      {56, 70, 48, 80, 0.0524, 0.3339},  {9, 10, 3, 10, 0.1705, 0.8090},
      {5, 56, 0, 29, -0.0381, 0.1926},   {0, 10, 0, 20, -0.1611, 0.2775},
      {0, 10, 0, 10, -0.2775, 0.2775},   {10, 10, 0, 20, 0.6791, 1.0000},
      {10, 10, 0, 10, 0.6075, 1.0000},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(std::to_string(c.s1) + "/" + std::to_string(c.n1) + " - " +
                 std::to_string(c.s2) + "/" + std::to_string(c.n2));
    EXPECT_NEAR(TwoProportionUpperBoundOnDrop(c.s1, c.n1, c.s2, c.n2, 0.975), c.upper,
                kFourDecimals);
    EXPECT_NEAR(-TwoProportionUpperBoundOnDrop(c.s2, c.n2, c.s1, c.n1, 0.975), c.lower,
                kFourDecimals);
  }
}

// The gate's use: a one-sided 95% bound is tighter than the 97.5% one and still above the
// observed drop (0.8 - 0.6 = 0.2 for 56/70 vs 48/80).
TEST(TwoProportionUpperBoundOnDropTest, OneSidedLevelOrdersAsExpected) {
  const double bound_95 = TwoProportionUpperBoundOnDrop(56, 70, 48, 80, 0.95);
  const double bound_975 = TwoProportionUpperBoundOnDrop(56, 70, 48, 80, 0.975);
  EXPECT_GT(bound_95, 0.2);
  EXPECT_LT(bound_95, bound_975);
}

TEST(TwoProportionUpperBoundOnDropTest, RejectsBadArguments) {
  EXPECT_EQ(InvalidArgumentMessage([] { TwoProportionUpperBoundOnDrop(0, 0, 1, 2); }),
            "TwoProportionUpperBoundOnDrop: invalid argument. trials_baseline = 0. Violated "
            "constraint: trials_baseline > 0");
  EXPECT_EQ(InvalidArgumentMessage([] { TwoProportionUpperBoundOnDrop(1, 2, 3, 2); }),
            "TwoProportionUpperBoundOnDrop: invalid argument. successes_candidate = 3, "
            "trials_candidate = 2. Violated constraint: 0 <= successes_candidate <= "
            "trials_candidate");
  EXPECT_EQ(InvalidArgumentMessage([] { TwoProportionUpperBoundOnDrop(1, 2, 1, 2, 1.5); }),
            "TwoProportionUpperBoundOnDrop: invalid argument. confidence = 1.5. Violated "
            "constraint: 0 < confidence < 1");
}

// Physicians' Health Study aspirin/myocardial infarction table (189 MI of 11034 on placebo,
// 104 of 11037 on aspirin), as tabulated by Agresti, Categorical Data Analysis, for which
// Pearson X^2 = 25.01 (df = 1). For a 2x2 table z^2 of the pooled test equals Pearson X^2.
// Here "success" is no MI: baseline aspirin 10933/11037, candidate placebo 10845/11034.
TEST(OneSidedPValueDropTest, SquaredZMatchesPublishedPearsonChiSquared) {
  const double p_value = OneSidedPValueDrop(10933, 11037, 10845, 11034);
  const double z = std::sqrt(2.0) * boost::math::erfc_inv(2.0 * p_value);
  EXPECT_NEAR(z * z, 25.01, 0.005);
  EXPECT_LT(p_value, 1e-6);
}

// Hand-computed: 56/70 vs 48/80, pooled rate 104/150; z = 0.2 / sqrt((104/150) (46/150)
// (1/70 + 1/80)) = 2.650172, 1 - Phi(z) = 0.0040225407 (scipy.stats.norm.sf). Reversing the
// arms asks the opposite question and gives 1 - p.
TEST(OneSidedPValueDropTest, MatchesHandComputedPooledZ) {
  EXPECT_NEAR(OneSidedPValueDrop(56, 70, 48, 80), 0.00402254068409828, 1e-12);
  EXPECT_NEAR(OneSidedPValueDrop(48, 80, 56, 70), 1.0 - 0.00402254068409828, 1e-12);
  EXPECT_NEAR(OneSidedPValueDrop(30, 60, 40, 80), 0.5, 1e-15);
}

TEST(OneSidedPValueDropTest, AllOutcomesAgreeGivesNoEvidence) {
  EXPECT_EQ(OneSidedPValueDrop(0, 10, 0, 20), 1.0);
  EXPECT_EQ(OneSidedPValueDrop(10, 10, 20, 20), 1.0);
}

TEST(OneSidedPValueDropTest, RejectsBadArguments) {
  EXPECT_EQ(InvalidArgumentMessage([] { OneSidedPValueDrop(1, 2, 0, 0); }),
            "OneSidedPValueDrop: invalid argument. trials_candidate = 0. Violated constraint: "
            "trials_candidate > 0");
  EXPECT_EQ(InvalidArgumentMessage([] { OneSidedPValueDrop(-1, 2, 0, 1); }),
            "OneSidedPValueDrop: invalid argument. successes_baseline = -1, trials_baseline = "
            "2. Violated constraint: 0 <= successes_baseline <= trials_baseline");
}

}  // namespace
}  // namespace perch
