// Tests for engine/sampling/sampler.h: replayability (bits independent of order and threads), prefix
// stability, range, moments, Latin hypercube strata, Sobol net structure and discrepancy.
#include "engine/sampling/sampler.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <boost/random/sobol.hpp>
#include <gtest/gtest.h>

namespace perch {
namespace {

constexpr SamplerKind kAllKinds[] = {SamplerKind::kPseudoRandom, SamplerKind::kSobol,
                                     SamplerKind::kLatinHypercube};

// Row-major [index][dimension] draws of indices 0..count-1.
std::vector<double> DrawAll(const UnitSampler& sampler, std::uint64_t count) {
  const std::size_t d = static_cast<std::size_t>(sampler.dimensions());
  std::vector<double> out(count * d);
  for (std::uint64_t i = 0; i < count; ++i) {
    sampler.Draw(i, std::span<double>(out).subspan(i * d, d));
  }
  return out;
}

std::vector<std::uint64_t> Bits(const std::vector<double>& values) {
  std::vector<std::uint64_t> bits(values.size());
  std::transform(values.begin(), values.end(), bits.begin(),
                 [](double v) { return std::bit_cast<std::uint64_t>(v); });
  return bits;
}

TEST(SamplerKindTest, ToStringFromStringRoundTrip) {
  for (const SamplerKind kind : kAllKinds) {
    SamplerKind parsed = SamplerKind::kPseudoRandom;
    ASSERT_TRUE(FromString(ToString(kind), &parsed)) << ToString(kind);
    EXPECT_EQ(parsed, kind);
  }
  EXPECT_EQ(ToString(SamplerKind::kPseudoRandom), "pseudo_random");
  EXPECT_EQ(ToString(SamplerKind::kSobol), "sobol");
  EXPECT_EQ(ToString(SamplerKind::kLatinHypercube), "latin_hypercube");
  SamplerKind kind = SamplerKind::kSobol;
  EXPECT_FALSE(FromString("lhs", &kind));
  EXPECT_FALSE(FromString("Sobol", &kind));
  EXPECT_EQ(kind, SamplerKind::kSobol);
}

// Runs `construct` and expects std::invalid_argument whose message contains `message`.
template <typename F>
void ExpectInvalidArgument(F construct, const std::string& message) {
  try {
    construct();
    ADD_FAILURE() << "no exception; expected: " << message;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
  }
}

TEST(UnitSamplerTest, RejectsNegativeDimensions) {
  ExpectInvalidArgument([] { UnitSampler(SamplerKind::kPseudoRandom, -1, 1, 10); },
                        "dimensions = -1. Violated constraint: dimensions >= 0");
}

TEST(UnitSamplerTest, RejectsMoreSobolDimensionsThanBoostHas) {
  ExpectInvalidArgument([] { UnitSampler(SamplerKind::kSobol, 3668, 1, 10); },
                        "sobol dimensions = 3668. Violated constraint: dimensions <= 3667");
  // The largest supported size works, and its last dimension is a proper Sobol coordinate.
  const UnitSampler largest(SamplerKind::kSobol, UnitSampler::kMaxSobolDimensions, 1, 1024);
  std::vector<double> point(UnitSampler::kMaxSobolDimensions);
  std::vector<int> hits(1024, 0);
  for (std::uint64_t i = 0; i < 1024; ++i) {
    largest.Draw(i, point);
    ++hits[static_cast<int>(point.back() * 1024)];
  }
  EXPECT_EQ(*std::min_element(hits.begin(), hits.end()), 1);
  EXPECT_EQ(*std::max_element(hits.begin(), hits.end()), 1);
}

TEST(UnitSamplerTest, RejectsLatinHypercubeSampleCountOutOfRange) {
  ExpectInvalidArgument([] { UnitSampler(SamplerKind::kLatinHypercube, 2, 1, 0); },
                        "latin_hypercube sample_count = 0. Violated constraint: "
                        "1 <= sample_count < 2^32");
  ExpectInvalidArgument(
      [] { UnitSampler(SamplerKind::kLatinHypercube, 0, 1, std::uint64_t{1} << 32); },
      "latin_hypercube sample_count = 4294967296. Violated constraint");
}

TEST(UnitSamplerTest, DrawRejectsWrongSpanSizeAndIndexOutOfRange) {
  for (const SamplerKind kind : kAllKinds) {
    const UnitSampler sampler(kind, 3, 7, 10);
    std::vector<double> wrong(2);
    EXPECT_THROW(sampler.Draw(0, wrong), std::invalid_argument) << ToString(kind);
  }
  std::vector<double> out(3);
  EXPECT_THROW(UnitSampler(SamplerKind::kLatinHypercube, 3, 7, 10).Draw(10, out),
               std::out_of_range);
  EXPECT_THROW(UnitSampler(SamplerKind::kSobol, 3, 7, 10).Draw(std::uint64_t{1} << 52, out),
               std::out_of_range);
  // Pseudo-random and Sobol do not use sample_count: drawing past it is allowed.
  EXPECT_NO_THROW(UnitSampler(SamplerKind::kPseudoRandom, 3, 7, 10).Draw(1000, out));
  EXPECT_NO_THROW(UnitSampler(SamplerKind::kSobol, 3, 7, 10).Draw(1000, out));
}

TEST(UnitSamplerTest, ZeroDimensionsDrawsNothing) {
  for (const SamplerKind kind : kAllKinds) {
    const UnitSampler sampler(kind, 0, 7, 10);
    EXPECT_NO_THROW(sampler.Draw(3, std::span<double>()));
  }
}

TEST(UnitSamplerTest, SameSeedAndIndexGiveIdenticalBits) {
  for (const SamplerKind kind : kAllKinds) {
    const UnitSampler a(kind, 5, 42, 500);
    const UnitSampler b(kind, 5, 42, 500);
    EXPECT_EQ(Bits(DrawAll(a, 500)), Bits(DrawAll(b, 500))) << ToString(kind);
  }
}

TEST(UnitSamplerTest, CallOrderDoesNotMatter) {
  constexpr std::uint64_t n = 500;
  constexpr std::size_t d = 5;
  for (const SamplerKind kind : kAllKinds) {
    const UnitSampler sampler(kind, d, 42, n);
    const std::vector<double> forward = DrawAll(sampler, n);
    // Reverse order, then a scattered order (stride 7 is coprime with 500), each index
    // compared with its forward draw.
    std::vector<double> point(d);
    for (std::uint64_t k = 0; k < n; ++k) {
      for (const std::uint64_t i : {n - 1 - k, (7 * k + 3) % n}) {
        sampler.Draw(i, point);
        for (std::size_t j = 0; j < d; ++j) {
          ASSERT_EQ(std::bit_cast<std::uint64_t>(point[j]),
                    std::bit_cast<std::uint64_t>(forward[i * d + j]))
              << ToString(kind) << " index " << i << " dim " << j;
        }
      }
    }
  }
}

TEST(UnitSamplerTest, TwoThreadsGiveSingleThreadBits) {
  constexpr std::uint64_t n = 4000;
  constexpr std::size_t d = 6;
  for (const SamplerKind kind : kAllKinds) {
    const UnitSampler sampler(kind, d, 2024, n);
    const std::vector<double> single = DrawAll(sampler, n);
    // Thread t draws the indices i with i % 2 == t, interleaved in time with the other thread,
    // both reading the one shared sampler.
    std::vector<double> parallel(n * d);
    auto work = [&](std::uint64_t first) {
      for (std::uint64_t i = first; i < n; i += 2) {
        sampler.Draw(i, std::span<double>(parallel).subspan(i * d, d));
      }
    };
    std::thread t0(work, 0), t1(work, 1);
    t0.join();
    t1.join();
    EXPECT_EQ(Bits(parallel), Bits(single)) << ToString(kind);
  }
}

TEST(UnitSamplerTest, ValuesLieStrictlyInsideUnitInterval) {
  for (const SamplerKind kind : kAllKinds) {
    for (const std::uint64_t seed : {std::uint64_t{0}, std::uint64_t{1},
                                     std::numeric_limits<std::uint64_t>::max()}) {
      const UnitSampler sampler(kind, 7, seed, 2048);  // odd d: the last half Philox block
      for (const double u : DrawAll(sampler, 2048)) {
        ASSERT_GT(u, 0.0) << ToString(kind) << " seed " << seed;
        ASSERT_LT(u, 1.0) << ToString(kind) << " seed " << seed;
      }
    }
  }
  // A single Latin hypercube stratum is the whole interval.
  std::vector<double> one(3);
  UnitSampler(SamplerKind::kLatinHypercube, 3, 5, 1).Draw(0, one);
  for (const double u : one) EXPECT_TRUE(u > 0.0 && u < 1.0) << u;
}

TEST(UnitSamplerTest, PseudoRandomAndSobolArePrefixStable) {
  for (const SamplerKind kind : {SamplerKind::kPseudoRandom, SamplerKind::kSobol}) {
    const UnitSampler small(kind, 4, 99, 100);
    const UnitSampler large(kind, 4, 99, 1000);
    const std::vector<double> large_draws = DrawAll(large, 100);
    EXPECT_EQ(Bits(DrawAll(small, 100)), Bits(large_draws)) << ToString(kind);
  }
  // Latin hypercube is not, by construction: its strata are 1/N wide.
  const UnitSampler small(SamplerKind::kLatinHypercube, 4, 99, 100);
  const UnitSampler large(SamplerKind::kLatinHypercube, 4, 99, 1000);
  EXPECT_NE(Bits(DrawAll(small, 100)), Bits(DrawAll(large, 100)));
}

TEST(UnitSamplerTest, LeadingDimensionsDoNotDependOnDimensionCount) {
  // Adding a parameter at the end of a study leaves the draws of the others unchanged.
  for (const SamplerKind kind : kAllKinds) {
    const std::vector<double> three = DrawAll(UnitSampler(kind, 3, 5, 300), 300);
    const std::vector<double> eight = DrawAll(UnitSampler(kind, 8, 5, 300), 300);
    for (std::size_t i = 0; i < 300; ++i) {
      for (std::size_t j = 0; j < 3; ++j) {
        ASSERT_EQ(three[i * 3 + j], eight[i * 8 + j]) << ToString(kind) << " " << i << " " << j;
      }
    }
  }
}

TEST(UnitSamplerTest, DifferentSeedsDiffer) {
  for (const SamplerKind kind : kAllKinds) {
    const std::vector<double> a = DrawAll(UnitSampler(kind, 5, 1, 1000), 1000);
    const std::vector<double> b = DrawAll(UnitSampler(kind, 5, 2, 1000), 1000);
    int equal = 0;
    for (std::size_t k = 0; k < a.size(); ++k) equal += a[k] == b[k];
    // 52-bit values: a chance collision among 5000 pairs has probability ~1e-12. (Latin
    // hypercube strata may coincide, but the jitter makes the values differ.)
    EXPECT_EQ(equal, 0) << ToString(kind);
  }
}

struct ColumnStats {
  double mean;
  double variance;  // about the sample mean, divided by n
};

ColumnStats Column(const std::vector<double>& draws, std::size_t d, std::size_t column) {
  const std::size_t n = draws.size() / d;
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) sum += draws[i * d + column];
  const double mean = sum / n;
  double squares = 0.0;
  for (std::size_t i = 0; i < n; ++i) squares += std::pow(draws[i * d + column] - mean, 2);
  return {mean, squares / n};
}

TEST(UnitSamplerTest, PseudoRandomMomentsAndIndependence) {
  constexpr std::size_t n = 100000, d = 6;
  const std::vector<double> draws = DrawAll(UnitSampler(SamplerKind::kPseudoRandom, d, 7, n), n);
  // For iid U(0,1): sd(mean) = sqrt(1/12 / n) = 9.1e-4, sd(variance) = sqrt((1/80 - 1/144) / n)
  // = 2.4e-4 and sd(correlation) = 1/sqrt(n) = 3.2e-3; the tolerances are 5 sd (a false
  // failure about once in 10^6 runs; the seed is fixed, so the test is deterministic anyway).
  const double mean_tol = 5 * std::sqrt(1.0 / 12 / n);
  const double var_tol = 5 * std::sqrt((1.0 / 80 - 1.0 / 144) / n);
  const double corr_tol = 5 / std::sqrt(double{n});
  for (std::size_t j = 0; j < d; ++j) {
    const ColumnStats s = Column(draws, d, j);
    EXPECT_NEAR(s.mean, 0.5, mean_tol) << "dim " << j;
    EXPECT_NEAR(s.variance, 1.0 / 12, var_tol) << "dim " << j;
  }
  // Correlations: dims (0, 1) share a Philox block, (1, 2) do not, and consecutive indices
  // differ only in the counter; none may be correlated.
  const auto correlation = [&](auto x, auto y, std::size_t count) {
    double sxy = 0.0;
    for (std::size_t i = 0; i < count; ++i) sxy += (x(i) - 0.5) * (y(i) - 0.5);
    return sxy / count * 12.0;
  };
  for (const auto& [a, b] : {std::pair<std::size_t, std::size_t>{0, 1}, {1, 2}, {4, 5}}) {
    EXPECT_NEAR(correlation([&](std::size_t i) { return draws[i * d + a]; },
                            [&](std::size_t i) { return draws[i * d + b]; }, n),
                0.0, corr_tol)
        << "dims " << a << ", " << b;
  }
  EXPECT_NEAR(correlation([&](std::size_t i) { return draws[i * d]; },
                          [&](std::size_t i) { return draws[(i + 1) * d]; }, n - 1),
              0.0, corr_tol);
}

TEST(UnitSamplerTest, StratifiedMomentsAreWithinOneStratum) {
  // With exactly one point in each of N cells of width 1/N per dimension (Latin hypercube by
  // construction, Sobol for N = 2^m), the column mean is within 1/(2N) of 1/2 and the variance
  // within 1/N of 1/12, for every seed: deterministic bounds, far tighter than Monte Carlo's.
  constexpr std::size_t d = 5;
  for (const SamplerKind kind : {SamplerKind::kLatinHypercube, SamplerKind::kSobol}) {
    for (const std::uint64_t seed : {1, 2, 3}) {
      constexpr std::size_t n = 16384;
      const std::vector<double> draws = DrawAll(UnitSampler(kind, d, seed, n), n);
      for (std::size_t j = 0; j < d; ++j) {
        const ColumnStats s = Column(draws, d, j);
        EXPECT_NEAR(s.mean, 0.5, 0.5 / n) << ToString(kind) << " dim " << j;
        EXPECT_NEAR(s.variance, 1.0 / 12, 1.0 / n) << ToString(kind) << " dim " << j;
      }
    }
  }
}

TEST(UnitSamplerTest, LatinHypercubeHitsEveryStratumOnce) {
  for (const std::uint64_t n : {1, 2, 3, 1000, 4099}) {
    constexpr std::size_t d = 5;
    const std::vector<double> draws =
        DrawAll(UnitSampler(SamplerKind::kLatinHypercube, d, 11, n), n);
    for (std::size_t j = 0; j < d; ++j) {
      std::vector<int> hits(n, 0);
      for (std::size_t i = 0; i < n; ++i) {
        const double stratum = std::floor(draws[i * d + j] * static_cast<double>(n));
        ASSERT_GE(stratum, 0.0);
        ASSERT_LT(stratum, static_cast<double>(n));
        ++hits[static_cast<std::size_t>(stratum)];
      }
      EXPECT_EQ(std::count(hits.begin(), hits.end(), 1), static_cast<std::ptrdiff_t>(n))
          << "n " << n << " dim " << j;
    }
  }
  // The permutations of different dimensions differ (they are paired at random).
  const std::vector<double> draws = DrawAll(UnitSampler(SamplerKind::kLatinHypercube, 2, 11, 1000), 1000);
  int same_stratum = 0;
  for (std::size_t i = 0; i < 1000; ++i) {
    same_stratum += std::floor(draws[2 * i] * 1000) == std::floor(draws[2 * i + 1] * 1000);
  }
  EXPECT_LT(same_stratum, 10);  // a random pairing has 1 match on average
}

// Sobol coordinates are (k + 0.5) / 2^52; recover k.
std::uint64_t SobolInteger(double u) {
  return static_cast<std::uint64_t>(std::ldexp(u, 52));  // exact: u * 2^52 = k + 0.5
}

TEST(UnitSamplerTest, SobolIsBoostSequenceXorShift) {
  // Point 0 is the origin, so Draw(0) is the shift itself and XOR-ing it out of Draw(i)
  // leaves the plain Sobol' point i, which boost::random::sobol emits as its i-th vector
  // (its first output is point 1). Checks the direction-number extraction and Gray code.
  constexpr std::size_t d = 10;
  for (const std::uint64_t seed : {3, 4}) {
    const UnitSampler sampler(SamplerKind::kSobol, d, seed, 4096);
    std::vector<double> origin(d), point(d);
    sampler.Draw(0, origin);
    boost::random::sobol engine(d);
    for (std::uint64_t i = 1; i < 4096; ++i) {
      sampler.Draw(i, point);
      for (std::size_t j = 0; j < d; ++j) {
        const std::uint64_t expected = engine() >> 12;
        ASSERT_EQ(SobolInteger(point[j]) ^ SobolInteger(origin[j]), expected)
            << "index " << i << " dim " << j;
      }
    }
  }
}

TEST(UnitSamplerTest, ShiftedSobolKeepsNetProperty) {
  // The first 2^m points of a Sobol' sequence in every single dimension put exactly one point
  // in each interval [a / 2^m, (a + 1) / 2^m), and its first two dimensions form a
  // (0, m, 2)-net: every elementary box of area 2^-m, [a / 2^k, (a+1) / 2^k) x
  // [b / 2^(m-k), (b+1) / 2^(m-k)), holds exactly one point. A digital shift must keep both.
  constexpr int m = 10;
  constexpr std::size_t n = std::size_t{1} << m, d = 16;
  for (const std::uint64_t seed : {0, 1, 77}) {
    const std::vector<double> draws = DrawAll(UnitSampler(SamplerKind::kSobol, d, seed, n), n);
    for (std::size_t j = 0; j < d; ++j) {
      std::vector<int> hits(n, 0);
      for (std::size_t i = 0; i < n; ++i) ++hits[static_cast<std::size_t>(draws[i * d + j] * n)];
      EXPECT_EQ(std::count(hits.begin(), hits.end(), 1), static_cast<std::ptrdiff_t>(n))
          << "seed " << seed << " dim " << j;
    }
    for (int k = 0; k <= m; ++k) {
      std::vector<int> boxes(n, 0);
      for (std::size_t i = 0; i < n; ++i) {
        const std::size_t a = static_cast<std::size_t>(std::ldexp(draws[i * d], k));
        const std::size_t b = static_cast<std::size_t>(std::ldexp(draws[i * d + 1], m - k));
        ++boxes[(a << (m - k)) | b];
      }
      EXPECT_EQ(std::count(boxes.begin(), boxes.end(), 1), static_cast<std::ptrdiff_t>(n))
          << "seed " << seed << " boxes 2^-" << k << " x 2^-" << (m - k);
    }
  }
}

// L2-star discrepancy by Warnock's closed form:
// T^2 = 3^-d - 2^(1-d)/N sum_i prod_k (1 - x_ik^2) + 1/N^2 sum_i sum_j prod_k (1 - max(x_ik, x_jk)).
double L2StarDiscrepancy(const std::vector<double>& x, std::size_t d) {
  const std::size_t n = x.size() / d;
  double single = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    double product = 1.0;
    for (std::size_t k = 0; k < d; ++k) product *= 1.0 - x[i * d + k] * x[i * d + k];
    single += product;
  }
  double pairs = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      double product = 1.0;
      for (std::size_t k = 0; k < d; ++k) product *= 1.0 - std::max(x[i * d + k], x[j * d + k]);
      pairs += product;
    }
  }
  const double squared = std::pow(3.0, -double(d)) - std::pow(2.0, 1.0 - double(d)) / n * single +
                         pairs / (double(n) * n);
  return std::sqrt(squared);
}

TEST(UnitSamplerTest, SobolHasLowerDiscrepancyThanPseudoRandom) {
  // N = 1024 points in d = 4. For iid points E[T^2] = (2^-d - 3^-d) / N, i.e. an rms T of
  // 7.0e-3. Measured, seeds 1..5:
  //   sobol           1.312e-3 1.328e-3 1.312e-3 1.314e-3 1.329e-3
  //   pseudo_random   6.041e-3 5.602e-3 5.432e-3 8.088e-3 6.478e-3   (rms 6.4e-3)
  //   latin_hypercube 4.875e-3 5.449e-3 4.167e-3 4.206e-3 4.452e-3
  // (the unshifted Sobol' points 0..1023 give 1.41e-3), so Sobol is 4-6x lower for every seed.
  // Over seeds 0..199: pseudo-random rms 6.99e-3 (theory 7.00e-3), min 4.5e-3, relative sd of
  // T^2 0.50; Sobol 1.29e-3 .. 1.36e-3; Latin hypercube rms 4.9e-3. The bounds below hold for
  // all of those with a margin of 1.6x or more.
  constexpr std::size_t n = 1024, d = 4;
  const double iid_rms = std::sqrt((std::pow(2.0, -4) - std::pow(3.0, -4)) / n);
  double random_sum_sq = 0.0;
  for (const std::uint64_t seed : {1, 2, 3, 4, 5}) {
    const double sobol =
        L2StarDiscrepancy(DrawAll(UnitSampler(SamplerKind::kSobol, d, seed, n), n), d);
    const double random =
        L2StarDiscrepancy(DrawAll(UnitSampler(SamplerKind::kPseudoRandom, d, seed, n), n), d);
    const double lhs =
        L2StarDiscrepancy(DrawAll(UnitSampler(SamplerKind::kLatinHypercube, d, seed, n), n), d);
    RecordProperty("seed_" + std::to_string(seed),
                   "sobol " + std::to_string(sobol) + " pseudo_random " + std::to_string(random) +
                       " latin_hypercube " + std::to_string(lhs));
    EXPECT_LT(sobol, 0.5 * random) << "seed " << seed;
    EXPECT_LT(sobol, 0.3 * iid_rms) << "seed " << seed;
    random_sum_sq += random * random;
  }
  // The pseudo-random points behave like iid ones: rms over 5 seeds within 40% of theory
  // (T^2 of one seed scatters by ~50%, so the rms of five by ~11%: 40% is > 3 sd).
  EXPECT_NEAR(std::sqrt(random_sum_sq / 5), iid_rms, 0.4 * iid_rms);
}

}  // namespace
}  // namespace perch
