// Reading a study from YAML: the strict loader behind every subcommand (unknown keys, bad types and
// out-of-range values are errors naming file, line, key and value), the command-line overrides, and
// the tables the loader reads each section from (key, type, unit, default, range, description), for
// tools that describe the format (a schema, a reference page) without reading YAML.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/core/enum_names.h"
#include "engine/study.h"

namespace perch {

// Command-line values that replace the study file's (and appear in its resolved form).
struct StudyOverrides {
  std::int64_t samples = -1;  // monte_carlo.samples; -1: keep
  std::optional<std::uint64_t> seed;  // monte_carlo.seed, 0 ... 2^64 - 1; none: keep
};

// Load and validate. On failure returns false with *error = "FILE:LINE: message" and leaves
// *study untouched.
bool LoadStudyFromFile(const std::string& path, Study* study, std::string* error,
                       const StudyOverrides& overrides = {});
bool LoadStudyFromText(const std::string& yaml_text, const std::string& source_name, Study* study,
                       std::string* error, const StudyOverrides& overrides = {});

// A study derived from a loaded one (the report's paper figures): its resolved form with some
// top-level sections dropped, controller entries appended and, when given, its cases replaced,
// loaded as any study is.
struct StudyDerivation {
  struct Controller {
    std::string name;
    std::string type;
    std::vector<std::pair<std::string, double>> options;  // key, value
  };
  struct CaseEntry {
    std::string name;
    std::vector<std::pair<std::string, double>> perturbation;  // target key, value; zeros left out
  };
  std::vector<std::string> drop_sections;
  std::vector<Controller> extra_controllers;
  std::vector<CaseEntry> cases;  // empty: no cases
  std::string source_suffix;     // appended to the base study's source in messages
  // Options of existing controller entries set to new values (perch tune's candidates), and the
  // entries kept (empty: all), in the study's order.
  struct Option {
    std::string controller;  // the entry's name
    std::string key;
    double value = 0.0;
  };
  std::vector<Option> options;
  std::vector<std::string> keep_controllers;
  std::string name;            // the study's new name; empty: the base's
  bool record_tune = false;    // give the study a `tune:` section (its defaults) if it has none
};
bool LoadDerivedStudy(const Study& base, const StudyDerivation& derivation, Study* study, std::string* error);

// The numeric options controller entry `controller_index` ran with (defaults included, as
// study.resolved.yaml records them: every scalar that reads as a number), in the entry's order.
std::vector<std::pair<std::string, double>> ControllerNumericOptions(const Study& study, std::size_t controller_index);

// ---- The format, as the loader reads it ----

enum class FieldType {
  kNumber,   // a finite double
  kInteger,  // a 64-bit (or 32-bit, see the bounds) integer
  kBoolean,
  kText,
  kEnum,     // one of FieldSpec::allowed
  kSection,  // a nested map, sequence or distribution the loader reads in code (see `description`)
};
inline constexpr EnumName<FieldType> kFieldTypeNames[] = {
    {FieldType::kNumber, "number"}, {FieldType::kInteger, "integer"}, {FieldType::kBoolean, "boolean"},
    {FieldType::kText, "text"},     {FieldType::kEnum, "enum"},       {FieldType::kSection, "section"}};
constexpr std::span<const EnumName<FieldType>> NamesOf(FieldType) { return kFieldTypeNames; }

// One end of a numeric range. `text` is how messages write the number ("2^40"); empty: FormatDouble.
struct FieldBound {
  bool present = false;
  double value = 0.0;
  bool inclusive = true;
  std::string text;
};

// One key of one section. Only single-field ranges are here; constraints between fields (min <
// max, a rate that depends on the method) stay in the loader's code and in the descriptions.
struct FieldSpec {
  std::string key;
  FieldType type = FieldType::kNumber;
  std::string unit;           // "kg", "m/s"; empty for a pure number, text or enum
  std::string description;
  std::string default_value;  // as study.resolved.yaml writes it
  FieldBound lower;
  FieldBound upper;
  std::string note;              // appended to the constraint: "(0: no wall-clock limit)"
  std::string constraint_words;  // replaces the generated constraint where words read better
  std::vector<std::string> allowed;  // kEnum: the accepted names, in table order
  // The text after "Violated constraint: " when a value is out of range ("0 <= samples <= 2^40").
  std::string Constraint() const;
  bool has_range() const { return lower.present || upper.present; }
};

struct SectionSpec {
  std::string path;  // "vehicle", "simulation.solver", "sweep.axes[]"
  std::string description;
  std::vector<FieldSpec> fields;  // in reading order, which is the order of study.resolved.yaml
};

// Every table-driven section, in reading order.
const std::vector<SectionSpec>& StudySections();

}  // namespace perch
