// Integration of auxiliary ODEs that are not the closed loop (the backward Riccati equation of
// TVLQR, later sensitivities' companions) with CVODES, behind a CVODE-free interface.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "engine/core/status.h"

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
// y at each in outputs[i] (n values). kFailure with CVODE's message when the integration fails.
Status IntegrateOde(std::size_t n, const OdeRightHandSide& f, double t0, const std::vector<double>& y0,
                    const std::vector<double>& output_times, std::vector<std::vector<double>>* outputs,
                    const OdeOptions& options = {});

// The file of the CVODES library this process runs (found with dladdr): the optimised copy that
// setup.sh builds and Debian's -O0 one have the same soname, so only the loaded path tells them apart.
std::string LoadedCvodesLibrary();

}  // namespace perch

namespace perch {

// Forward sensitivities (CVODES, staggered corrector, difference-quotient sensitivity right-hand
// side) of an ODE that stops at an event, for parameters that enter through the initial state
// and/or through the right-hand side.
struct SensitivityProblem {
  std::size_t n = 0;
  // dy/dt = f(t, y, p): p is the parameter array below (CVODES perturbs it in place).
  std::function<int(double t, const double* y, const double* p, double* dydt)> rhs;
  std::vector<double> y0;
  std::vector<double> p;     // every parameter a sensitivity refers to (unused ones are allowed)
  std::vector<double> pbar;  // their scales, for the difference quotients
  std::vector<int> plist;    // for each sensitivity, its index into p
  std::vector<std::vector<double>> yS0;  // each sensitivity's initial value (n values)
  // The run stops when event(t, y) crosses zero upwards, or at t_max.
  std::function<double(double t, const double* y)> event;
  double t_max = 1.0;
};

struct SensitivityResult {
  bool event_found = false;
  double t_end = 0.0;
  std::vector<double> y;                 // at t_end
  std::vector<std::vector<double>> yS;   // dy(t_end)/dp_k at fixed time, per sensitivity
  long steps = 0;
};

// kFailure with CVODES' message when the integration fails.
Status IntegrateWithSensitivities(const SensitivityProblem& problem, const OdeOptions& options,
                                  SensitivityResult* result);

}  // namespace perch
