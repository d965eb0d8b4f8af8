// The study format as the loader reads it, described as plain structs for tools that describe it
// without reading YAML (the JSON Schema and the reference page, reports/study_schema.h): the
// section tables (key, type, unit, default, range, description), the parts read in code described
// from the lists that code uses, and the rules only the loader checks.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/enum_names.h"
#include "engine/sampling/distribution.h"

namespace perch {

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
// empty entry: key, type, default, enum names, the constraints it checks as bounds or words, and the
// unit and meaning of its option table's row, controllers/option_table.h).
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
  std::vector<FieldSpec> controller_entry;    // ControllerEntryFields(): the keys of every controllers[] entry
  std::vector<ControllerTypeSpec> controller_types;
  std::vector<std::string> envelope_quantities;  // the keys of gate.envelope_tolerances
  std::vector<LoaderOnlyRule> loader_only_rules;
};
const StudyFormatSpec& StudyFormat();

}  // namespace perch
