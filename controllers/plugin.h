// The interface of a controller plugin: a shared library, built outside perch against the installed
// package (find_package(perch), perch_add_controller_plugin), that a study names under `plugins:`.
// A plugin defines its entry point with PERCH_CONTROLLER_PLUGIN and adds its types there:
//
//   #include "controllers/plugin.h"
//   PERCH_CONTROLLER_PLUGIN(registrar) {
//     registrar.AddController("pid", MakePid);  // a ControllerFactory (controllers/registry.h)
//   }
//
// perch opens the library, reads perch_plugin_api_version and refuses another version before any
// of the plugin's registration runs; then it calls perch_plugin_register once and checks what was
// added (no type twice, none clashing with a shipped type or another plugin's). A plugin registers
// nothing from a static initialiser: PERCH_REGISTER_CONTROLLER inside a plugin is refused.
// docs/controllers.md ("Adding your own") walks the steps from an empty directory.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "controllers/controller.h"
#include "controllers/registry.h"

namespace perch {

// Bumped whenever what crosses the boundary changes its layout or meaning: the Controller
// interface and its value types (controllers/controller.h), ControllerContext, ConfigMap, Plan.
inline constexpr std::uint32_t kPluginApiVersion = 1;

// What the entry point is handed: the types the plugin adds, checked by perch after it returns.
class PluginRegistrar {
 public:
  void AddController(const std::string& type, ControllerFactory factory);
  const std::vector<std::pair<std::string, ControllerFactory>>& added() const { return added_; }

 private:
  std::vector<std::pair<std::string, ControllerFactory>> added_;
};

}  // namespace perch

// The two symbols perch looks up (dlsym): the API version the plugin was compiled against, then
// the entry point. Both C names, visible whatever the plugin's default visibility.
#define PERCH_PLUGIN_API_VERSION_SYMBOL "perch_plugin_api_version"
#define PERCH_PLUGIN_REGISTER_SYMBOL "perch_plugin_register"
#define PERCH_CONTROLLER_PLUGIN(registrar)                                                     \
  extern "C" __attribute__((visibility("default"))) const std::uint32_t perch_plugin_api_version = \
      ::perch::kPluginApiVersion;                                                              \
  extern "C" __attribute__((visibility("default"))) void perch_plugin_register(                \
      ::perch::PluginRegistrar& registrar)
