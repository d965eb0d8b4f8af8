#include "engine/core/philox_streams.h"

#include <stdexcept>

#include <Random123/uniform.hpp>

#include "engine/core/statistics.h"

namespace perch {

Philox::key_type KeyFromSeed(std::uint64_t seed) {
  return {{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)}};
}

Philox::ctr_type PhiloxBlock(const Philox::key_type& key, std::uint64_t a, std::uint32_t b, PhiloxStream stream) {
  const Philox::ctr_type counter = {
      {static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(a >> 32), b, stream}};
  return Philox()(counter, key);
}

std::uint64_t Word64(const Philox::ctr_type& block, int half) {
  return (std::uint64_t{block[2 * half]} << 32) | block[2 * half + 1];
}

double UnitFromBits(std::uint64_t bits) { return r123::u01fixedpt<double>(bits); }

void SensorNoiseNormals(std::uint64_t seed, std::uint64_t sample_index, std::uint64_t tick, std::span<double, 6> out) {
  if (tick >= (std::uint64_t{1} << 32) / 3) throw std::out_of_range("SensorNoiseNormals: tick beyond 2^32 / 3");
  const Philox::key_type key = KeyFromSeed(seed);
  for (std::uint32_t j = 0; j < 3; ++j) {
    const Philox::ctr_type block = PhiloxBlock(key, sample_index, static_cast<std::uint32_t>(3 * tick) + j, kSensorNoiseStream);
    out[2 * j] = StandardNormalQuantile(UnitFromBits(Word64(block, 0)));
    out[2 * j + 1] = StandardNormalQuantile(UnitFromBits(Word64(block, 1)));
  }
}

}  // namespace perch
