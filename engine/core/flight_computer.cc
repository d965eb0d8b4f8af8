#include "engine/core/flight_computer.h"

#include <cmath>

#include "engine/core/format.h"

namespace perch {

const std::array<const char*, 6> kSensorNoiseKeys = {"x_m", "z_m", "pitch_rad", "u_mps", "w_mps", "q_radps"};

bool FlightComputer::HasNoise() const {
  for (double s : noise_stddev) {
    if (s != 0.0) return true;
  }
  return false;
}

std::size_t FlightComputer::PendingPoseCapacity() const {
  return IsDiscrete() ? static_cast<std::size_t>(std::floor(pose_delay_s * rate_hz)) + 2 : 0;
}

Status FlightComputer::IsValid(const std::string& key_path) const {
  if (!(rate_hz >= 0.0 && rate_hz <= 100000.0)) {
    return Status::BadInput(
        ViolatedConstraint(key_path + ".rate_hz", rate_hz, "0 <= rate_hz <= 100000 (0: continuous)"));
  }
  if (!(pose_delay_s >= 0.0 && pose_delay_s <= 1.0)) {
    return Status::BadInput(ViolatedConstraint(key_path + ".pose_delay_s", pose_delay_s, "0 <= pose_delay_s <= 1"));
  }
  for (std::size_t i = 0; i < noise_stddev.size(); ++i) {
    if (!(noise_stddev[i] >= 0.0 && std::isfinite(noise_stddev[i]))) {
      return Status::BadInput(ViolatedConstraint(key_path + ".noise." + kSensorNoiseKeys[i], noise_stddev[i],
                                                 "a finite standard deviation >= 0"));
    }
  }
  if (!IsDiscrete() && (pose_delay_s > 0.0 || HasNoise())) {
    return Status::BadInput(
        ViolatedConstraint(key_path + ".rate_hz", rate_hz,
                           "rate_hz > 0 when pose_delay_s or noise is set (a continuous law has no ticks to "
                           "draw noise or delay samples at)"));
  }
  if (IsDiscrete() && pose_delay_s * rate_hz > 10000.0) {
    return Status::BadInput(
        ViolatedConstraint(key_path + ".pose_delay_s", pose_delay_s, "pose_delay_s * rate_hz <= 10000 ticks"));
  }
  return Status::Ok();
}

State MeasuredState(const FlightComputer& computer, const State& now, const std::array<double, 3>& delayed_pose,
                    const RigidBodyValues& standard_normals) {
  State measured = now;
  measured[kX] = delayed_pose[0];
  measured[kZ] = delayed_pose[1];
  measured[kPitch] = delayed_pose[2];
  for (std::size_t i = 0; i < 6; ++i) measured[i] += computer.noise_stddev[i] * standard_normals[i];
  return measured;
}

}  // namespace perch
