// Checked reading of the JSON files perch writes and reads back (shard.json, a gate baseline,
// rare.json), which a person may have edited: every value's type and range is checked before use,
// and a mismatch throws JsonFieldError "FILE: field KEY ..." (bad input, exit 2). Readers use this
// instead of nlohmann's get<>(), whose type_error would end as "internal error" and whose integer
// conversions silently truncate (shards: 2^40 read as 0).
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

namespace perch {

class JsonFieldError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class JsonFields {
 public:
  // `file` prefixes every message ("" for none: the caller adds it).
  explicit JsonFields(std::string file) : file_(std::move(file)) {}
  [[noreturn]] void Fail(const std::string& what) const;

  // `path` is the key path of `object` for messages ("" at the top, "sample_set." below).
  const nlohmann::json& Get(const nlohmann::json& object, const std::string& key, const std::string& path) const;
  std::string String(const nlohmann::json& object, const std::string& key, const std::string& path) const;
  // An integer with min <= value <= max.
  std::int64_t Integer(const nlohmann::json& object, const std::string& key, const std::string& path,
                       std::int64_t min, std::int64_t max) const;
  // An integer >= 0 (a count).
  std::int64_t Count(const nlohmann::json& object, const std::string& key, const std::string& path) const;
  // 0 ... 2^64 - 1 (a seed, a sample index).
  std::uint64_t Unsigned(const nlohmann::json& object, const std::string& key, const std::string& path) const;
  double Number(const nlohmann::json& object, const std::string& key, const std::string& path) const;
  bool Boolean(const nlohmann::json& object, const std::string& key, const std::string& path) const;
  const nlohmann::json& Object(const nlohmann::json& object, const std::string& key, const std::string& path) const;
  const nlohmann::json& Array(const nlohmann::json& object, const std::string& key, const std::string& path) const;

  // The same checks on a value already in hand (a list element), named `name`.
  double NumberValue(const nlohmann::json& value, const std::string& name) const;
  std::string StringValue(const nlohmann::json& value, const std::string& name) const;

 private:
  std::string file_;
};

}  // namespace perch
