#include "reports/forms/table_schema.h"

#include <nlohmann/json.hpp>

namespace perch {

std::string CsvHeader(const TableSchema& schema) {
  std::string header;
  for (const TableField& f : schema.fields) header += (header.empty() ? "" : ",") + f.name;
  return header;
}

std::string TableSchemaJson(const TableSchema& schema) {
  nlohmann::ordered_json fields = nlohmann::ordered_json::array();
  for (const TableField& f : schema.fields) {
    nlohmann::ordered_json field = {{"name", f.name}, {"type", f.type}, {"description", f.description}};
    if (!f.unit.empty()) field["unit"] = f.unit;
    if (!f.values.empty()) field["constraints"] = {{"enum", f.values}};
    fields.push_back(field);
  }
  nlohmann::ordered_json doc = {{"$schema", "https://datapackage.org/profiles/2.0/tableschema.json"},
                                {"title", schema.name},
                                {"perch_schema_version", schema.version},
                                {"description", schema.description},
                                {"fields", fields},
                                {"missingValues", {""}}};
  if (!schema.primary_key.empty()) doc["primaryKey"] = schema.primary_key;
  return doc.dump(2) + "\n";
}

std::string SchemaSidecarPath(const std::string& csv_path) {
  for (const char* suffix : {".csv.zst", ".csv"}) {
    const std::string s = suffix;
    if (csv_path.size() > s.size() && csv_path.ends_with(s)) {
      return csv_path.substr(0, csv_path.size() - s.size()) + ".schema.json";
    }
  }
  return csv_path + ".schema.json";
}

std::string UnitOfColumn(const std::string& name) {
  // Longest suffixes first: "_radps2" before "_radps" before "_s".
  static const std::pair<const char*, const char*> kUnits[] = {
      {"_radps2", "rad/s^2"}, {"_radps", "rad/s"}, {"_rad", "rad"},      {"_mps", "m/s"},
      {"_kgm2", "kg m^2"},    {"_kg", "kg"},       {"_per_s", "1/s"},    {"_Ns2", "N s^2"},
      {"_Nspm", "N s/m"},     {"_Nm", "N m"},      {"_N", "N"},          {"_m", "m"},
      {"_s", "s"},            {"_ratio", "1"}};
  for (const auto& [suffix, unit] : kUnits) {
    if (name.ends_with(suffix)) return unit;
  }
  return "";
}

TableField NumberField(const std::string& name, const std::string& description) {
  return {name, "number", description, UnitOfColumn(name), {}};
}

}  // namespace perch
