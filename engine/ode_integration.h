// Integration of auxiliary ODEs that are not the closed loop (the backward Riccati equation of
// TVLQR, later sensitivities' companions) with CVODES, behind a CVODE-free interface.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace perch {

struct OdeOptions {
  double relative_tolerance = 1e-9;
  double absolute_tolerance = 1e-11;
  bool stiff = true;  // BDF with the dense solver; false: Adams with fixed-point iteration
  long max_steps = 100000;
};

// dy/dt = f(t, y) on n states. f must return 0 (or a positive value for a recoverable failure,
// a negative one for a fatal one, as CVODE's right-hand sides do).
using OdeRightHandSide = std::function<int(double t, const double* y, double* dydt)>;

// Integrates from t0 with y(t0) = y0 through the increasing `output_times` (all >= t0) and stores
// y at each in outputs[i] (n values). False with *error holding CVODE's message on failure.
bool IntegrateOde(std::size_t n, const OdeRightHandSide& f, double t0, const std::vector<double>& y0,
                  const std::vector<double>& output_times, std::vector<std::vector<double>>* outputs,
                  std::string* error, const OdeOptions& options = {});

}  // namespace perch
