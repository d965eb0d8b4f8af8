// Tests for reports/study_schema.h: the schema and the loader agree. Every section table is in the
// schema with its keys in reading order, its defaults and its bounds; the top-level keys are the ones
// the loader knows; every option a controller type's factory reads is in the schema, accepted by the
// loader at its default and refused just outside each bound the schema states; the reference page
// names every key. tests/engine/study_schema_test.py validates the shipped and hostile configs.
#include "reports/study_schema.h"

#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "controllers/registry.h"
#include "engine/core/format.h"
#include "engine/study/study_format.h"
#include "engine/study/study_reader.h"

namespace perch {
namespace {

using ::testing::HasSubstr;
using Json = nlohmann::ordered_json;

Json Schema() { return Json::parse(StudySchemaJson()); }

std::string DefName(std::string path) {
  const std::size_t brackets = path.find("[]");
  if (brackets != std::string::npos) path.replace(brackets, 2, ".item");
  return "section." + path;
}

std::string LoadError(const std::string& text) {
  Study study;
  const Status loaded = LoadStudyFromText(text, "study.yaml", &study);
  EXPECT_TRUE(loaded.ok() || loaded.code == StatusCode::kBadInput) << loaded.message;
  return loaded.message;
}

TEST(StudySchemaTest, IsDraft2020WithEverySectionTableInReadingOrder) {
  const Json schema = Schema();
  EXPECT_EQ(schema["$schema"], "https://json-schema.org/draft/2020-12/schema");
  for (const SectionSpec& section : StudySections()) {
    const std::string def = DefName(section.path);
    ASSERT_TRUE(schema["$defs"].contains(def)) << def;
    const Json& properties = schema["$defs"][def]["properties"];
    std::vector<std::string> keys, table_keys;
    for (const auto& [key, value] : properties.items()) keys.push_back(key);
    for (const FieldSpec& field : section.fields) table_keys.push_back(field.key);
    EXPECT_EQ(keys, table_keys) << section.path;
    EXPECT_EQ(schema["$defs"][def]["additionalProperties"], false) << section.path;
    for (const FieldSpec& field : section.fields) {
      const Json& p = properties[field.key];
      if (field.type == FieldType::kSection) continue;
      ASSERT_TRUE(p.contains("default")) << section.path << "." << field.key;
      const Json& d = p["default"];
      const std::string shown = d.is_string() ? d.get<std::string>() : d.is_number_float() ? FormatDouble(d.get<double>())
                                                                                           : d.dump();
      EXPECT_EQ(shown, field.default_value) << section.path << "." << field.key;
      if (field.lower.present) {
        const char* key = field.lower.inclusive ? "minimum" : "exclusiveMinimum";
        ASSERT_TRUE(p.contains(key)) << section.path << "." << field.key;
        EXPECT_EQ(p[key].get<double>(), field.lower.value) << section.path << "." << field.key;
      }
      if (field.upper.present) {
        const char* key = field.upper.inclusive ? "maximum" : "exclusiveMaximum";
        ASSERT_TRUE(p.contains(key)) << section.path << "." << field.key;
        EXPECT_EQ(p[key].get<double>(), field.upper.value) << section.path << "." << field.key;
      }
      if (field.type == FieldType::kEnum) {
        EXPECT_EQ(p["enum"].get<std::vector<std::string>>(), field.allowed) << section.path << "." << field.key;
      }
    }
  }
}

// The loader's unknown-key message lists every top-level key it knows, the optional sections
// (sweep, gate, ablation, tune) whether the study gives them or not: a user who typed `tunee:` is
// told `tune` exists. The schema's top level must be exactly those keys.
TEST(StudySchemaTest, TopLevelKeysAreTheLoaders) {
  std::set<std::string> schema_keys;
  const Json schema = Schema();
  for (const auto& [key, value] : schema["properties"].items()) schema_keys.insert(key);
  for (const std::string& optional_sections :
       {std::string("sweep: {axes: [{target: u0_mps, min: -0.1, max: 0.1, points: 5}]}\ngate: {}\nablation: {}\ntune: {}\n"),
        std::string()}) {
    const std::string error = LoadError(optional_sections + "no_such_key: 1\n");
    const std::string marker = "known keys here: ";
    ASSERT_THAT(error, HasSubstr(marker));
    std::set<std::string> known;
    std::stringstream list(error.substr(error.find(marker) + marker.size()));
    for (std::string key; std::getline(list, key, ',');) {
      key.erase(0, key.find_first_not_of(' '));
      if (key.ends_with(")")) key.pop_back();
      known.insert(key);
    }
    EXPECT_EQ(schema_keys, known) << (optional_sections.empty() ? "without" : "with") << " the optional sections";
  }
}

TEST(StudySchemaTest, ListsEveryPerturbationTargetAndDistributionTag) {
  const Json schema = Schema();
  std::vector<std::string> targets;
  for (const auto& [key, value] : schema["$defs"]["perturbations"]["properties"].items()) targets.push_back(key);
  EXPECT_EQ(targets, EnumNames<PerturbationTarget>());
  std::set<std::string> tags;
  for (const Json& form : schema["$defs"]["distribution"]["anyOf"]) {
    if (!form.contains("properties")) continue;
    for (const auto& [tag, value] : form["properties"].items()) tags.insert(tag);
  }
  for (const DistributionTag& tag : kDistributionTags) EXPECT_TRUE(tags.contains(std::string(tag.tag))) << tag.tag;
  EXPECT_EQ(tags.size(), std::size(kDistributionTags));
  EXPECT_EQ(schema["$defs"]["distribution.normal"]["properties"]["scale"]["enum"],
            Json(EnumNames<DispersionScale>()));
}

// The study with one controller entry of `type` and `key: value`.
std::string ControllerStudy(const std::string& type, const std::string& key, const std::string& value) {
  return "controllers: [{name: A, type: " + type + ", " + key + ": " + value + "}]\n";
}

TEST(StudySchemaTest, ControllerOptionsAreWhatEachFactoryReads) {
  const Json schema = Schema();
  const Json& by_type = schema["$defs"]["controller"]["allOf"];
  std::set<std::string> types;
  int bounds = 0;
  for (const Json& entry : by_type) {
    const std::string type = entry["if"]["properties"]["type"]["const"];
    types.insert(type);
    ASSERT_FALSE(entry["then"]["properties"].empty()) << type;
    for (const auto& [key, p] : entry["then"]["properties"].items()) {
      const std::string default_text = p["default"].is_string() ? p["default"].get<std::string>() : p["default"].dump();
      EXPECT_EQ(LoadError(ControllerStudy(type, key, default_text)), "") << type << "." << key << " = " << default_text;
      for (const char* bound : {"minimum", "exclusiveMinimum", "maximum", "exclusiveMaximum"}) {
        if (!p.contains(bound)) continue;
        const double at = p[bound].get<double>();
        const bool exclusive = std::string(bound).starts_with("exclusive");
        const bool lower = std::string(bound).find("inimum") != std::string::npos;
        const double outside = exclusive ? at : (lower ? at - 1 : at + 1);
        const std::string text = p["type"] == "integer" ? std::to_string(static_cast<long long>(outside))
                                                        : FormatDouble(outside);
        EXPECT_THAT(LoadError(ControllerStudy(type, key, text)), HasSubstr(key + " = "))
            << type << "." << key << " = " << text;
        ++bounds;
      }
    }
  }
  const std::vector<std::string> registered = RegisteredControllerTypes();
  EXPECT_EQ(types, std::set<std::string>(registered.begin(), registered.end()));
  EXPECT_GE(types.size(), 3u);  // gtc, mod, tvlqr
  EXPECT_GE(bounds, 10);
  EXPECT_THAT(LoadError(ControllerStudy("gtc", "no_such_option", "1")), HasSubstr("unknown key"));
}

// A controller entry's keys are its table's (initial_rotors included), and every option of every
// registered type carries a meaning (its row of controllers/option_table.h) that the page shows.
TEST(StudySchemaTest, ControllerKeysComeFromTablesWithUnitAndMeaning) {
  const Json schema = Schema();
  const std::string page = StudyFormatMarkdown();
  std::vector<std::string> entry_keys, table_keys;
  for (const auto& [key, value] : schema["$defs"]["controller"]["properties"].items()) entry_keys.push_back(key);
  for (const FieldSpec& field : StudyFormat().controller_entry) table_keys.push_back(field.key);
  EXPECT_EQ(entry_keys, table_keys);
  EXPECT_THAT(table_keys, ::testing::Contains("initial_rotors"));
  int with_unit = 0;
  for (const ControllerTypeSpec& type : StudyFormat().controller_types) {
    for (const FieldSpec& option : type.options) {
      EXPECT_FALSE(option.description.empty()) << type.type << "." << option.key;
      if (!option.unit.empty()) ++with_unit;
      EXPECT_THAT(page, HasSubstr("| " + option.unit + " | ")) << type.type << "." << option.key;
      EXPECT_THAT(page, HasSubstr(option.description + " |")) << type.type << "." << option.key;
    }
  }
  EXPECT_GE(with_unit, 2 * 4 + 8);  // the gains of gtc and mod, TVLQR's tolerances and deviations
}

TEST(StudySchemaTest, TheReferencePageNamesEveryKey) {
  const std::string page = StudyFormatMarkdown();
  EXPECT_THAT(page, HasSubstr(kRegenerateStudyFormatDocs));
  for (const SectionSpec& section : StudySections()) {
    EXPECT_THAT(page, HasSubstr("## " + section.path + "\n")) << section.path;
    for (const FieldSpec& field : section.fields) EXPECT_THAT(page, HasSubstr("| `" + field.key + "` |")) << field.key;
  }
  for (const FieldSpec& target : StudyFormat().perturbation_targets) {
    EXPECT_THAT(page, HasSubstr("| `" + target.key + "` |")) << target.key;
  }
  for (const LoaderOnlyRule& rule : StudyFormat().loader_only_rules) {
    EXPECT_THAT(page, HasSubstr("**" + rule.id + "**")) << rule.id;
  }
  for (const DistributionTag& tag : kDistributionTags) {
    EXPECT_THAT(page, HasSubstr("\"" + std::string(tag.tag) + " mapping\"")) << tag.tag;  // yaml.customTags
  }
}

}  // namespace
}  // namespace perch
