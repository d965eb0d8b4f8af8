#include "engine/core/ode_integration.h"

#include <dlfcn.h>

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

Status IntegrateOde(std::size_t n, const OdeRightHandSide& f, double t0, const std::vector<double>& y0,
                    const std::vector<double>& output_times, std::vector<std::vector<double>>* outputs,
                    const OdeOptions& options) {
  sundials::Context context;
  std::string error;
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
      error = std::string(name != nullptr ? name : "CVODE failure") + ": " + data.message;
      std::free(name);
      ok = false;
      break;
    }
    for (std::size_t i = 0; i < n; ++i) (*outputs)[k][i] = N_VGetArrayPointer(y)[i];
  }
  if (!ok && error.empty()) error = "CVODES set-up failed: " + data.message;
  if (mem != nullptr) CVodeFree(&mem);
  if (linear != nullptr) SUNLinSolFree(linear);
  if (matrix != nullptr) SUNMatDestroy(matrix);
  if (nonlinear != nullptr) SUNNonlinSolFree(nonlinear);
  N_VDestroy(y);
  return ok ? Status::Ok() : Status::Failure(error);
}

namespace {

struct SensitivityData {
  const SensitivityProblem* problem;
  std::vector<double> p;  // CVODES perturbs these in place during its difference quotients
  std::string message;
};

int SensitivityRhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) {
  auto* data = static_cast<SensitivityData*>(user_data);
  return data->problem->rhs(t, N_VGetArrayPointer(y), data->p.data(), N_VGetArrayPointer(ydot));
}

int SensitivityEvent(sunrealtype t, N_Vector y, sunrealtype* g, void* user_data) {
  auto* data = static_cast<SensitivityData*>(user_data);
  g[0] = data->problem->event(t, N_VGetArrayPointer(y));
  return 0;
}

void CaptureSensitivityError(int, const char* module, const char* function, char* msg, void* user_data) {
  static_cast<SensitivityData*>(user_data)->message = std::string(module) + "/" + function + ": " + msg;
}

}  // namespace

Status IntegrateWithSensitivities(const SensitivityProblem& problem, const OdeOptions& options,
                                  SensitivityResult* result) {
  const std::size_t n = problem.n;
  std::string error;
  const int ns = static_cast<int>(problem.plist.size());
  sundials::Context context;
  SensitivityData data{&problem, problem.p, ""};
  N_Vector y = N_VNew_Serial(static_cast<sunindextype>(n), context);
  for (std::size_t i = 0; i < n; ++i) N_VGetArrayPointer(y)[i] = problem.y0[i];
  N_Vector* ys = N_VCloneVectorArray(ns, y);
  for (int k = 0; k < ns; ++k) {
    for (std::size_t i = 0; i < n; ++i) N_VGetArrayPointer(ys[k])[i] = problem.yS0[k][i];
  }
  void* mem = CVodeCreate(options.stiff ? CV_BDF : CV_ADAMS, context);
  SUNMatrix matrix = nullptr;
  SUNLinearSolver linear = nullptr;
  std::vector<double> pbar = problem.pbar;
  std::vector<int> plist = problem.plist;
  bool ok = mem != nullptr && CVodeInit(mem, SensitivityRhs, 0.0, y) == CV_SUCCESS &&
            CVodeSStolerances(mem, options.relative_tolerance, options.absolute_tolerance) == CV_SUCCESS &&
            CVodeSetUserData(mem, &data) == CV_SUCCESS &&
            CVodeSetErrHandlerFn(mem, CaptureSensitivityError, &data) == CV_SUCCESS &&
            CVodeSetMaxNumSteps(mem, options.max_steps) == CV_SUCCESS;
  if (ok) {
    // Newton with the dense solver for both methods: the staggered sensitivity corrector needs it.
    matrix = SUNDenseMatrix(static_cast<sunindextype>(n), static_cast<sunindextype>(n), context);
    linear = SUNLinSol_Dense(y, matrix, context);
    ok = matrix != nullptr && linear != nullptr && CVodeSetLinearSolver(mem, linear, matrix) == CV_SUCCESS &&
         CVodeSensInit(mem, ns, CV_STAGGERED, nullptr, ys) == CV_SUCCESS &&
         CVodeSensEEtolerances(mem) == CV_SUCCESS &&
         CVodeSetSensParams(mem, data.p.data(), pbar.data(), plist.data()) == CV_SUCCESS &&
         CVodeSetSensErrCon(mem, SUNFALSE) == CV_SUCCESS && CVodeRootInit(mem, 1, SensitivityEvent) == CV_SUCCESS;
    int direction = +1;
    ok = ok && CVodeSetRootDirection(mem, &direction) == CV_SUCCESS && CVodeSetStopTime(mem, problem.t_max) == CV_SUCCESS;
  }
  double t = 0.0;
  if (ok) {
    const int flag = CVode(mem, problem.t_max, y, &t, CV_NORMAL);
    if (flag < 0) {
      char* name = CVodeGetReturnFlagName(flag);
      error = std::string(name != nullptr ? name : "CVODE failure") + ": " + data.message;
      std::free(name);
      ok = false;
    } else {
      result->event_found = flag == CV_ROOT_RETURN;
      result->t_end = t;
      result->y.assign(N_VGetArrayPointer(y), N_VGetArrayPointer(y) + n);
      ok = CVodeGetSens(mem, &t, ys) == CV_SUCCESS;
      result->yS.assign(ns, std::vector<double>(n));
      for (int k = 0; ok && k < ns; ++k) {
        for (std::size_t i = 0; i < n; ++i) result->yS[k][i] = N_VGetArrayPointer(ys[k])[i];
      }
      long steps = 0;
      CVodeGetNumSteps(mem, &steps);
      result->steps = steps;
    }
  }
  if (!ok && error.empty()) error = "CVODES sensitivity set-up failed: " + data.message;
  if (mem != nullptr) CVodeFree(&mem);
  if (linear != nullptr) SUNLinSolFree(linear);
  if (matrix != nullptr) SUNMatDestroy(matrix);
  N_VDestroyVectorArray(ys, ns);
  N_VDestroy(y);
  return ok ? Status::Ok() : Status::Failure(error);
}

std::string LoadedCvodesLibrary() {
  Dl_info info;
  if (dladdr(reinterpret_cast<void*>(&CVodeCreate), &info) == 0 || info.dli_fname == nullptr) return "";
  return info.dli_fname;
}

}  // namespace perch
