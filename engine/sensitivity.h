// Sensitivities of the contact state to initial errors and plant parameters at the nominal point,
// by CVODES forward sensitivity analysis of the closed loop, with the moving contact time handled:
// with g(y) = x + offset - wall, dt_c/dp = -(dg/dy . s) / (dg/dy . f) = -s_x / U, and the contact
// state's total derivative is dy_c/dp = s(t_c) + f(y_c) dt_c/dp.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "engine/contact_quantities.h"
#include "engine/core/perturbation.h"
#include "engine/study/study.h"
#include "engine/success.h"

namespace perch {

struct ContactSensitivity {
  std::string controller;
  Outcome nominal;  // the nominal run (CVODES with sensitivities, tight tolerances)
  std::vector<PerturbationTarget> parameters;
  // columns[j][i] = d(contact quantity i) / d(parameter j), units of quantity per unit of parameter;
  // the rows are engine/contact_quantities.h's, in its order.
  std::vector<ContactValues> columns;  // one per parameter
  bool rotor_saturation = false;  // the nominal run's commands hit a rotor limit: the RHS has kinks
  double saturated_fraction = 0.0;  // of the nominal run's time
};

// The default parameter set: u0, w0, z0, pitch0 and mass, inertia, motor gain, C_F.
std::vector<PerturbationTarget> DefaultSensitivityParameters();

// kBadInput for a controller on a discrete flight computer, kFailure when the integration fails
// or the nominal run does not reach the wall.
Status ComputeContactSensitivity(const Study& study, std::size_t controller_index,
                                 const std::vector<PerturbationTarget>& parameters, ContactSensitivity* result);

// d(margin of `criterion`)/d(contact quantities) at the contact state `y` (engine/success.h's
// margins; the absolute-value criteria take the sign of the deviation at y).
ContactValues MarginGradient(Criterion criterion, const ContactValues& y, double target_z_m);

}  // namespace perch
