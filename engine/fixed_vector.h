// A fixed-size SUNDIALS N_Vector for perch's 10-state closed loop: the data live inline in the
// vector (no separate allocation, no length in a loop bound), and every operation is written with
// the length as a compile-time constant so the compiler unrolls it. Each operation repeats, case
// for case and in the same order of arithmetic, what SUNDIALS 6.4's NVECTOR_SERIAL does, so CVODES
// takes bitwise the same steps with either vector (tests/engine/fixed_vector_test.cc).
// Part of the simulator's SUNDIALS-facing internals: included only by engine/simulator.cc and its
// test, never by a header that the rest of perch sees.
#pragma once

#include <sundials/sundials_nvector.h>

namespace perch {

inline constexpr int kFixedVectorLength = 10;  // engine/core/model.h's kStateSize (checked in the .cc)

// A new vector of kFixedVectorLength entries (uninitialised), or nullptr when out of memory.
// Destroy with N_VDestroy. N_VGetVectorID reports SUNDIALS_NVEC_SERIAL: SUNDIALS' dense and KLU
// linear solvers accept only vectors with that ID, and they check it only to know that
// N_VGetArrayPointer gives the contiguous data, which holds here.
N_Vector NewFixedVector(SUNContext context);

// True when `v` was made by NewFixedVector (or cloned from such a vector).
bool IsFixedVector(N_Vector v);

}  // namespace perch
