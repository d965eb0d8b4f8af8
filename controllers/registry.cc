#include "controllers/registry.h"

#include <map>
#include <stdexcept>

namespace perch {
namespace {

std::map<std::string, ControllerFactory>& Registry() {
  static std::map<std::string, ControllerFactory> registry;  // constructed on first use: safe at static init
  return registry;
}

}  // namespace

bool RegisterController(const std::string& type, ControllerFactory factory) {
  if (!Registry().emplace(type, std::move(factory)).second) {
    throw std::logic_error("controller type registered twice: " + type);
  }
  return true;
}

std::unique_ptr<Controller> MakeController(const std::string& type, const ControllerContext& context,
                                           ConfigMap& options) {
  const auto it = Registry().find(type);
  if (it == Registry().end()) {
    std::string known;
    for (const std::string& name : RegisteredControllerTypes()) known += (known.empty() ? "" : ", ") + name;
    options.Fail("type", options.KeyPath("type") + " = " + type + ". Violated constraint: one of " + known);
  }
  std::unique_ptr<Controller> controller = it->second(context, options);
  options.RejectUnknownKeys();
  return controller;
}

std::vector<std::string> RegisteredControllerTypes() {
  std::vector<std::string> names;
  for (const auto& entry : Registry()) names.push_back(entry.first);
  return names;
}

}  // namespace perch
