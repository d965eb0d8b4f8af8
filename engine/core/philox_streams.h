// The Philox4x32-10 streams of perch (Random123): one registry of what each counter stream is for, so
// that no two uses of a seed ever read the same block, the block itself, and the draws made
// directly from it (the sensor noise of a discrete flight computer). Everything random in perch is
// a pure function of (seed, counter): results never depend on threads, ranks or call order.
#pragma once

#include <cstdint>
#include <span>

#include <Random123/philox.h>

namespace perch {

using Philox = r123::Philox4x32;  // Philox4x32-10

// The last counter word: which use a block belongs to (a Latin hypercube jitter must not equal a
// pseudo-random draw of the same seed). Add a stream here, never reuse a number.
enum PhiloxStream : std::uint32_t {
  kPseudoRandomStream = 1,    // engine/sampling/sampler.h, UnitSampler::kPseudoRandom
  kSobolShiftStream = 2,      // the random digital shift of the Sobol' design
  kLhsPermutationStream = 3,  // the Latin hypercube's per-dimension permutations
  kLhsJitterStream = 4,       // the Latin hypercube's position inside each stratum
  kSensorNoiseStream = 5,     // SensorNoiseNormals below
};

Philox::key_type KeyFromSeed(std::uint64_t seed);

// One Philox block: counter = (a low, a high, b, stream).
Philox::ctr_type PhiloxBlock(const Philox::key_type& key, std::uint64_t a, std::uint32_t b, PhiloxStream stream);

// Words 2 half and 2 half + 1 of a block as one 64-bit value.
std::uint64_t Word64(const Philox::ctr_type& block, int half);

// 64 random bits to the midpoint of one of 2^52 equal cells of (0, 1): (k + 0.5) / 2^52 with k
// the top 52 bits. Exact in double, never 0 or 1, and symmetric about 1/2.
double UnitFromBits(std::uint64_t bits);

// Six independent standard normal values for tick `tick` of run `sample_index` (the sensor noise of
// a discrete flight computer, engine/core/flight_computer.h): Philox4x32-10 keyed by the seed, counter
// (sample_index, 3 tick + j, kSensorNoiseStream) for j = 0, 1, 2, each block giving two 64-bit
// uniforms mapped through the normal quantile (StandardNormalQuantile, in double). A pure function
// of its arguments, so noise never depends on threads or on which controller is run; every
// controller of a sample sees the same noise, as the common random numbers of the paired
// statistics want.
void SensorNoiseNormals(std::uint64_t seed, std::uint64_t sample_index, std::uint64_t tick, std::span<double, 6> out);

}  // namespace perch
