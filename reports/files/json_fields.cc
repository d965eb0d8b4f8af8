#include "reports/files/json_fields.h"

namespace perch {
namespace {

// The value as the file holds it, shortened for messages.
std::string Shown(const nlohmann::json& value) {
  std::string text = value.dump();
  return text.size() > 60 ? text.substr(0, 57) + "..." : text;
}

}  // namespace

void JsonFields::Fail(const std::string& what) const {
  throw JsonFieldError(file_.empty() ? what : file_ + ": " + what);
}

const nlohmann::json& JsonFields::Get(const nlohmann::json& object, const std::string& key,
                                      const std::string& path) const {
  if (!object.is_object() || !object.contains(key)) Fail("missing field " + path + key);
  return object.at(key);
}

std::string JsonFields::String(const nlohmann::json& object, const std::string& key, const std::string& path) const {
  return StringValue(Get(object, key, path), path + key);
}

std::int64_t JsonFields::Integer(const nlohmann::json& object, const std::string& key, const std::string& path,
                                 std::int64_t min, std::int64_t max) const {
  const nlohmann::json& v = Get(object, key, path);
  const std::string expected = ". Expected an integer, " + std::to_string(min) + " <= " + key + " <= " + std::to_string(max);
  if (v.is_number_unsigned()) {
    if (v.get<std::uint64_t>() > static_cast<std::uint64_t>(max)) Fail("field " + path + key + " = " + Shown(v) + expected);
    return static_cast<std::int64_t>(v.get<std::uint64_t>());
  }
  if (!v.is_number_integer() || v.get<std::int64_t>() < min || v.get<std::int64_t>() > max) {
    Fail("field " + path + key + " = " + Shown(v) + expected);
  }
  return v.get<std::int64_t>();
}

std::int64_t JsonFields::Count(const nlohmann::json& object, const std::string& key, const std::string& path) const {
  const nlohmann::json& v = Get(object, key, path);
  if (!v.is_number_integer() || (v.is_number_unsigned() ? v.get<std::uint64_t>() > INT64_MAX : v.get<std::int64_t>() < 0)) {
    Fail("field " + path + key + " = " + Shown(v) + " is not a count (an integer >= 0)");
  }
  return v.get<std::int64_t>();
}

std::uint64_t JsonFields::Unsigned(const nlohmann::json& object, const std::string& key, const std::string& path) const {
  const nlohmann::json& v = Get(object, key, path);
  if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<std::int64_t>() >= 0)) {
    Fail("field " + path + key + " = " + Shown(v) + ". Expected an integer, 0 <= " + key + " <= 2^64 - 1");
  }
  return v.get<std::uint64_t>();
}

double JsonFields::Number(const nlohmann::json& object, const std::string& key, const std::string& path) const {
  return NumberValue(Get(object, key, path), path + key);
}

bool JsonFields::Boolean(const nlohmann::json& object, const std::string& key, const std::string& path) const {
  const nlohmann::json& v = Get(object, key, path);
  if (!v.is_boolean()) Fail("field " + path + key + " = " + Shown(v) + ". Expected true or false");
  return v.get<bool>();
}

const nlohmann::json& JsonFields::Object(const nlohmann::json& object, const std::string& key,
                                         const std::string& path) const {
  const nlohmann::json& v = Get(object, key, path);
  if (!v.is_object()) Fail("field " + path + key + " is not an object");
  return v;
}

const nlohmann::json& JsonFields::Array(const nlohmann::json& object, const std::string& key,
                                        const std::string& path) const {
  const nlohmann::json& v = Get(object, key, path);
  if (!v.is_array()) Fail("field " + path + key + " is not a list");
  return v;
}

double JsonFields::NumberValue(const nlohmann::json& value, const std::string& name) const {
  if (!value.is_number()) Fail("field " + name + " = " + Shown(value) + ". Expected a number");
  return value.get<double>();
}

std::string JsonFields::StringValue(const nlohmann::json& value, const std::string& name) const {
  if (!value.is_string()) Fail("field " + name + " = " + Shown(value) + ". Expected a text value");
  return value.get<std::string>();
}

}  // namespace perch
