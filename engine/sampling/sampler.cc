#include "engine/sampling/sampler.h"

#include <bit>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <utility>

#include <boost/random/sobol.hpp>

#include "engine/core/philox_streams.h"
#include "engine/sampling/distribution.h"

namespace perch {
namespace {

static_assert(UnitSampler::kMaxSobolDimensions == BOOST_RANDOM_SOBOL_MAX_DIMENSION,
              "boost::random::sobol's direction table changed size");


// Sequential 32-bit words from consecutive Philox blocks (a, b, stream) for a = 0, 1, ...:
// a reproducible stream for the construction-time Fisher-Yates shuffles.
class PhiloxWords {
 public:
  PhiloxWords(const Philox::key_type& key, std::uint32_t b, PhiloxStream stream)
      : key_(key), b_(b), stream_(stream) {}

  std::uint32_t Next() {
    if (lane_ == 4) {
      block_ = PhiloxBlock(key_, counter_++, b_, stream_);
      lane_ = 0;
    }
    return block_[lane_++];
  }

  // Uniform on [0, range) without modulo bias (Lemire, "Fast random integer generation in an
  // interval", ACM TOMACS 2019): multiply-shift, rejecting the few low products that would
  // over-represent some outputs.
  std::uint32_t Below(std::uint32_t range) {
    std::uint64_t product = std::uint64_t{Next()} * range;
    std::uint32_t low = static_cast<std::uint32_t>(product);
    if (low < range) {
      const std::uint32_t threshold = (0u - range) % range;
      while (low < threshold) {
        product = std::uint64_t{Next()} * range;
        low = static_cast<std::uint32_t>(product);
      }
    }
    return static_cast<std::uint32_t>(product >> 32);
  }

 private:
  Philox::key_type key_;
  std::uint32_t b_;
  PhiloxStream stream_;
  std::uint64_t counter_ = 0;
  Philox::ctr_type block_{};
  int lane_ = 4;
};

[[noreturn]] void Reject(const std::string& message) {
  throw std::invalid_argument("UnitSampler: " + message);
}

}  // namespace

UnitSampler::UnitSampler(SamplerKind kind, int dimensions, std::uint64_t seed,
                         std::uint64_t sample_count)
    : kind_(kind), dimensions_(dimensions), seed_(seed), sample_count_(sample_count) {
  if (dimensions < 0) {
    Reject("dimensions = " + std::to_string(dimensions) +
           ". Violated constraint: dimensions >= 0");
  }
  const std::size_t dims = static_cast<std::size_t>(dimensions);
  const Philox::key_type key = KeyFromSeed(seed);
  switch (kind) {
    case SamplerKind::kPseudoRandom: return;  // nothing to precompute
    case SamplerKind::kSobol: {
      if (dimensions > kMaxSobolDimensions) {
        Reject("sobol dimensions = " + std::to_string(dimensions) +
               ". Violated constraint: dimensions <= " + std::to_string(kMaxSobolDimensions) +
               " (the Joe-Kuo direction numbers in boost::random::sobol)");
      }
      if (dimensions == 0) return;  // boost::random::sobol rejects 0 dimensions
      // boost's seed(s) leaves the engine at Sobol' point s + 1, i.e. the XOR of the
      // direction numbers over the set bits of the Gray code g(s + 1). Point
      // s + 1 = 2^(r+1) - 1 has g = 2^r, so its coordinates are direction number r itself.
      boost::random::sobol engine(dims);
      sobol_directions_.resize(dims * kSobolBits);
      for (int r = 0; r < kSobolBits; ++r) {
        engine.seed((std::uint64_t{1} << (r + 1)) - 2);
        for (std::size_t d = 0; d < dims; ++d) sobol_directions_[d * kSobolBits + r] = engine();
      }
      sobol_shift_.resize(dims);
      for (std::size_t d = 0; d < dims; ++d) {
        sobol_shift_[d] = Word64(PhiloxBlock(key, d, 0, kSobolShiftStream), 0);
      }
      return;
    }
    case SamplerKind::kLatinHypercube: {
      if (sample_count == 0 || sample_count > 0xFFFFFFFFu) {
        Reject("latin_hypercube sample_count = " + std::to_string(sample_count) +
               ". Violated constraint: 1 <= sample_count < 2^32");
      }
      const std::uint32_t n = static_cast<std::uint32_t>(sample_count);
      lhs_permutation_.resize(dims * n);
      for (std::size_t d = 0; d < dims; ++d) {
        const auto begin = lhs_permutation_.begin() + static_cast<std::ptrdiff_t>(d * n);
        std::iota(begin, begin + n, std::uint32_t{0});
        // Fisher-Yates from Philox(seed, d): a uniformly random permutation, identical on
        // every machine (std::shuffle's algorithm is unspecified and differs by library).
        PhiloxWords words(key, static_cast<std::uint32_t>(d), kLhsPermutationStream);
        for (std::uint32_t i = n - 1; i > 0; --i) {
          std::swap(begin[i], begin[words.Below(i + 1)]);
        }
      }
      return;
    }
  }
  Reject("kind = " + std::to_string(static_cast<int>(kind)) +
         ". Violated constraint: kind is a SamplerKind");
}

void UnitSampler::Draw(std::uint64_t index, std::span<double> unit_out) const {
  if (unit_out.size() != static_cast<std::size_t>(dimensions_)) {
    throw std::invalid_argument("UnitSampler::Draw: unit_out.size() = " +
                                std::to_string(unit_out.size()) +
                                ". Violated constraint: unit_out.size() == dimensions = " +
                                std::to_string(dimensions_));
  }
  switch (kind_) {
    case SamplerKind::kPseudoRandom: return DrawPseudoRandom(index, unit_out);
    case SamplerKind::kSobol: return DrawSobol(index, unit_out);
    case SamplerKind::kLatinHypercube: return DrawLatinHypercube(index, unit_out);
  }
}

void UnitSampler::DrawPseudoRandom(std::uint64_t index, std::span<double> unit_out) const {
  const Philox::key_type key = KeyFromSeed(seed_);
  for (std::size_t d = 0; d < unit_out.size(); d += 2) {
    const Philox::ctr_type block =
        PhiloxBlock(key, index, static_cast<std::uint32_t>(d / 2), kPseudoRandomStream);
    unit_out[d] = UnitFromBits(Word64(block, 0));
    if (d + 1 < unit_out.size()) unit_out[d + 1] = UnitFromBits(Word64(block, 1));
  }
}

void UnitSampler::DrawSobol(std::uint64_t index, std::span<double> unit_out) const {
  if (index >= kMaxSobolSamples) {
    throw std::out_of_range("UnitSampler::Draw: sobol index = " + std::to_string(index) +
                            ". Violated constraint: index < 2^52");
  }
  const std::uint64_t gray = index ^ (index >> 1);
  for (std::size_t d = 0; d < unit_out.size(); ++d) {
    const std::uint64_t* directions = &sobol_directions_[d * kSobolBits];
    std::uint64_t x = sobol_shift_[d];
    for (std::uint64_t bits = gray; bits != 0; bits &= bits - 1) {
      x ^= directions[std::countr_zero(bits)];
    }
    unit_out[d] = UnitFromBits(x);
  }
}

void UnitSampler::DrawLatinHypercube(std::uint64_t index, std::span<double> unit_out) const {
  if (index >= sample_count_) {
    throw std::out_of_range("UnitSampler::Draw: latin_hypercube index = " +
                            std::to_string(index) + ". Violated constraint: index < " +
                            "sample_count = " + std::to_string(sample_count_));
  }
  const Philox::key_type key = KeyFromSeed(seed_);
  const double n = static_cast<double>(sample_count_);
  for (std::size_t d = 0; d < unit_out.size(); ++d) {
    const std::uint32_t stratum = lhs_permutation_[d * sample_count_ + index];
    const Philox::ctr_type block =
        PhiloxBlock(key, index, static_cast<std::uint32_t>(d / 2), kLhsJitterStream);
    const double jitter = UnitFromBits(Word64(block, static_cast<int>(d % 2)));
    double u = (stratum + jitter) / n;
    // The rounding of the sum and the division can land u on a stratum edge; step it back by
    // ulps (one or two at most) so floor(u * n) == stratum holds exactly, which also keeps
    // u < 1. u * n moves by less than 1 per ulp of u for n < 2^32, so no stratum is skipped.
    while (std::floor(u * n) > stratum) u = std::nextafter(u, 0.0);
    while (std::floor(u * n) < stratum) u = std::nextafter(u, 1.0);
    unit_out[d] = u;
  }
}


}  // namespace perch
