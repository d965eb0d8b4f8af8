#include "engine/ode_integration.h"

#include <cstdlib>

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.hpp>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

namespace perch {
namespace {

struct OdeData {
  const OdeRightHandSide* f;
  std::string message;
};

int Rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) {
  const auto* data = static_cast<OdeData*>(user_data);
  return (*data->f)(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
}

void CaptureError(int, const char* module, const char* function, char* msg, void* user_data) {
  static_cast<OdeData*>(user_data)->message = std::string(module) + "/" + function + ": " + msg;
}

}  // namespace

bool IntegrateOde(std::size_t n, const OdeRightHandSide& f, double t0, const std::vector<double>& y0,
                  const std::vector<double>& output_times, std::vector<std::vector<double>>* outputs,
                  std::string* error, const OdeOptions& options) {
  sundials::Context context;
  OdeData data{&f, ""};
  N_Vector y = N_VNew_Serial(static_cast<sunindextype>(n), context);
  for (std::size_t i = 0; i < n; ++i) N_VGetArrayPointer(y)[i] = y0[i];
  void* mem = CVodeCreate(options.stiff ? CV_BDF : CV_ADAMS, context);
  SUNMatrix matrix = nullptr;
  SUNLinearSolver linear = nullptr;
  SUNNonlinearSolver nonlinear = nullptr;
  bool ok = mem != nullptr && CVodeInit(mem, Rhs, t0, y) == CV_SUCCESS &&
            CVodeSStolerances(mem, options.relative_tolerance, options.absolute_tolerance) == CV_SUCCESS &&
            CVodeSetUserData(mem, &data) == CV_SUCCESS &&
            CVodeSetErrHandlerFn(mem, CaptureError, &data) == CV_SUCCESS &&
            CVodeSetMaxNumSteps(mem, options.max_steps) == CV_SUCCESS;
  if (ok && options.stiff) {
    matrix = SUNDenseMatrix(static_cast<sunindextype>(n), static_cast<sunindextype>(n), context);
    linear = SUNLinSol_Dense(y, matrix, context);
    ok = matrix != nullptr && linear != nullptr && CVodeSetLinearSolver(mem, linear, matrix) == CV_SUCCESS;
  } else if (ok) {
    nonlinear = SUNNonlinSol_FixedPoint(y, 0, context);
    ok = nonlinear != nullptr && CVodeSetNonlinearSolver(mem, nonlinear) == CV_SUCCESS;
  }
  outputs->assign(output_times.size(), std::vector<double>(n, 0.0));
  double t = t0;
  for (std::size_t k = 0; ok && k < output_times.size(); ++k) {
    if (output_times[k] <= t0) {
      (*outputs)[k] = y0;
      continue;
    }
    const int flag = CVode(mem, output_times[k], y, &t, CV_NORMAL);
    if (flag < 0) {
      char* name = CVodeGetReturnFlagName(flag);
      *error = std::string(name != nullptr ? name : "CVODE failure") + ": " + data.message;
      std::free(name);
      ok = false;
      break;
    }
    for (std::size_t i = 0; i < n; ++i) (*outputs)[k][i] = N_VGetArrayPointer(y)[i];
  }
  if (!ok && error->empty()) *error = "CVODES set-up failed: " + data.message;
  if (mem != nullptr) CVodeFree(&mem);
  if (linear != nullptr) SUNLinSolFree(linear);
  if (matrix != nullptr) SUNMatDestroy(matrix);
  if (nonlinear != nullptr) SUNNonlinSolFree(nonlinear);
  N_VDestroy(y);
  return ok;
}

}  // namespace perch
