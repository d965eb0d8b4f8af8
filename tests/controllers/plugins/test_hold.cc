// A well-formed plugin for the loader's tests: "test_hold" flies the plan's feedforward with a pitch
// PD of one gain, read strictly (a mistyped key is refused with its file and line).
#include <memory>

#include "controllers/plugin.h"

namespace {

class TestHold : public perch::Controller {
 public:
  explicit TestHold(double gain) : gain_(gain) {}
  perch::ControlOutput Compute(double t_s, const perch::State& state, const perch::Plan& plan) const override {
    perch::ControlOutput out;
    out.reference = plan.AtTime(t_s);
    out.pitch_command_rad = out.reference.pitch_rad;
    out.command.thrust_N = out.reference.thrust_N;
    out.command.moment_Nm = -gain_ * (state[perch::kPitch] - out.reference.pitch_rad) -
                            0.1 * gain_ * (state[perch::kQ] - out.reference.pitch_rate_radps);
    return out;
  }

 private:
  double gain_;
};

std::unique_ptr<perch::Controller> MakeTestHold(const perch::ControllerContext&, perch::ConfigMap& options) {
  double gain = 0.8;
  options.Read("pitch_gain_Nmprad", &gain);
  options.Require("pitch_gain_Nmprad", gain > 0.0, gain, "pitch_gain_Nmprad > 0");
  return std::make_unique<TestHold>(gain);
}

}  // namespace

PERCH_CONTROLLER_PLUGIN(registrar) { registrar.AddController("test_hold", MakeTestHold); }
