#include "controllers/mod.h"

#include "controllers/registry.h"

namespace perch {

ControlOutput ModController::Compute(double /*t_s*/, const State& state, const Plan& plan) const {
  return GtcLaw(options_, nominal_, state, plan.AtPosition(state[kX]));
}

namespace {

std::unique_ptr<Controller> MakeMod(const ControllerContext& context, ConfigMap& options) {
  return std::make_unique<ModController>(ReadGtcOptions(options), context.nominal);
}

}  // namespace

PERCH_REGISTER_CONTROLLER("mod", MakeMod);

}  // namespace perch
