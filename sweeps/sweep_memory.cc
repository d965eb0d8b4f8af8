#include "sweeps/sweep_memory.h"

#include <string>

#include "engine/core/memory_budget.h"

namespace perch {

std::uint64_t EstimateSweepBytes(const Study& study) {
  const std::uint64_t controllers = study.controllers.size();
  std::uint64_t points = 1, builds = 0;
  for (const SweepAxis& a : study.sweep.axes) {
    points *= static_cast<std::uint64_t>(a.points);
    if (a.sets_controller_option()) builds = (builds == 0 ? 1 : builds) * static_cast<std::uint64_t>(a.points);
  }
  const std::uint64_t inner = static_cast<std::uint64_t>(study.sweep.inner_samples);
  return kSweepFixedBytes + points * (kSweepBytesPerPoint + controllers * kSweepBytesPerPointAndController) +
         inner * controllers * kSweepBytesPerInnerSample + builds * controllers * kSweepBytesPerControllerBuild;
}

Status CheckSweepMemory(const Study& study, std::uint64_t budget_bytes) {
  std::string grid;
  for (const SweepAxis& a : study.sweep.axes) grid += (grid.empty() ? "" : " x ") + std::to_string(a.points);
  const std::string what = "invalid study: " + study.source + ": the sweep grid " + grid + " with " +
                           std::to_string(study.controllers.size()) + " controllers and inner_samples = " +
                           std::to_string(study.sweep.inner_samples);
  const std::string how = std::to_string(kSweepBytesPerPoint) + " bytes per point + " +
                          std::to_string(kSweepBytesPerPointAndController) + " per point and controller + " +
                          std::to_string(kSweepBytesPerInnerSample) +
                          " per inner sample and controller + 64 MiB; fewer points or controllers need less";
  return CheckMemoryBudget(what, EstimateSweepBytes(study), budget_bytes, how);
}

}  // namespace perch
