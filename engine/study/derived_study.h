// Studies derived from a loaded one, and its controllers built again with other options: the
// report's paper figures, perch ablate's variants, perch tune's candidates (a derived study, loaded
// from the base's resolved form as any study is) and a sweep's grid over a controller option (the
// controller rebuilt from its own resolved options, ControllerSpec::resolved_options).
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "engine/core/status.h"
#include "engine/study/study.h"

namespace perch {

// A study derived from a loaded one: its resolved form with some top-level sections dropped,
// controller entries appended and, when given, its cases replaced, loaded as any study is.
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
// kBadInput when the derivation names a controller the base lacks or the derived study is refused
// (a candidate's option out of range).
Status LoadDerivedStudy(const Study& base, const StudyDerivation& derivation, Study* study);

// Controller `index` of `study` built again once per entry of `option_sets`, each a list of options
// (key, value as YAML text) replacing the entry's own, as the loader builds a controller entry
// (initial rotor speeds included): the grid points of a sweep over controller options
// (sweeps/grid.h). kBadInput (the option's message) when an option is refused; kInternal for an
// index the study does not have.
Status RebuildController(const Study& study, std::size_t index,
                         const std::vector<std::vector<ControllerOption>>& option_sets,
                         std::vector<ControllerSpec>* specs);

}  // namespace perch
