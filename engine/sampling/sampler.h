// UnitSampler: the points in (0, 1)^d that a Monte Carlo batch maps through each parameter's
// Distribution::Quantile; pseudo-random (Philox), randomised Sobol and Latin hypercube designs.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/enum_names.h"

namespace perch {

enum class SamplerKind {
  // Philox4x32-10 (Random123), a counter-based generator: the value for (seed, index, dimension)
  // is a pure function of those three numbers. Prefix stable; sample_count is not used.
  kPseudoRandom,
  // Sobol' points with the Joe-Kuo direction numbers of boost::random::sobol, randomised by a
  // seeded digital shift. Prefix stable; sample_count is not used. Balance properties are exact
  // for the first 2^m points, so a power-of-two sample count is best.
  kSobol,
  // One point per stratum 1/N in every dimension, strata paired by seeded permutations and a
  // seeded jitter inside each stratum. Depends on sample_count N by nature: NOT prefix stable.
  kLatinHypercube,
};

inline constexpr EnumName<SamplerKind> kSamplerKindNames[] = {{SamplerKind::kPseudoRandom, "pseudo_random"},
                                                               {SamplerKind::kSobol, "sobol"},
                                                               {SamplerKind::kLatinHypercube, "latin_hypercube"}};
constexpr std::span<const EnumName<SamplerKind>> NamesOf(SamplerKind) { return kSamplerKindNames; }

// Latin hypercube keeps one 32-bit stratum per (dimension, sample): the loader refuses a design
// that would need more memory than this for them (engine/study/study_reader.cc).
inline constexpr std::uint64_t kMaxLatinHypercubeBytes = std::uint64_t{4} << 30;  // 4 GiB

// Draws sample `index` of a design as `dimensions` values strictly inside (0, 1).
//
// Immutable after construction, so one instance may be shared by any number of threads. Draw
// depends only on (kind, seed, dimensions, sample_count, index): never on call order, thread
// count or earlier calls, so a batch gives identical bits on 1 or N threads and any single
// sample can be replayed from (seed, index) alone. Every random choice (Philox draws for the
// pseudo-random values, the Sobol shift, the Latin hypercube permutations and jitter) comes from
// Philox keyed by the seed, with a separate counter stream for each use so that, e.g., a Latin
// hypercube jitter is not correlated with a pseudo-random draw of the same seed.
class UnitSampler {
 public:
  // Boost's Joe-Kuo table covers this many Sobol dimensions.
  static constexpr int kMaxSobolDimensions = 3667;
  // Sobol values carry 52 bits (see Draw), so point 2^52 would repeat point 0.
  static constexpr std::uint64_t kMaxSobolSamples = std::uint64_t{1} << 52;

  // dimensions >= 0 (0 is allowed: a study whose parameters are all Fixed draws nothing).
  // kSobol: dimensions <= kMaxSobolDimensions. kLatinHypercube: 1 <= sample_count < 2^32, and
  // construction precomputes one permutation per dimension, i.e. 4 * sample_count * dimensions
  // bytes (80 MB for 10^6 samples in 20 dimensions) and O(sample_count * dimensions) time.
  // Throws std::invalid_argument naming the violated constraint.
  UnitSampler(SamplerKind kind, int dimensions, std::uint64_t seed, std::uint64_t sample_count);

  // Writes sample `index` to unit_out, which must hold exactly dimensions() values; every
  // value lies strictly inside (0, 1), so Quantile never sees 0 or 1. Allocation-free.
  // Throws std::invalid_argument on a wrong span size and std::out_of_range for
  // index >= sample_count (kLatinHypercube) or index >= kMaxSobolSamples (kSobol); these are
  // programmer errors and are checked always.
  //
  // kPseudoRandom: dimension pair (2k, 2k+1) is Philox4x32-10 of key = seed and counter =
  //   (index, k, stream), each value from 64 random bits at the midpoint of one of 2^52 cells.
  // kSobol: Sobol' point `index` (point 0 is the origin, as in the Joe-Kuo construction; unlike
  //   boost::random::sobol, whose first output is point 1: starting at the origin is what makes
  //   points [0, 2^m) a (t, m, d)-net), XOR-ed coordinate-wise with a 64-bit shift per dimension
  //   drawn from Philox(seed). The random digital shift keeps the net property (XOR with a
  //   constant permutes the elementary intervals of every resolution, so each still holds
  //   exactly as many points) while making every point uniformly distributed over the cells,
  //   so the estimate from one seed is unbiased and independent seeds give independent
  //   replicates for an error bar. The top 52 bits of the shifted integer k map to
  //   (k + 0.5) / 2^52, the cell midpoint, so 0 and 1 never occur.
  //   Cost: O(dimensions * 52) XORs from the direction numbers, which the constructor extracts
  //   once from boost::random::sobol (52 * dimensions 64-bit words); Draw uses the Gray-code
  //   form x(i) = XOR of direction[r] over the set bits r of i ^ (i >> 1), which is exactly
  //   what boost's seed(i - 1) computes, without the per-call engine state or allocation.
  // kLatinHypercube: (permutation_d[index] + jitter) / N, the jitter in (0, 1) from
  //   Philox(seed, index, d). Guaranteed: floor(value * N) == permutation_d[index] exactly in
  //   double arithmetic, so each of the N strata of each dimension holds exactly one sample.
  void Draw(std::uint64_t index, std::span<double> unit_out) const;

  SamplerKind kind() const { return kind_; }
  int dimensions() const { return dimensions_; }
  std::uint64_t seed() const { return seed_; }
  std::uint64_t sample_count() const { return sample_count_; }

 private:
  void DrawPseudoRandom(std::uint64_t index, std::span<double> unit_out) const;
  void DrawSobol(std::uint64_t index, std::span<double> unit_out) const;
  void DrawLatinHypercube(std::uint64_t index, std::span<double> unit_out) const;

  // Bits of a Sobol coordinate that reach the double (Draw's (k + 0.5) / 2^52).
  static constexpr int kSobolBits = 52;

  SamplerKind kind_;
  int dimensions_;
  std::uint64_t seed_;
  std::uint64_t sample_count_;

  // kSobol: sobol_directions_[d * kSobolBits + r] is direction number r of dimension d (64-bit,
  // most significant bit first); sobol_shift_[d] is the digital shift of dimension d.
  std::vector<std::uint64_t> sobol_directions_;
  std::vector<std::uint64_t> sobol_shift_;
  // kLatinHypercube: lhs_permutation_[d * sample_count_ + i] is the stratum of sample i in
  // dimension d (32-bit to halve the memory; sample_count < 2^32 is enforced).
  std::vector<std::uint32_t> lhs_permutation_;
};


}  // namespace perch
