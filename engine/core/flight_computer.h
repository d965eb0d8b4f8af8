// The computer a controller runs on. Continuous (the paper's idealisation, the default): the law
// sees the true state at every instant. Discrete: the law runs at rate_hz and its command is held
// between ticks (zero-order hold); at tick k (t_k = k / rate_hz) it sees an estimate made of the
// pose (x, z, pitch) measured pose_delay_s earlier, the rates (U, W, q) measured now, and white
// Gaussian noise on each of the six, drawn per run and tick from the counter-based generator
// (engine/core/philox_streams.h, SensorNoiseNormals), so a run is a pure function of (seed, sample index).
// Rotor speeds are passed through exactly (the motor controllers' own feedback).
#pragma once

#include <array>
#include <string>

#include "engine/core/model.h"
#include "engine/core/status.h"

namespace perch {

// Indexed like the rigid-body part of the state (kX .. kQ).
using RigidBodyValues = std::array<double, 6>;

struct FlightComputer {
  double rate_hz = 0.0;       // 0: continuous
  double pose_delay_s = 0.0;  // latency of the x, z and pitch measurements (discrete only)
  RigidBodyValues noise_stddev{};  // per tick: x_m, z_m, pitch_rad, u_mps, w_mps, q_radps

  bool IsDiscrete() const { return rate_hz > 0.0; }
  bool HasNoise() const;
  double period_s() const { return 1.0 / rate_hz; }
  // Time of tick k (exact product, never an accumulated sum).
  double TickTime(long long k) const { return static_cast<double>(k) / rate_hz; }
  // How many pose samples can wait for their tick at once (the simulator's ring buffer).
  std::size_t PendingPoseCapacity() const;
  // Messages name <key_path>.<key>: the study's flight_computer or a controller's.
  Status IsValid(const std::string& key_path = "flight_computer") const;  // kBadInput
};

// The noise channels' YAML names (under flight_computer.noise), in RigidBodyValues order.
extern const std::array<const char*, 6> kSensorNoiseKeys;

// The estimate a discrete controller sees: `now` with its pose replaced by `delayed_pose` (x, z,
// pitch) and noise_stddev[i] * standard_normals[i] added to rigid-body entry i.
State MeasuredState(const FlightComputer& computer, const State& now, const std::array<double, 3>& delayed_pose,
                    const RigidBodyValues& standard_normals);

}  // namespace perch
