// An example of a user-defined controller: the smallest complete variant, for docs/controllers.md.
//
// "example_pd" holds the planned pitch with a PD law on top of the plan's own feedforward, and
// flies the plan's constant thrust m g with no position feedback:
//   F = m g,   M = I thetaddot_d - k_theta (theta - theta_d) - k_omega (q - thetadot_d)
// with the reference taken by time. Its gains come from the study, read strictly:
//
//   controllers:
//     - name: PD
//       type: example_pd
//       pitch_gain_Nmprad: 0.8         # k_theta, > 0
//       pitch_rate_gain_Nmsprad: 0.064 # k_omega, >= 0
//
// (the defaults: I omega^2 and 2 zeta I omega for omega = 20 rad/s, zeta = 0.8, I = 0.002 kg m^2).
// A mistyped key (pitch_gain: 0.8) is rejected with its file and line by the registry, after the
// factory returns.
#include <memory>

#include "controllers/controller.h"
#include "controllers/registry.h"
#include "engine/core/config_reader.h"

namespace perch {
namespace {

struct ExamplePdOptions {
  double pitch_gain_Nmprad = 0.8;         // k_theta
  double pitch_rate_gain_Nmsprad = 0.064;  // k_omega
};

class ExamplePdController : public Controller {
 public:
  ExamplePdController(const ExamplePdOptions& options, const VehicleParams& nominal)
      : options_(options), nominal_(nominal) {}

  ControlOutput Compute(double t_s, const State& state, const Plan& plan) const override {
    ControlOutput out;
    out.reference = plan.AtTime(t_s);
    out.pitch_command_rad = out.reference.pitch_rad;
    out.command.thrust_N = out.reference.thrust_N;
    out.command.moment_Nm = nominal_.inertia_kgm2 * out.reference.pitch_accel_radps2 -
                            options_.pitch_gain_Nmprad * (state[kPitch] - out.reference.pitch_rad) -
                            options_.pitch_rate_gain_Nmsprad * (state[kQ] - out.reference.pitch_rate_radps);
    return out;
  }

 private:
  ExamplePdOptions options_;   // gains: fixed at construction
  VehicleParams nominal_;      // the nominal vehicle, never a dispersed sample's
};

std::unique_ptr<Controller> MakeExamplePd(const ControllerContext& context, ConfigMap& options) {
  ExamplePdOptions o;
  options.Read("pitch_gain_Nmprad", &o.pitch_gain_Nmprad);
  options.Require("pitch_gain_Nmprad", o.pitch_gain_Nmprad > 0.0, o.pitch_gain_Nmprad, "pitch_gain_Nmprad > 0");
  options.Read("pitch_rate_gain_Nmsprad", &o.pitch_rate_gain_Nmsprad);
  options.Require("pitch_rate_gain_Nmsprad", o.pitch_rate_gain_Nmsprad >= 0.0, o.pitch_rate_gain_Nmsprad,
                  "pitch_rate_gain_Nmsprad >= 0");
  return std::make_unique<ExamplePdController>(o, context.nominal);
}

}  // namespace

PERCH_REGISTER_CONTROLLER("example_pd", MakeExamplePd);

}  // namespace perch
