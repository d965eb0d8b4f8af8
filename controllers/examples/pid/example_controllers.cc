// A controller plugin built outside perch (docs/controllers.md, "Adding a controller of your own"):
// two small laws on the planned pitch, loaded by a study's `plugins:` and named by their types.
//
// "example_pd" holds the planned pitch with a PD law on top of the plan's own feedforward, and flies
// the plan's thrust with no position feedback:
//   F = F_d(t),   M = I thetaddot_d - k_theta e - k_omega (q - thetadot_d),   e = theta - theta_d(t)
// "example_pid" adds integral action on the pitch error, a law with memory: one continuous state
//   s = integral of e dt  (rad s),   ds/dt = e,   s(0) = 0,   M_pid = M_pd - k_i s
// integrated with the plant by perch's integrator (controllers/controller.h, "Controllers with
// state"): the instance keeps no run-time state, the run does. Both take the reference by time.
//
// Their options come from the study, read strictly (a mistyped key is refused with its file and
// line by perch once the factory returns):
//
//   controllers:
//     - name: PID
//       type: example_pid
//       pitch_gain_Nmprad: 0.8          # k_theta, > 0
//       pitch_rate_gain_Nmsprad: 0.064  # k_omega, >= 0
//       integral_gain_Nmprads: 2.0      # k_i, >= 0 (example_pid only)
//
// The PD defaults are I omega^2 and 2 zeta I omega for omega = 20 rad/s, zeta = 0.8, I = 0.002 kg m^2.
// Built with -DPERCH_EXAMPLE_WORSE=ON (CMakeLists.txt), example_pid's default pitch gain is
// detuned from 0.8 to 0.1 N m/rad: the deliberately worse build that the example's gate must catch.
#include <memory>
#include <span>

#include "controllers/controller.h"
#include "controllers/plugin.h"
#include "controllers/registry.h"
#include "engine/core/config_reader.h"

namespace perch_example {
namespace {

using perch::ConfigMap;
using perch::ControllerContext;
using perch::ControlOutput;
using perch::Plan;
using perch::State;

#ifdef PERCH_EXAMPLE_WORSE
constexpr double kPidPitchGainDefault = 0.1;  // the detuned build (PERCH_EXAMPLE_WORSE)
#else
constexpr double kPidPitchGainDefault = 0.8;
#endif

struct PdGains {
  double pitch_gain_Nmprad = 0.8;          // k_theta
  double pitch_rate_gain_Nmsprad = 0.064;  // k_omega
};

// The PD command both laws share: the plan's thrust and pitch feedforward plus the pitch feedback.
ControlOutput PdCommand(const PdGains& gains, double inertia_kgm2, double t_s, const State& state, const Plan& plan) {
  ControlOutput out;
  out.reference = plan.AtTime(t_s);
  out.pitch_command_rad = out.reference.pitch_rad;
  out.command.thrust_N = out.reference.thrust_N;
  out.command.moment_Nm = inertia_kgm2 * out.reference.pitch_accel_radps2 -
                          gains.pitch_gain_Nmprad * (state[perch::kPitch] - out.reference.pitch_rad) -
                          gains.pitch_rate_gain_Nmsprad * (state[perch::kQ] - out.reference.pitch_rate_radps);
  return out;
}

class ExamplePdController : public perch::Controller {
 public:
  ExamplePdController(const PdGains& gains, double inertia_kgm2) : gains_(gains), inertia_kgm2_(inertia_kgm2) {}

  ControlOutput Compute(double t_s, const State& state, const Plan& plan) const override {
    return PdCommand(gains_, inertia_kgm2_, t_s, state, plan);
  }

 private:
  PdGains gains_;        // fixed at construction
  double inertia_kgm2_;  // the nominal vehicle's, never a dispersed sample's
};

class ExamplePidController : public perch::Controller {
 public:
  ExamplePidController(const PdGains& gains, double integral_gain_Nmprads, double inertia_kgm2)
      : gains_(gains), integral_gain_Nmprads_(integral_gain_Nmprads), inertia_kgm2_(inertia_kgm2) {
    states_.continuous = {"pitch_error_integral_rads"};  // records.csv: controller_pitch_error_integral_rads
  }

  // The command with the integral at zero (the interface's contract for a law with memory).
  ControlOutput Compute(double t_s, const State& state, const Plan& plan) const override {
    const double zero = 0.0;
    return ComputeWithMemory(t_s, state, plan, {std::span<const double>(&zero, 1), {}});
  }

  const perch::ControllerStates& States() const override { return states_; }

  ControlOutput ComputeWithMemory(double t_s, const State& state, const Plan& plan,
                                  const perch::ControllerMemory& memory) const override {
    ControlOutput out = PdCommand(gains_, inertia_kgm2_, t_s, state, plan);
    out.command.moment_Nm -= integral_gain_Nmprads_ * memory.continuous[0];
    return out;
  }

  void InitialMemory(const State& /*measured*/, const Plan& /*plan*/, std::span<double> continuous,
                     std::span<double> /*discrete*/) const override {
    continuous[0] = 0.0;  // no error accumulated before the manoeuvre
  }

  void MemoryDerivative(double t_s, const State& measured, const Plan& plan, const perch::ControllerMemory& /*memory*/,
                        std::span<double> derivative) const override {
    derivative[0] = measured[perch::kPitch] - plan.AtTime(t_s).pitch_rad;
  }

 private:
  PdGains gains_;
  double integral_gain_Nmprads_;  // k_i
  double inertia_kgm2_;
  perch::ControllerStates states_;
};

// Reads the PD gains (with `pitch_gain_default` as k_theta's default), each range-checked where it
// is written, and notes their units for `perch validate` and `perch schema`.
PdGains ReadPdGains(ConfigMap& options, double pitch_gain_default) {
  PdGains g;
  g.pitch_gain_Nmprad = pitch_gain_default;
  options.Read("pitch_gain_Nmprad", &g.pitch_gain_Nmprad);
  options.Require("pitch_gain_Nmprad", g.pitch_gain_Nmprad > 0.0, g.pitch_gain_Nmprad, "pitch_gain_Nmprad > 0");
  options.DescribeKey("pitch_gain_Nmprad", "N m/rad", "k_theta: moment per radian of pitch error");
  options.Read("pitch_rate_gain_Nmsprad", &g.pitch_rate_gain_Nmsprad);
  options.Require("pitch_rate_gain_Nmsprad", g.pitch_rate_gain_Nmsprad >= 0.0, g.pitch_rate_gain_Nmsprad,
                  "pitch_rate_gain_Nmsprad >= 0");
  options.DescribeKey("pitch_rate_gain_Nmsprad", "N m s/rad", "k_omega: moment per rad/s of pitch-rate error");
  return g;
}

std::unique_ptr<perch::Controller> MakeExamplePd(const ControllerContext& context, ConfigMap& options) {
  return std::make_unique<ExamplePdController>(ReadPdGains(options, 0.8), context.nominal.inertia_kgm2);
}

std::unique_ptr<perch::Controller> MakeExamplePid(const ControllerContext& context, ConfigMap& options) {
  const PdGains gains = ReadPdGains(options, kPidPitchGainDefault);
  double integral_gain_Nmprads = 2.0;
  options.Read("integral_gain_Nmprads", &integral_gain_Nmprads);
  options.Require("integral_gain_Nmprads", integral_gain_Nmprads >= 0.0, integral_gain_Nmprads,
                  "integral_gain_Nmprads >= 0");
  options.DescribeKey("integral_gain_Nmprads", "N m/(rad s)", "k_i: moment per rad s of integrated pitch error");
  return std::make_unique<ExamplePidController>(gains, integral_gain_Nmprads, context.nominal.inertia_kgm2);
}

}  // namespace
}  // namespace perch_example

// The plugin's entry point: perch calls it once, after checking the plugin-API version.
PERCH_CONTROLLER_PLUGIN(registrar) {
  registrar.AddController("example_pd", perch_example::MakeExamplePd);
  registrar.AddController("example_pid", perch_example::MakeExamplePid);
}
