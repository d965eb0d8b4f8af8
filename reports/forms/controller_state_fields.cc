#include "reports/forms/controller_state_fields.h"

namespace perch {

std::vector<std::string> StateNames(const ControllerStates& states) {
  std::vector<std::string> names = states.continuous;
  names.insert(names.end(), states.discrete.begin(), states.discrete.end());
  return names;
}

std::string ControllerStateColumn(const std::string& state_name) { return "controller_" + state_name; }

std::vector<TableField> ControllerStateFields(const std::vector<std::string>& state_names, const std::string& what) {
  std::vector<TableField> fields;
  // The unit from the state's own name: "controller_" ends in no unit suffix, so it cannot mislead.
  for (const std::string& name : state_names) {
    fields.push_back({ControllerStateColumn(name), "number", what, UnitOfColumn(name), {}});
  }
  return fields;
}

}  // namespace perch
