// The longitudinal rigid-body quadrotor with four lagged rotors (the paper's section 2.5 and 2.3):
// the state layout, the frames and signs (stated here once for the whole project), and the
// derivative function. The model owns no integrator, no controller and no random generator.
//
// Frames and signs:
//   * Ground frame: x horizontal, positive towards the wall (the wall plane is x = wall_x_m);
//     z vertical, positive up. Gravity is -g along z.
//   * Pitch theta: positive nose-up. At theta = 0 the thrust axis b3 points up; nose-up pitch tilts
//     it backwards, away from the wall: b3 = (-sin(theta), cos(theta)) in (x, z). At theta = pi/2
//     the rotor disc faces away from the wall and the underside (the perching pad) faces it.
//     (The paper's Table 3 lists theta with the opposite sign; compare magnitudes.)
//   * Rotors 3 and 4 sit on the nose side (towards the wall at theta = 0), rotors 1 and 2 on the
//     tail side, each at arm_length_m from the centre of mass along the body x axis. The pitch
//     moment is M = (F3 + F4 - F1 - F2) * L, positive nose-up; the paper's L/2 and its I*q^2 term
//     are not used (docs/model.md explains why).
//   * U = dx/dt, W = dz/dt (ground frame), q = d(theta)/dt.
#pragma once

#include <array>
#include <cstddef>

#include "engine/core/vehicle.h"
#include "engine/core/wind.h"

namespace perch {

enum StateIndex : std::size_t {
  kX = 0,       // m
  kZ,           // m
  kPitch,       // rad
  kU,           // m/s
  kW,           // m/s
  kQ,           // rad/s
  kRotor1,      // rad/s, tail side
  kRotor2,      // rad/s, tail side
  kRotor3,      // rad/s, nose side
  kRotor4,      // rad/s, nose side
  kStateSize
};

using State = std::array<double, kStateSize>;
using RotorSpeeds = std::array<double, 4>;  // rad/s, rotors 1..4

// Thrust of each rotor, F_i = C_F * omega_i^2 (N).
std::array<double, 4> RotorThrusts(const VehicleParams& plant, const State& state);

// Commanded rotor speeds clipped to the plant's motor limits [omega_min, omega_max].
RotorSpeeds ClipRotorCommand(const VehicleParams& plant, const RotorSpeeds& command_radps);

// d(state)/dt for the plant `plant` (which may be a dispersed copy of the nominal vehicle) under
// the commanded rotor speeds, in air moving at `air`; the command is clipped to the plant's motor
// limits first. Drag -D (v - air) / m enters dU/dt and dW/dt (none when D = 0, bit for bit).
void StateDerivative(const VehicleParams& plant, const State& state, const RotorSpeeds& command_radps,
                     State* derivative, const AirVelocity& air = {});

}  // namespace perch
