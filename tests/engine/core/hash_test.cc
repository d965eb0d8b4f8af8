// perch's FNV-1a 64 (engine/core/hash.h: the FNV prime, perch's own offset basis) against values
// computed independently, in Python:
//   h = 1469598103934665603
//   for c in data: h = ((h ^ c) * 1099511628211) % 2**64
#include "engine/core/hash.h"

#include <gtest/gtest.h>

namespace perch {
namespace {

TEST(HashTest, Fnv1a64MatchesAnIndependentComputation) {
  EXPECT_EQ(Fnv1a64(""), 0x14650fb0739d0383ull);
  EXPECT_EQ(Fnv1a64("a"), 0x44bd8ad473cd9906ull);
  EXPECT_EQ(Fnv1a64("foobar"), 0x88fad7c0a8ff07f2ull);
}

TEST(HashTest, TheOffsetBasisIsPerchsNotTheStandards) {
  // Every stored config_hash and chunk checksum depends on it (hash.h says why it stays).
  EXPECT_EQ(kFnv1aOffsetBasis, 1469598103934665603ull);
  EXPECT_NE(kFnv1aOffsetBasis, 0xcbf29ce484222325ull);
}

TEST(HashTest, HashingInPiecesEqualsHashingTheWhole) {
  EXPECT_EQ(Fnv1a64("bar", Fnv1a64("foo")), Fnv1a64("foobar"));
}

TEST(HashTest, HexIsSixteenLowerCaseDigits) {
  EXPECT_EQ(HashHex(0x88fad7c0a8ff07f2ull), "88fad7c0a8ff07f2");
  EXPECT_EQ(HashHex(1), "0000000000000001");
  EXPECT_EQ(ConfigHash("foobar"), "88fad7c0a8ff07f2");
}

}  // namespace
}  // namespace perch
