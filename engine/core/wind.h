// The air the vehicle flies through: a steady wind plus one discrete "1-cosine" gust, in the
// ground frame of engine/core/model.h (u along x, towards the wall; w along z, up). The wind acts on the
// plant through its linear drag (VehicleParams::drag_coefficient_Nspm): F = -D (v - v_wind).
// Sampled per run through the wind and gust perturbation targets (engine/core/perturbation.h), so the
// plan and the controllers never see it.
//
// The gust is the discrete gust shape of MIL-F-8785C (section 3.7.2.2): over [start, start +
// duration] its velocity rises from 0 to the peak and back, v(t) = peak/2 (1 - cos(2 pi (t -
// start)/duration)), zero outside. It and its first derivative are continuous, so the right-hand
// side has no jump for CVODE to step across.
#pragma once

#include <string>

#include "engine/core/status.h"

namespace perch {

struct AirVelocity {
  double u_mps = 0.0;  // along x (positive towards the wall: a tailwind on the approach)
  double w_mps = 0.0;  // along z (positive up)
};

struct Wind {
  AirVelocity steady;
  AirVelocity gust_peak;
  double gust_start_s = 0.0;
  double gust_duration_s = 0.0;  // 0: no gust

  bool IsCalm() const;
  // The air velocity at time t.
  AirVelocity At(double t_s) const;
  // Rejects a non-finite value or a negative gust duration (a sample may draw one).
  Status IsValid() const;  // kBadInput
};

}  // namespace perch
