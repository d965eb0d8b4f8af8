#include "reports/study_schema.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include <nlohmann/json.hpp>

#include "engine/core/format.h"
#include "engine/study/study_format.h"
#include "reports/forms/table_schema.h"

namespace perch {
namespace {

using Json = nlohmann::ordered_json;  // keys in the loader's reading order

constexpr std::string_view kPerturbationsPath = "monte_carlo.perturbations";
constexpr std::string_view kEnvelopePath = "gate.envelope_tolerances";

std::string DefName(const std::string& path) {
  std::string name = "section." + path;
  const std::size_t brackets = name.find("[]");
  if (brackets != std::string::npos) name.replace(brackets, 2, ".item");
  return name;
}

Json Ref(const std::string& def) { return Json{{"$ref", "#/$defs/" + def}}; }

const SectionSpec* FindSection(const StudyFormatSpec& format, const std::string& path) {
  for (const SectionSpec& section : format.sections) {
    if (section.path == path) return &section;
  }
  return nullptr;
}

// A number as JSON: an integer when it is one (2^40, 1e8), else the double.
Json Number(double value) {
  if (value == static_cast<double>(static_cast<std::int64_t>(value)) && std::abs(value) < 9.0e15) {
    return static_cast<std::int64_t>(value);
  }
  return value;
}

Json DefaultOf(const FieldSpec& field) {
  switch (field.type) {
    case FieldType::kNumber: {
      double value = 0.0;
      std::string why;
      return ParseNumber(field.default_value, &value, &why) ? Json(value) : Json();
    }
    case FieldType::kInteger: {
      std::uint64_t value = 0;
      std::string why;
      if (ParseUnsigned(field.default_value, &value, &why)) return value;
      std::int64_t signed_value = 0;
      return ParseInteger(field.default_value, &signed_value, &why) ? Json(signed_value) : Json();
    }
    case FieldType::kBoolean: return field.default_value == "true";
    default: return field.default_value;
  }
}

std::string Description(const FieldSpec& field) {
  std::string text = field.description;
  const std::string constraint = field.Constraint();
  if (!field.constraint_words.empty() || !field.note.empty()) {
    text += (text.empty() ? "" : ". ") + std::string("Constraint: ") + constraint;
  }
  return text;
}

// The schema of one plain key (not a section): its type, range, enum names, default, unit.
Json ValueSchema(const FieldSpec& field) {
  Json schema;
  switch (field.type) {
    case FieldType::kNumber: schema["type"] = "number"; break;
    case FieldType::kInteger: schema["type"] = "integer"; break;
    case FieldType::kBoolean: schema["type"] = "boolean"; break;
    case FieldType::kText: schema["type"] = "string"; break;
    case FieldType::kEnum:
      schema["type"] = "string";
      schema["enum"] = field.allowed;
      break;
    case FieldType::kSection: break;
  }
  if (field.type == FieldType::kNumber || field.type == FieldType::kInteger) {
    if (field.lower.present) schema[field.lower.inclusive ? "minimum" : "exclusiveMinimum"] = Number(field.lower.value);
    if (field.upper.present) schema[field.upper.inclusive ? "maximum" : "exclusiveMaximum"] = Number(field.upper.value);
  }
  const std::string description = Description(field);
  if (!description.empty()) schema["description"] = description;
  if (!field.unit.empty()) schema["x-unit"] = field.unit;
  if (field.type != FieldType::kSection) schema["default"] = DefaultOf(field);
  return schema;
}

// A key the loader reads in code: a section of its own, a list of one, or one of the two maps
// whose keys come from lists (the perturbation targets, the envelope quantities).
Json NestedSchema(const StudyFormatSpec& format, const std::string& path, const FieldSpec& field) {
  Json schema;
  if (FindSection(format, path) != nullptr) {
    schema = Ref(DefName(path));
  } else if (FindSection(format, path + "[]") != nullptr) {
    schema = {{"type", "array"}, {"items", Ref(DefName(path + "[]"))}};
  } else if (FindSection(format, path + ".*") != nullptr) {  // a map keyed by names, e.g. tune.parameters
    schema = {{"type", Json::array({"object", "null"})}, {"additionalProperties", Ref(DefName(path + ".*"))}};
  } else if (path == kPerturbationsPath) {
    schema = Ref("perturbations");
  } else if (path == kEnvelopePath) {
    schema = Ref("envelope_tolerances");
  } else if (!field.allowed.empty()) {
    schema = {{"type", "string"}, {"enum", field.allowed}};
  }
  if (!field.description.empty()) schema["description"] = field.description;
  return schema;
}

Json SectionSchema(const StudyFormatSpec& format, const SectionSpec& section) {
  Json properties = Json::object();
  for (const FieldSpec& field : section.fields) {
    properties[field.key] = field.type == FieldType::kSection
                                ? NestedSchema(format, section.path + "." + field.key, field)
                                : ValueSchema(field);
  }
  const bool list_item = section.path.ends_with("[]");
  Json schema{{"type", list_item ? Json("object") : Json::array({"object", "null"})},
              {"description", section.description},
              {"properties", properties},
              {"additionalProperties", false}};
  return schema;
}

FieldSpec TargetField(const FieldSpec& target) {
  FieldSpec field = target;
  if (field.unit.empty()) field.unit = UnitOfColumn(field.key);
  return field;
}

// The distribution forms: a number (fixed), {"!Tag": {parameters}} (the JSON form of a tagged map),
// or a plain map with `distribution: <kind>`. stddev > 0 is Distribution::IsValid's single-value rule.
void AddDistributionDefs(Json* defs) {
  auto parameters = [](DistributionKind kind) {
    Json properties = Json::object();
    Json required = Json::array();
    for (const std::string_view name : ParameterNames(kind)) {
      Json p{{"type", "number"}};
      if (name == "stddev") p["exclusiveMinimum"] = 0;
      properties[std::string(name)] = p;
      required.push_back(std::string(name));
    }
    properties["scale"] = {{"type", "string"},
                           {"enum", EnumNames<DispersionScale>()},
                           {"default", ToString(DispersionScale::kAdditive)},
                           {"description", "additive: the numbers are the delta added to the nominal value, in the "
                                           "target's unit; relative: fractions of the nominal value (plant "
                                           "parameters only)"}};
    return std::pair{properties, required};
  };
  Json forms = Json::array({{{"type", "number"}, {"description", "a fixed delta (the same as !Fixed {value})"}}});
  Json plain = Json::array();
  for (const EnumName<DistributionKind>& kind : kDistributionKindNames) {
    auto [properties, required] = parameters(kind.value);
    (*defs)["distribution." + std::string(kind.name)] = {
        {"type", "object"}, {"properties", properties}, {"required", required}, {"additionalProperties", false}};
    Json with_kind = properties;
    Json map_properties{{"distribution", {{"const", std::string(kind.name)}}}};
    for (auto& [key, value] : with_kind.items()) map_properties[key] = value;
    Json map_required = Json::array({"distribution"});
    for (const Json& r : required) map_required.push_back(r);
    plain.push_back(
        {{"type", "object"}, {"properties", map_properties}, {"required", map_required}, {"additionalProperties", false}});
  }
  for (const DistributionTag& tag : kDistributionTags) {
    const std::string name(tag.tag);
    forms.push_back({{"type", "object"},
                     {"description", "the YAML " + name + " {...} in JSON"},
                     {"properties", {{name, Ref("distribution." + ToString(tag.kind))}}},
                     {"required", {name}},
                     {"additionalProperties", false}});
  }
  forms.push_back({{"description", "a plain map naming its kind"}, {"oneOf", plain}});
  // yaml-language-server drops a custom tag and checks the map under it (yaml.customTags): so that
  // editors do not flag every `!Uniform {min, max}`, the bare parameters of a kind pass too. perch
  // itself wants the tag or `distribution:` there (the loader-only rule "tags").
  Json bare = Json::array();
  for (const EnumName<DistributionKind>& kind : kDistributionKindNames) {
    bare.push_back(Ref("distribution." + std::string(kind.name)));
  }
  forms.push_back({{"description", "the parameters under a tag, as editors that drop tags see them"}, {"oneOf", bare}});
  (*defs)["distribution"] = {{"description", "a number, a tagged map (!Uniform {min, max}) or a map with "
                                              "distribution: <kind>; additive unless scale: relative"},
                             {"anyOf", forms}};
}

Json PerturbationsSchema(const StudyFormatSpec& format) {
  Json properties = Json::object();
  for (const FieldSpec& target : format.perturbation_targets) {
    const FieldSpec field = TargetField(target);
    Json p = Ref("distribution");
    p["description"] = field.description;
    if (!field.unit.empty()) p["x-unit"] = field.unit;
    properties[field.key] = p;
  }
  return {{"type", Json::array({"object", "null"})},
          {"description", "a distribution per perturbation target"},
          {"properties", properties},
          {"additionalProperties", false}};
}

Json EnvelopeSchema(const StudyFormatSpec& format) {
  Json properties = Json::object();
  for (const std::string& quantity : format.envelope_quantities) properties[quantity] = Ref("quantile_tolerances");
  return {{"type", Json::array({"object", "null"})},
          {"description", "per contact quantity, how far each quantile may get worse"},
          {"properties", properties},
          {"additionalProperties", false}};
}

Json QuantileTolerancesSchema() {
  return {{"type", "object"},
          {"description", "qNN: the tolerance of the NN % quantile (q01 ... q99); two_sided: judge both directions"},
          {"properties", {{"two_sided", {{"type", "boolean"}, {"default", false}}}}},
          {"patternProperties", {{"^q(0[1-9]|[1-9][0-9])$", {{"type", "number"}, {"minimum", 0}}}}},
          {"minProperties", 1},
          {"additionalProperties", false}};
}

Json ShippedTypes(const StudyFormatSpec& format) {
  Json names = Json::array();
  for (const ControllerTypeSpec& type : format.controller_types) names.push_back(type.type);
  return names;
}

std::string ShippedTypesText(const StudyFormatSpec& format) {
  std::string text;
  for (const ControllerTypeSpec& type : format.controller_types) text += (text.empty() ? "" : ", ") + type.type;
  return "one of " + text;
}

// Without `plugins:`, a controller's type is one of perch's own.
Json RootSchemaRules() {
  return {{"not", {{"required", {"plugins"}}}}};
}

Json ControllerSchema(const StudyFormatSpec& format) {
  Json properties = Json::object();
  for (const FieldSpec& field : format.controller_entry) {
    if (field.type == FieldType::kSection) {
      properties[field.key] = Ref(DefName(field.key));
      properties[field.key]["description"] = field.description;
    } else {
      properties[field.key] = ValueSchema(field);
      if (field.type == FieldType::kText) properties[field.key]["minLength"] = 1;
      if (field.default_value.empty()) properties[field.key].erase("default");
    }
  }
  // The type names a shipped law, or a plugin's (checked by perch, which loads the plugin): the
  // shipped names alone without `plugins:` (RootSchemaRules), a plugin type's options left to perch.
  properties["type"].erase("enum");
  properties["type"]["description"] = "the controller type: " + ShippedTypesText(format) +
                                      ", or a type of a plugin the study loads (plugins:); its options follow from it";
  Json by_type = Json::array();
  for (const ControllerTypeSpec& type : format.controller_types) {
    Json options = Json::object();
    for (const FieldSpec& option : type.options) options[option.key] = ValueSchema(option);
    by_type.push_back({{"if", {{"properties", {{"type", {{"const", type.type}}}}}, {"required", {"type"}}}},
                       {"then", {{"properties", options}}}});
  }
  return {{"type", "object"},
          {"description", "one controller variant: name, type and the type's options"},
          {"properties", properties},
          {"required", Json::array({"name", "type"})},
          {"allOf", by_type},
          {"if", {{"properties", {{"type", {{"not", {{"enum", ShippedTypes(format)}}}}}}}, {"required", {"type"}}}},
          {"then", {{"additionalProperties", true}}},
          {"unevaluatedProperties", false}};
}

Json CaseSchema(const StudyFormatSpec& format) {
  Json properties{{"name", {{"type", "string"}, {"minLength", 1}, {"description", "the case's name"}}}};
  for (const FieldSpec& target : format.perturbation_targets) properties[target.key] = ValueSchema(TargetField(target));
  return {{"type", "object"},
          {"description", "one case: a name and fixed perturbation values (absent: 0)"},
          {"properties", properties},
          {"required", {"name"}},
          {"additionalProperties", false}};
}

Json RootProperties(const StudyFormatSpec& format) {
  Json properties = Json::object();
  auto add_root = [&](const FieldSpec& field) {
    if (field.key == "controllers") {
      properties[field.key] = {{"type", "array"}, {"minItems", 1}, {"items", Ref("controller")}};
    } else if (field.key == "plugins") {
      properties[field.key] = {{"type", "array"}, {"minItems", 1}, {"items", {{"type", "string"}, {"minLength", 1}}}};
    } else if (field.key == "cases") {
      properties[field.key] = {{"type", "array"}, {"items", Ref("case")}};
    } else {
      properties[field.key] = ValueSchema(field);
    }
    properties[field.key]["description"] = field.description;
  };
  add_root(format.root.front());  // name first, then the sections in reading order
  for (const SectionSpec& section : format.sections) {
    if (section.path.find('.') != std::string::npos) continue;
    properties[section.path] = Ref(DefName(section.path));
    properties[section.path]["description"] = section.description;
  }
  for (std::size_t i = 1; i < format.root.size(); ++i) add_root(format.root[i]);
  return properties;
}

Json LoaderOnlyRules(const StudyFormatSpec& format) {
  Json rules = Json::array();
  for (const LoaderOnlyRule& rule : format.loader_only_rules) rules.push_back({{"id", rule.id}, {"rule", rule.text}});
  return rules;
}

Json StudySchema() {
  const StudyFormatSpec& format = StudyFormat();
  Json defs = Json::object();
  for (const SectionSpec& section : format.sections) defs[DefName(section.path)] = SectionSchema(format, section);
  defs["perturbations"] = PerturbationsSchema(format);
  defs["envelope_tolerances"] = EnvelopeSchema(format);
  defs["quantile_tolerances"] = QuantileTolerancesSchema();
  defs["controller"] = ControllerSchema(format);
  defs["case"] = CaseSchema(format);
  AddDistributionDefs(&defs);
  return {{"$schema", "https://json-schema.org/draft/2020-12/schema"},
          {"title", "perch study"},
          {"description", "A perch study file (YAML). Generated by `perch schema` from the loader's tables; a YAML "
                          "tag such as !Uniform {min: -0.3, max: 0.3} is the JSON object {\"!Uniform\": {\"min\": "
                          "-0.3, \"max\": 0.3}}. x-perch-loader-only-rules lists what only perch checks."},
          {"type", "object"},
          {"properties", RootProperties(format)},
          {"additionalProperties", false},
          {"if", RootSchemaRules()},
          {"then", {{"properties", {{"controllers", {{"items", {{"properties", {{"type", {{"enum", ShippedTypes(format)}}}}}}}}}}}}},
          {"$defs", defs},
          {"x-perch-loader-only-rules", LoaderOnlyRules(format)}};
}

// ---- The reference page, written from the schema ----

std::string Code(const std::string& text) { return "`" + text + "`"; }

// A JSON value as the page shows it (strings bare).
std::string Shown(const Json& value) {
  if (value.is_string()) return value.get<std::string>().empty() ? "\"\"" : value.get<std::string>();
  return value.is_number_float() ? FormatDouble(value.get<double>()) : value.dump();
}

// The page's heading of a $defs entry: a section's path, or the heading of the parts read in code.
std::string HeadingOf(const std::string& def) {
  if (def == "perturbations") return "monte_carlo.perturbations";
  if (def == "envelope_tolerances" || def == "quantile_tolerances") return "gate.envelope_tolerances";
  if (def == "controller") return "controllers[]";
  if (def == "case") return "cases[]";
  if (def.starts_with("distribution")) return "Distributions";
  std::string label = def.starts_with("section.") ? def.substr(8) : def;
  const std::size_t item = label.find(".item");
  if (item != std::string::npos) label.replace(item, 5, "[]");
  return label;
}

// A link to the heading of `ref` ("#/$defs/section.simulation.solver"), with GitHub's anchor.
std::string SectionLink(const std::string& ref) {
  const std::string label = HeadingOf(ref.substr(ref.rfind('/') + 1));
  std::string anchor;
  for (const char c : label) {
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-') {
      anchor += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
  }
  return "[" + Code(label) + "](#" + anchor + ")";
}

std::string TypeText(const Json& p) {
  if (p.contains("$ref")) {
    const std::string ref = p["$ref"];
    return (ref.ends_with("/distribution") ? "distribution: " : "map: ") + SectionLink(ref);
  }
  if (p.contains("enum")) {
    std::string names;
    for (const Json& name : p["enum"]) names += (names.empty() ? "" : ", ") + Code(name.get<std::string>());
    return "one of " + names;
  }
  if (p.value("type", Json()) == "array") return "list of " + TypeText(p["items"]);
  if (p.contains("type") && p["type"].is_string()) return p["type"].get<std::string>();
  return "";
}

std::string RangeText(const Json& p) {
  std::string text;
  auto add = [&](const char* key, const char* op) {
    if (p.contains(key)) text += (text.empty() ? "" : ", ") + std::string(op) + " " + Shown(p[key]);
  };
  add("exclusiveMinimum", ">");
  add("minimum", ">=");
  add("exclusiveMaximum", "<");
  add("maximum", "<=");
  return text;
}

std::string Cell(const std::string& text) {
  std::string cell;
  for (const char c : text) cell += c == '|' ? std::string("\\|") : std::string(1, c);
  return cell;
}

std::string PropertyTable(const Json& properties, bool with_default = true) {
  std::string out = "| Key | Type | Unit | Default | Range | Description |\n|---|---|---|---|---|---|\n";
  for (const auto& [key, p] : properties.items()) {
    const std::string default_text = with_default && p.contains("default") ? Code(Shown(p["default"])) : "";
    out += "| " + Code(key) + " | " + Cell(TypeText(p)) + " | " + Cell(p.value("x-unit", "")) + " | " +
           Cell(default_text) + " | " + Cell(RangeText(p)) + " | " + Cell(p.value("description", "")) + " |\n";
  }
  return out + "\n";
}

std::string DistributionSection(const Json& defs) {
  std::string out =
      "## Distributions\n\n"
      "Each key of `monte_carlo.perturbations` takes a distribution of the delta added to the target's nominal "
      "value. It is written in one of three forms:\n\n"
      "- a number: a fixed delta (`z0_m: 0.05`);\n"
      "- a tagged map: `u0_mps: !Uniform {min: -0.3, max: 0.3}`;\n"
      "- a plain map naming its kind: `u0_mps: {distribution: uniform, min: -0.3, max: 0.3}`.\n\n"
      "| Tag | Kind (`distribution:`) | Parameters |\n|---|---|---|\n";
  for (const Json& form : defs["distribution"]["anyOf"]) {
    if (!form.contains("properties")) continue;
    for (const auto& [tag, ref] : form["properties"].items()) {
      const std::string def = ref["$ref"].get<std::string>().substr(std::string("#/$defs/").size());
      std::string params;
      for (const Json& name : defs[def]["required"]) params += (params.empty() ? "" : ", ") + Code(name.get<std::string>());
      out += "| " + Code(tag) + " | " + Code(def.substr(std::string("distribution.").size())) + " | " + params + " |\n";
    }
  }
  out +=
      "\n**Additive or relative.** By default (`scale: additive`) the numbers are the delta itself, in the "
      "target's unit: `mass_kg: !Normal {mean: 0, stddev: 0.01175}` adds about 0.012 kg. With `scale: relative` "
      "they are fractions of the nominal value: `mass_kg: !Normal {mean: 0, stddev: 0.05, scale: relative}` is a 5 % "
      "standard deviation of the nominal mass. A relative dispersion is allowed on the plant parameters (whose "
      "nominal value is > 0) only; perch resolves it once, at load time, to the additive one (`perch validate` prints "
      "both), and the load-time refusals and the invalid-plant warning apply to what it resolves to.\n\n"
      "**JSON form of the tags.** JSON has no tags, so the schema reads a tagged map as a one-key object: "
      "`!Uniform {min: -0.3, max: 0.3}` is `{\"!Uniform\": {\"min\": -0.3, \"max\": 0.3}}`. A YAML loader that "
      "builds this form for the tags (as tests/engine/study_schema_test.py does) lets any JSON Schema validator "
      "check a study.\n\n";
  return out;
}

std::string EditorSection(const Json& defs) {
  std::string tags;
  for (const Json& form : defs["distribution"]["anyOf"]) {
    if (!form.contains("properties")) continue;
    for (const auto& [tag, ref] : form["properties"].items()) tags += "    \"" + tag + " mapping\",\n";
  }
  if (!tags.empty()) tags.erase(tags.size() - 2, 1);  // the last comma
  return "## Editors\n\n"
         "Every shipped config starts with `# yaml-language-server: $schema=../docs/study.schema.json`, so editors "
         "that use yaml-language-server (VS Code's YAML extension, Neovim's yamlls) complete and check "
         "keys. Put the same first line, with the path to this repository's `docs/study.schema.json`, in a study of "
         "your own. The language server must be told about perch's tags, or it reports them as unknown; in VS Code's "
         "`settings.json` (for yamlls in Neovim, the same list under `settings.yaml.customTags`):\n\n"
         "```json\n\"yaml.customTags\": [\n" + tags + "]\n```\n\n"
         "The server then drops the tag and checks the map under it, which the schema takes as the bare "
         "parameters of a distribution; perch itself needs the tag there (rule **tags** below).\n\n";
}

std::string StudyFormatPage(const Json& schema) {
  const Json& defs = schema["$defs"];
  std::string out =
      "# The study format\n\n"
      "<!-- Generated from the loader's own tables (engine/study/section_tables.cc) by `perch schema --markdown`; do not "
      "edit. Regenerate with: " + std::string(kRegenerateStudyFormatDocs) + " -->\n\n"
      "A study is one YAML file: a map of the sections below. Every key is optional and takes the default shown; "
      "an unknown key, a repeated key, a value of the wrong type or out of its range is an error naming the file, "
      "line and key. `perch validate STUDY` prints every value a study resolves to, and every run writes it as "
      "`study.resolved.yaml`. The same format as a JSON Schema (draft 2020-12) is `docs/study.schema.json` "
      "(`perch schema`).\n\n";
  out += EditorSection(defs);
  out += "## Top level\n\n" + PropertyTable(schema["properties"]);
  for (const auto& [name, def] : defs.items()) {
    if (!name.starts_with("section.")) continue;
    out += "## " + HeadingOf(name) + "\n\n" + def.value("description", "") + ".\n\n" + PropertyTable(def["properties"]);
  }
  out += "## controllers[]\n\n" + defs["controller"]["description"].get<std::string>() +
         ". Keys of every entry (`name` and `type` are required):\n\n" + PropertyTable(defs["controller"]["properties"]);
  for (const Json& by_type : defs["controller"]["allOf"]) {
    const std::string type = by_type["if"]["properties"]["type"]["const"];
    out += "### type: " + type + "\n\n" + PropertyTable(by_type["then"]["properties"]);
  }
  out += "## cases[]\n\n" + defs["case"]["description"].get<std::string>() + ".\n\n" +
         PropertyTable(defs["case"]["properties"]);
  out += "## monte_carlo.perturbations\n\n" + defs["perturbations"]["description"].get<std::string>() +
         " (see Distributions). The targets:\n\n" + PropertyTable(defs["perturbations"]["properties"], false);
  out += DistributionSection(defs);
  std::string quantities;
  for (const auto& [key, value] : defs["envelope_tolerances"]["properties"].items()) {
    quantities += (quantities.empty() ? "" : ", ") + Code(key);
  }
  out += "## gate.envelope_tolerances\n\nA map of contact quantities (" + quantities + ") to maps of quantiles " +
         "(`q01` ... `q99`) to tolerances >= 0, with `two_sided: false` by default: " +
         defs["quantile_tolerances"]["description"].get<std::string>() + ".\n\n";
  out += "## Rules only perch checks\n\nThe schema states every key, type, range and enum. These rules relate "
         "values, need the physics or are about the YAML itself, so only perch (`perch validate`) checks them:\n\n";
  for (const Json& rule : schema["x-perch-loader-only-rules"]) {
    out += "- **" + rule["id"].get<std::string>() + "**: " + rule["rule"].get<std::string>() + "\n";
  }
  return out;
}

}  // namespace

std::string StudySchemaJson() { return StudySchema().dump(2) + "\n"; }

std::string StudyFormatMarkdown() { return StudyFormatPage(StudySchema()); }

}  // namespace perch
