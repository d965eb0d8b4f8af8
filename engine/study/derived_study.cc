#include "engine/study/derived_study.h"

#include <algorithm>

#include <yaml-cpp/yaml.h>

#include "engine/core/config_reader.h"
#include "engine/core/format.h"
#include "engine/study/section_readers.h"
#include "engine/study/study_reader.h"

namespace perch {

Status LoadDerivedStudy(const Study& base, const StudyDerivation& derivation, Study* study) {
  YAML::Node doc = YAML::Load(base.resolved_yaml);
  for (const std::string& key : derivation.drop_sections) doc.remove(key);
  if (!derivation.controller_copies.empty()) {
    YAML::Node copies(YAML::NodeType::Sequence);
    for (const StudyDerivation::ControllerCopy& c : derivation.controller_copies) {
      YAML::Node copy;
      bool found = false;
      for (const YAML::Node& entry : doc["controllers"]) {
        if (found || entry["name"].Scalar() != c.from) continue;
        copy = YAML::Clone(entry);  // a fresh node: assigning into `entry` would write into the tree
        found = true;
      }
      if (!found) return Status::BadInput(base.source + ": no controller " + c.from + " to copy");
      copy["name"] = c.name;
      for (const auto& [key, value] : c.options) copy[key] = value;
      copies.push_back(copy);
    }
    doc["controllers"] = copies;
  }
  if (!derivation.name.empty()) doc["name"] = derivation.name;
  if (derivation.record_tune && !doc["tune"]) doc["tune"] = YAML::Node(YAML::NodeType::Map);
  for (const StudyDerivation::Option& option : derivation.options) {
    for (YAML::Node entry : doc["controllers"]) {
      if (entry["name"].Scalar() == option.controller) entry[option.key] = FormatDouble(option.value);
    }
  }
  if (!derivation.keep_controllers.empty()) {
    YAML::Node kept(YAML::NodeType::Sequence);
    for (const YAML::Node& entry : doc["controllers"]) {
      const auto& keep = derivation.keep_controllers;
      if (std::find(keep.begin(), keep.end(), entry["name"].Scalar()) != keep.end()) kept.push_back(entry);
    }
    doc["controllers"] = kept;
  }
  for (const StudyDerivation::Controller& c : derivation.extra_controllers) {
    YAML::Node entry(YAML::NodeType::Map);
    entry["name"] = c.name;
    entry["type"] = c.type;
    for (const auto& [key, value] : c.options) entry[key] = value;
    doc["controllers"].push_back(entry);
  }
  if (!derivation.cases.empty()) {
    YAML::Node cases(YAML::NodeType::Sequence);
    for (const StudyDerivation::CaseEntry& c : derivation.cases) {
      YAML::Node entry(YAML::NodeType::Map);
      entry["name"] = c.name;
      for (const auto& [key, value] : c.perturbation) {
        if (value != 0.0) entry[key] = FormatDouble(value);
      }
      cases.push_back(entry);
    }
    doc["cases"] = cases;
  }
  YAML::Emitter out;
  out << doc;
  return LoadStudyFromText(out.c_str(), base.source + derivation.source_suffix, study);
}

Status RebuildController(const Study& study, std::size_t index,
                         const std::vector<std::vector<ControllerOption>>& option_sets,
                         std::vector<ControllerSpec>* specs) {
  if (index >= study.controllers.size()) {
    return Status::Internal(study.source + ": the study has no controller entry " + std::to_string(index));
  }
  const ControllerSpec& base = study.controllers[index];
  try {
    specs->clear();
    for (const auto& options : option_sets) specs->push_back(RebuildEntry(study, base, options, "controllers." + base.name));
    return Status::Ok();
  } catch (const ConfigError& e) {
    return Status::BadInput(e.what());
  }
}

}  // namespace perch
