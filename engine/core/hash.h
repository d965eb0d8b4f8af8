// The one content hash of perch: FNV-1a 64 over bytes, written as 16 hex digits. It identifies a
// resolved study (summary.json's config_hash, the records' identity line, baselines) and checksums
// records chunks; it is not cryptographic, only a guard against mix-ups and torn writes.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace perch {

inline constexpr std::uint64_t kFnv1aOffsetBasis = 1469598103934665603ull;

// FNV-1a 64 of `bytes`, continuing from `state` (pass the previous result to hash in pieces).
std::uint64_t Fnv1a64(std::string_view bytes, std::uint64_t state = kFnv1aOffsetBasis);

// Fnv1a64 as 16 lower-case hex digits.
std::string HashHex(std::uint64_t hash);

// HashHex(Fnv1a64(text)): identifies a resolved study.
inline std::string ConfigHash(std::string_view text) { return HashHex(Fnv1a64(text)); }

}  // namespace perch
