// The paper's modified method (section 4.3, "Mod"): the GTC law of controllers/gtc.h with the
// reference (position, velocity, acceleration, pitch and its derivatives) looked up at the planned
// point whose horizontal position equals the vehicle's current x, instead of at the current time.
// Vehicles that start faster or slower then cover the same distance with the same pitch schedule
// over x, which is what the perching geometry asks for. The x position error is zero by
// construction; z, U, W and the attitude are fed back against the position-indexed reference.
// Departure: the paper does not say whether the pitch-rate reference is rescaled by the actual
// progress rate (U / U_d); here it is not, as the paper's flow chart looks all quantities up.
#pragma once

#include "controllers/gtc.h"

namespace perch {

class ModController : public Controller {
 public:
  ModController(const GtcOptions& options, const VehicleParams& nominal) : options_(options), nominal_(nominal) {}
  ControlOutput Compute(double t_s, const State& state, const Plan& plan) const override;

 private:
  GtcOptions options_;
  VehicleParams nominal_;
};

}  // namespace perch
