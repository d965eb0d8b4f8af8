// The one content hash of perch: FNV-1a 64 over bytes, written as 16 hex digits. It identifies a
// resolved study (summary.json's config_hash, the records' identity line, baselines) and checksums
// records chunks; it is not cryptographic, only a guard against mix-ups and torn writes.
//
// The offset basis is NOT the FNV standard's 14695981039346656037 (0xcbf29ce484222325): perch's
// first implementation lost its last digit, 1469598103934665603 (0x14650fb0739d0383), and every
// config_hash, records.chunks checksum and baseline written since uses it. It mixes as well as the
// standard one (FNV's quality comes from the prime), so it is kept: switching would make every
// existing run folder unresumable and every baseline fail its checksum. Anyone recomputing perch's
// hashes elsewhere must use this basis; tests/engine/core/hash_test.cc pins it.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace perch {

inline constexpr std::uint64_t kFnv1aOffsetBasis = 1469598103934665603ull;  // see above: not the standard

// FNV-1a 64 of `bytes`, continuing from `state` (pass the previous result to hash in pieces).
std::uint64_t Fnv1a64(std::string_view bytes, std::uint64_t state = kFnv1aOffsetBasis);

// Fnv1a64 as 16 lower-case hex digits.
std::string HashHex(std::uint64_t hash);

// HashHex(Fnv1a64(text)): identifies a resolved study.
inline std::string ConfigHash(std::string_view text) { return HashHex(Fnv1a64(text)); }

}  // namespace perch
