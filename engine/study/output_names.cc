#include "engine/study/output_names.h"

#include <map>
#include <set>

namespace perch {
namespace {

constexpr char kMostFailingSuffix[] = "_most_failing";

Status Collision(const std::string& names, const std::string& file) {
  return Status::BadInput(names + " would both write " + file +
                          ". Violated constraint: the names perch derives file names from give distinct files; "
                          "rename one");
}

// trace_<case>_<controller>.csv is one file for (c1, x_k) and (c1_x, k): for each controller that
// ends in "_<another controller>", look for the case that absorbs the rest.
Status CheckTraceNames(const Study& study) {
  std::set<std::string> cases = {"nominal"};  // simulate's case when no --case is given
  for (const Case& c : study.cases) cases.insert(c.name);
  for (const ControllerSpec& longer : study.controllers) {
    for (const ControllerSpec& shorter : study.controllers) {
      const std::string tail = "_" + shorter.name;
      if (longer.name.size() <= tail.size() || !longer.name.ends_with(tail)) continue;
      const std::string middle = longer.name.substr(0, longer.name.size() - tail.size());
      for (const std::string& first : cases) {
        if (!cases.contains(first + "_" + middle)) continue;
        return Collision("case " + first + " x controller " + longer.name + " and case " + first + "_" + middle +
                             " x controller " + shorter.name,
                         "trace_" + first + "_" + longer.name + ".csv");
      }
    }
  }
  return Status::Ok();
}

}  // namespace

std::string FileStem(const std::string& name) {
  std::string stem = name;
  for (char& c : stem) {
    const unsigned char u = static_cast<unsigned char>(c);
    const bool alnum = (u >= '0' && u <= '9') || (u >= 'a' && u <= 'z') || (u >= 'A' && u <= 'Z');
    if (u < 0x80 && !alnum) c = '_';
  }
  return stem;
}

Status CheckOutputNames(const Study& study) {
  std::map<std::string, std::string> stems;  // stem -> the controller that has it
  std::set<std::string> names;
  for (const ControllerSpec& c : study.controllers) names.insert(c.name);
  for (const ControllerSpec& c : study.controllers) {
    if (c.name == kOpenLoopControllerName) {
      return Status::BadInput(std::string("controller name ") + kOpenLoopControllerName +
                              ". Violated constraint: not " + kOpenLoopControllerName +
                              ", the name of the open-loop run the HTML report adds to its figures");
    }
    const auto [seen, fresh] = stems.emplace(FileStem(c.name), c.name);
    if (!fresh) {
      return Collision("controllers " + seen->second + " and " + c.name, "tune_convergence_" + seen->first + ".png");
    }
    if (c.name.ends_with(kMostFailingSuffix)) {
      const std::string base = c.name.substr(0, c.name.size() - (sizeof(kMostFailingSuffix) - 1));
      if (names.contains(base)) {
        return Collision("controllers " + base + " and " + c.name, "figures/map_" + c.name + ".png");
      }
    }
  }
  return CheckTraceNames(study);
}

}  // namespace perch
