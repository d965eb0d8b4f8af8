// Checked JSON reading (reports/files/json_fields.h): a value of the wrong type or range is a
// JsonFieldError naming the file and key, never nlohmann's exception or a silent truncation.
#include "reports/files/json_fields.h"

#include <functional>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "reports/files/shard_info.h"

namespace perch {
namespace {

using ::testing::HasSubstr;

std::string FailureOf(const std::function<void()>& read) {
  try {
    read();
  } catch (const JsonFieldError& e) {
    return e.what();
  }
  return "";
}

TEST(JsonFieldsTest, EachAccessorChecksTypeAndRangeNamingFileAndKey) {
  const JsonFields f("x.json");
  const nlohmann::json doc = nlohmann::json::parse(
      R"({"n": "ten", "big": 1099511627776, "neg": -1, "seed": 18446744073709551615, "flag": 1, "list": {}})");
  EXPECT_THAT(FailureOf([&] { f.Integer(doc, "n", "", 0, 10); }), HasSubstr("x.json: field n = \"ten\". Expected an integer"));
  EXPECT_THAT(FailureOf([&] { f.Integer(doc, "big", "", 1, 2147483647); }),
              HasSubstr("field big = 1099511627776. Expected an integer, 1 <= big <= 2147483647"));
  EXPECT_THAT(FailureOf([&] { f.Count(doc, "neg", ""); }), HasSubstr("field neg = -1 is not a count"));
  EXPECT_EQ(f.Unsigned(doc, "seed", ""), UINT64_MAX);
  EXPECT_THAT(FailureOf([&] { f.Unsigned(doc, "neg", ""); }), HasSubstr("field neg = -1. Expected an integer"));
  EXPECT_THAT(FailureOf([&] { f.Boolean(doc, "flag", ""); }), HasSubstr("field flag = 1. Expected true or false"));
  EXPECT_THAT(FailureOf([&] { f.Array(doc, "list", ""); }), HasSubstr("field list is not a list"));
  EXPECT_THAT(FailureOf([&] { f.Number(doc, "absent", "a."); }), HasSubstr("missing field a.absent"));
}

// shard.json of a shard perch wrote, then edited: `shards: 2^40` was read as 0 ("shard(s) beyond 0
// of 0 missing") and a string where a number belongs ended as "internal error".
TEST(JsonFieldsTest, ShardJsonIsReadFieldByField) {
  ShardInfo shard;
  shard.shard = 1;
  shard.shards = 2;
  shard.end_sample = 20;
  shard.complete = true;
  const nlohmann::json good = ToJson(shard);
  ShardInfo back;
  Status read = FromJson(good, &back);
  ASSERT_TRUE(read.ok()) << read.message;
  EXPECT_EQ(back.shards, 2);
  nlohmann::json edited = good;
  edited["shards"] = std::int64_t{1} << 40;
  read = FromJson(edited, &back);
  EXPECT_EQ(read.code, StatusCode::kBadInput);
  EXPECT_THAT(read.message, HasSubstr("field shards = 1099511627776. Expected an integer, 1 <= shards <= 2147483647"));
  edited = good;
  edited["first_sample"] = "zero";
  read = FromJson(edited, &back);
  EXPECT_EQ(read.code, StatusCode::kBadInput);
  EXPECT_THAT(read.message, HasSubstr("field first_sample = \"zero\""));
  edited = good;
  edited["shard"] = 3;
  read = FromJson(edited, &back);
  EXPECT_EQ(read.code, StatusCode::kBadInput);
  EXPECT_THAT(read.message, HasSubstr("1 <= shard <= 2"));
}

}  // namespace
}  // namespace perch
