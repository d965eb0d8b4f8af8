// From (total thrust, pitch moment) to the four rotor speed commands, within the rotors' thrust
// limits, using the nominal vehicle (a real mixer does not know a dispersed plant).
#pragma once

#include "controllers/controller.h"
#include "engine/core/model.h"
#include "engine/core/vehicle.h"

namespace perch {

// Per rotor: F_nose = T/4 + M/(4L), F_tail = T/4 - M/(4L). When a rotor would leave
// [F_min, F_max], the moment is kept and the collective thrust shifted (attitude first: at contact
// the pitch matters more than the height); if even the moment alone does not fit, it is clipped to
// the largest available. Returns omega_cmd = sqrt(F / C_F) per rotor (rotors 1, 2 tail; 3, 4 nose).
RotorSpeeds MixToRotorSpeeds(const VehicleParams& nominal, const ThrustMoment& command);

}  // namespace perch
