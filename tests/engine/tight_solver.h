// The reference solver of the engine tests: tolerances three to five orders below the defaults, so
// a run with it stands in for the exact solution when a default-tolerance run is checked.
#pragma once

#include "engine/simulator.h"

namespace perch {

inline SolverOptions TightSolver() {
  SolverOptions tight;
  tight.relative_tolerance = 1e-11;
  tight.absolute_tolerance = 1e-13;
  tight.max_steps = 1000000;
  tight.discrete_max_order = 0;  // the discrete loop's order cap is for default tolerances
  return tight;
}

}  // namespace perch
