#include "controllers/plugin.h"

namespace perch {

// Only collected here: perch checks the whole list (clashes, an empty one) once the entry point has
// returned, so that a refused plugin leaves the registry as it was.
void PluginRegistrar::AddController(const std::string& type, ControllerFactory factory) {
  added_.emplace_back(type, std::move(factory));
}

}  // namespace perch
