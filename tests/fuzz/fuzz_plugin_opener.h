// The plugin opener of the fuzz targets (controllers/plugin_loader.h, SetPluginOpenerForTesting):
// it never calls dlopen, so no input can make the fuzzer run a library's code. A path whose file
// name starts with "fuzz_plugin" loads as a plugin adding the type fuzz_law (registered the first
// time), with one strictly read option; any other path is refused as a missing file would be.
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "controllers/plugin_loader.h"
#include "controllers/registry.h"
#include "engine/core/hash.h"

namespace perch::fuzz {

class FuzzLaw : public Controller {
 public:
  explicit FuzzLaw(double gain) : gain_(gain) {}
  ControlOutput Compute(double t_s, const State& state, const Plan& plan) const override {
    ControlOutput out;
    out.reference = plan.AtTime(t_s);
    out.command.thrust_N = out.reference.thrust_N;
    out.command.moment_Nm = -gain_ * (state[kPitch] - out.reference.pitch_rad);
    return out;
  }

 private:
  double gain_;
};

inline Status OpenWithoutDlopen(const std::string& path, LoadedPlugin* loaded) {
  if (!std::filesystem::path(path).filename().string().starts_with("fuzz_plugin")) {
    return Status::BadInput("plugin " + path + ": cannot open it (the fuzz target opens only fuzz_plugin*)");
  }
  static const Status registered = RegisterPluginControllers(
      "fuzz_plugin", {{"fuzz_law", [](const ControllerContext&, ConfigMap& options) -> std::unique_ptr<Controller> {
                         double gain = 0.8;
                         options.Read("pitch_gain_Nmprad", &gain);
                         options.Require("pitch_gain_Nmprad", gain > 0.0, gain, "pitch_gain_Nmprad > 0");
                         return std::make_unique<FuzzLaw>(gain);
                       }}});
  if (!registered.ok()) return registered;
  loaded->path = path;
  loaded->hash = ConfigHash(path);
  loaded->types = {"fuzz_law"};
  return Status::Ok();
}

}  // namespace perch::fuzz
