// Reading a study from YAML: the strict loader behind every subcommand (unknown keys, bad types and
// out-of-range values are errors naming file, line, key and value), the command-line overrides, and
// the tables the loader reads each section from (key, type, unit, default, range, description), for
// tools that describe the format (a schema, a reference page) without reading YAML.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "engine/core/enum_names.h"
#include "engine/sampling/distribution.h"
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
  // Replaces the study's controllers when not empty: copies of the entry named `from`, renamed, with
  // `options` (key, value as YAML text) set (perch ablate's variants).
  struct ControllerCopy {
    std::string from;
    std::string name;
    std::vector<std::pair<std::string, std::string>> options;
  };
  std::vector<std::string> drop_sections;
  std::vector<ControllerCopy> controller_copies;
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

// The scalar keys of controller entry `index` as the study resolved them (name, type, mixer, every
// option read, defaults included), in order, each with its value as text.
std::vector<std::pair<std::string, std::string>> ResolvedControllerOptions(const Study& study, std::size_t index);

// Controller `index` of `study` built again once per entry of `option_sets`, each a list of options
// (key, value as YAML text) replacing the entry's own, as the loader builds a controller entry
// (initial rotor speeds included): the grid points of a sweep over controller options
// (sweeps/grid.h). False with *error (the option's message) when an option is refused.
bool RebuildController(const Study& study, std::size_t index,
                       const std::vector<std::vector<std::pair<std::string, std::string>>>& option_sets,
                       std::vector<ControllerSpec>* specs, std::string* error);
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

// The YAML tags of a distribution and the kind each reads as (a tag is the same as `distribution:
// <kind>` in a plain map).
struct DistributionTag {
  std::string_view tag;
  DistributionKind kind;
};
inline constexpr DistributionTag kDistributionTags[] = {
    {"!Uniform", DistributionKind::kUniform},
    {"!Gaussian", DistributionKind::kNormal},
    {"!Normal", DistributionKind::kNormal},
    {"!TruncatedGaussian", DistributionKind::kTruncatedNormal},
    {"!TruncatedNormal", DistributionKind::kTruncatedNormal},
    {"!Fixed", DistributionKind::kFixed}};

// A controller type and the options its factory reads (logged from the factory itself, run on an
// empty entry: key, type, default, enum names, and the constraints it checks as bounds or words).
// An option a factory reads only under a condition its defaults do not meet would be missed: a
// factory reads every key unconditionally (the registry's RejectUnknownKeys needs that anyway).
struct ControllerTypeSpec {
  std::string type;
  std::vector<FieldSpec> options;
};

// A rule the loader checks that a JSON Schema of the format cannot state (it relates two values, or
// needs the physics); `id` names it for the tests that exercise it.
struct LoaderOnlyRule {
  std::string id;
  std::string text;
};

// The whole format as the loader reads it: the section tables, and the parts read in code described
// from the same lists that code uses (the perturbation targets, the registered controller types and
// their factories, the gate's envelope quantities). A section added to StudySections() appears here
// by itself; the top-level keys are `root` plus every section path without a dot.
struct StudyFormatSpec {
  std::vector<FieldSpec> root;                // the top-level keys read in code: name, controllers, cases, cases_file
  std::vector<SectionSpec> sections;          // StudySections()
  // The keys of monte_carlo.perturbations and of a case (numbers; the unit is the name's suffix).
  std::vector<FieldSpec> perturbation_targets;
  std::vector<FieldSpec> controller_entry;    // the keys every controllers[] entry takes besides its type's
  std::vector<ControllerTypeSpec> controller_types;
  std::vector<std::string> envelope_quantities;  // the keys of gate.envelope_tolerances
  std::vector<LoaderOnlyRule> loader_only_rules;
};
const StudyFormatSpec& StudyFormat();

}  // namespace perch
