// The one interface every controller variant implements: (time, state, plan) -> thrust and pitch
// moment. Gains live in the variant's options, fixed at construction; a controller holds no
// run-time state, so one instance is shared by every worker thread.
#pragma once

#include "engine/core/model.h"
#include "engine/core/plan.h"

namespace perch {

struct ThrustMoment {
  double thrust_N = 0.0;   // along the body thrust axis b3
  double moment_Nm = 0.0;  // about body y, positive nose-up
};

struct ControlOutput {
  ThrustMoment command;
  ReferencePoint reference;        // the reference point the law used (by time or by position)
  double pitch_command_rad = 0.0;  // the attitude the moment law tracked
};

class Controller {
 public:
  virtual ~Controller() = default;
  // `plan` is the nominal plan of the study; the controller decides how to index it.
  virtual ControlOutput Compute(double t_s, const State& state, const Plan& plan) const = 0;
};

}  // namespace perch
