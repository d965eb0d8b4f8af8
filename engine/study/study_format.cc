#include "engine/study/study_format.h"

#include <sstream>
#include <stdexcept>
#include <utility>

#include <yaml-cpp/yaml.h>

#include "controllers/registry.h"
#include "engine/core/config_reader.h"
#include "engine/core/format.h"
#include "engine/core/perturbation.h"
#include "engine/study/gate_spec.h"
#include "engine/study/section_tables.h"
#include "engine/study/study.h"

namespace perch {

std::string FieldSpec::Constraint() const {
  if (!constraint_words.empty()) return constraint_words;
  auto number = [](const FieldBound& b) { return b.text.empty() ? FormatDouble(b.value) : b.text; };
  std::string text;
  if (lower.present && upper.present) {
    text = number(lower) + (lower.inclusive ? " <= " : " < ") + key + (upper.inclusive ? " <= " : " < ") +
           number(upper);
  } else if (lower.present) {
    text = key + (lower.inclusive ? " >= " : " > ") + number(lower);
  } else if (upper.present) {
    text = key + (upper.inclusive ? " <= " : " < ") + number(upper);
  }
  return note.empty() ? text : text + " " + note;
}

namespace {

std::vector<FieldSpec> PerturbationTargetFields() {
  std::vector<FieldSpec> fields;
  for (std::size_t i = 0; i < kPerturbationCount; ++i) {
    const auto target = static_cast<PerturbationTarget>(i);
    FieldSpec field;
    field.key = ToString(target);
    field.default_value = "0";
    field.description = IsVehicleParameter(target) ? "dispersion of the plant parameter (added to its nominal value)"
                        : IsWindParameter(target) ? "the air (acts through drag_coefficient_Nspm)"
                                                  : "error added to the planned initial state";
    fields.push_back(field);
  }
  return fields;
}

// "k >= 0", "k > 0", "10 <= k <= 100000" as bounds; anything else stays words.
void ParseConstraint(const std::string& constraint, FieldSpec* field) {
  std::istringstream in(constraint);
  std::vector<std::string> words;
  for (std::string word; in >> word;) words.push_back(word);
  auto bound = [](const std::string& op, const std::string& number, FieldBound* b) {
    double value = 0.0;
    std::string why;
    if (!ParseNumber(number, &value, &why)) return false;
    *b = {true, value, op.size() == 2, ""};
    return true;
  };
  const std::string& key = field->key;
  if (words.size() == 3 && words[0] == key && (words[1] == ">=" || words[1] == ">") &&
      bound(words[1], words[2], &field->lower)) {
    return;
  }
  if (words.size() == 3 && words[0] == key && (words[1] == "<=" || words[1] == "<") &&
      bound(words[1], words[2], &field->upper)) {
    return;
  }
  if (words.size() == 5 && words[2] == key && (words[1] == "<=" || words[1] == "<") &&
      (words[3] == "<=" || words[3] == "<") && bound(words[1], words[0], &field->lower) &&
      bound(words[3], words[4], &field->upper)) {
    return;
  }
  field->constraint_words = field->constraint_words.empty() ? constraint : field->constraint_words + "; " + constraint;
}

FieldSpec FieldOfRecord(const ReadRecord& record) {
  FieldSpec field;
  field.key = record.key;
  if (!FromString(record.type, &field.type)) throw std::logic_error("unknown read type " + record.type);
  field.default_value = record.default_text;
  field.allowed = record.allowed;
  field.unit = record.unit;
  field.description = record.description;
  for (const std::string& constraint : record.constraints) ParseConstraint(constraint, &field);
  return field;
}

// Each registered type's factory, run on an empty entry with the default vehicle and plan, logs the
// options it reads: the type's options are whatever its code reads, never a list kept beside it.
std::vector<ControllerTypeSpec> ControllerTypeSpecs() {
  const VehicleParams vehicle;
  Plan plan;
  if (Status built = Plan::Build(vehicle, PlanOptions{}, &plan); !built.ok()) {
    throw std::logic_error("default plan: " + built.message);
  }
  std::vector<ControllerTypeSpec> types;
  for (const std::string& type : ShippedControllerTypes()) {  // a plugin's types are documented by the plugin
    std::vector<ReadRecord> log;
    ConfigMap options(YAML::Node(YAML::NodeType::Map), "controllers[]",
                      std::make_shared<const std::string>("<controller " + type + ">"), YAML::Node(YAML::NodeType::Map));
    options.LogReadsTo(&log);
    try {
      MakeController(type, ControllerContext{vehicle, &plan, {}}, options);
    } catch (const ConfigError& e) {
      throw std::logic_error("controller type " + type + " refuses its defaults: " + e.what());
    }
    ControllerTypeSpec spec{type, {}};
    for (const ReadRecord& record : log) spec.options.push_back(FieldOfRecord(record));
    types.push_back(std::move(spec));
  }
  return types;
}

std::vector<FieldSpec> RootFields() {
  FieldSpec name;
  name.key = "name";
  name.type = FieldType::kText;
  name.default_value = Study{}.name;
  name.description = "the study's name, which names its output folder perch-out/<name> (a sub-folder per command)";
  FieldSpec controllers;
  controllers.key = "controllers";
  controllers.type = FieldType::kSection;
  controllers.description = "the controller variants compared (default: GTC and Mod with their default gains)";
  FieldSpec cases;
  cases.key = "cases";
  cases.type = FieldType::kSection;
  cases.description = "explicit cases: a name and fixed perturbation values";
  FieldSpec cases_file;
  cases_file.key = "cases_file";
  cases_file.type = FieldType::kText;
  cases_file.description = "a CSV of more cases (header name,<target>,...), relative to the study file";
  FieldSpec plugins;
  plugins.key = "plugins";
  plugins.type = FieldType::kSection;
  plugins.description = "controller plugins to load (shared libraries built with perch_add_controller_plugin, "
                        "docs/controllers.md), relative to the study file; their types join the shipped ones";
  return {name, plugins, controllers, cases, cases_file};
}

std::vector<LoaderOnlyRule> LoaderOnlyRules() {
  return {
      {"yaml", "One YAML document per file; no repeated key; a YAML tag only on a distribution; no NUL or other "
               "control character; integers within 64 bits; numbers finite and not underflowing (1e-400); -0 is read "
               "and echoed as 0. A quoted value ('0.235', \"true\") is text, as the schema's types say: it is "
               "refused where a number, an integer or a boolean is expected (write it unquoted)."},
      {"names", "Study, controller and case names are plain file names (at most 100 bytes; no slash, backslash, "
                "comma, quote or control character; not . or ..), a study name of letters, digits, _ . - only; "
                "controller names and case names unique."},
      {"tags", "A map in a distribution position carries its tag (!Uniform {min, max}) or a distribution: key. "
               "The schema also accepts the bare parameters, because editors that drop custom tags "
               "(yaml-language-server) check only the map under the tag."},
      {"distribution", "A distribution's min < max (and max - min finite), and a truncated normal keeps a "
                       "probability mass >= 1e-12 inside [min, max]."},
      {"relative", "scale: relative only on a plant parameter (mass_kg ... drag_coefficient_Nspm) whose nominal "
                   "value is > 0."},
      {"plant", "A dispersion or sweep axis must leave a physical plant that can hover for some of its values "
                "(perch validate warns about the share that does not); a case's plant must be physical and hover; "
                "the nominal vehicle must be able to fly the plan."},
      {"wind", "A wind or gust needs drag_coefficient_Nspm > 0 (in monte_carlo.perturbations, or in the case)."},
      {"plan", "The plan starts above simulation.floor_z_m; the speed that speed_specification names is > 0; "
               "success.min_normal_speed_mps < max_normal_speed_mps; simulation.trace_interval_s <= max_time_s; "
               "solver.max_order within the method's (12 adams, 5 bdf); a flight computer's pose delay needs a "
               "rate."},
      {"sweep", "sweep.axes: 1 or 2, each target once, max > min, (points - 1) divisible by 2^refinement_levels; "
                "inner_samples > 0 needs a random perturbation besides the swept targets. A target "
                "controllers.NAME.OPTION names one of the study's controllers and a numeric option of it, and "
                "every grid value must be one that controller accepts. perch sweep refuses (exit 2) a grid whose "
                "memory estimate, 64 bytes per point + 192 per point and controller + 48 per inner sample and "
                "controller + 64 MiB, exceeds the machine's available memory."},
      {"ablation", "ablation.controller names one of the study's controllers."},
      {"tune", "tune.validation_seed != tune.seed; relative_max > relative_min; a parameter's max > min; "
               "which parameters the variant has is checked by perch tune."},
      {"gate", "gate.reference and gate.candidate: both or neither, two different controllers of the study; an "
               "envelope tolerance names at least one quantile."},
      {"plausible", "A perching quadrotor (engine/study/plausibility.h). Refused: success.pitch_tolerance_rad >= pi/2 "
                    "(a level vehicle would pass); an initial pitch error pitch0_rad reaching +-pi/2 (a dispersion's "
                    "support, a normal's mean +- 3 stddev, a sweep axis's range, a case's value: the vehicle would "
                    "start on its side). perch validate warns, naming the quantity and its value: sqrt(inertia_kgm2 "
                    "/ mass_kg) outside 0.25 to 2.5 arm_length_m (rotors at the arm's end give 0.71); the plan's "
                    "T_est < 50 ms (a pitch-up takes tenths of a second; the motors' lag is tens of ms); an x0_m or "
                    "z0_m error reaching the approach distance, a u0_mps error reaching the planned U0; a "
                    "probability below 1e-12 is not warned about."},
      {"samples", "With sampler latin_hypercube: samples < 2^32 and at most 4 GiB of permutations."},
      {"files", "cases_file names a readable CSV whose header and rows follow the case rules, and whose bytes "
                "+ 2048 bytes per line fit the machine's available memory."},
      {"plugins", "Each plugins entry is a shared library that this perch can open, of its plugin-API version, that "
                  "adds at least one controller type in its entry point (none from a static initialiser), none of "
                  "them a shipped type's or another plugin's name; listed once. A plugin type's options are checked "
                  "by its own factory, with the same strict reading (a mistyped key is refused with its line)."},
  };
}

}  // namespace

const StudyFormatSpec& StudyFormat() {
  static const StudyFormatSpec format = [] {
    StudyFormatSpec f;
    f.root = RootFields();
    f.sections = StudySections();
    f.perturbation_targets = PerturbationTargetFields();
    f.controller_entry = Describe("controllers[]", "", ControllerEntryFields()).fields;
    f.controller_types = ControllerTypeSpecs();
    f.envelope_quantities = GateEnvelopeQuantities();
    f.loader_only_rules = LoaderOnlyRules();
    return f;
  }();
  return format;
}

}  // namespace perch
