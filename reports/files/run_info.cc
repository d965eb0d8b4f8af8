#include "reports/files/run_info.h"

#include <thread>

#include <sys/resource.h>

namespace perch {

nlohmann::json RunInfo::ToJson() const {
  const std::uint64_t runs = samples_run_now * variants;
  const auto optional = [](const auto& value) { return value ? nlohmann::json(*value) : nlohmann::json(nullptr); };
  return {{"command", command},
          {"wall_seconds", wall_seconds},
          {"threads", threads},
          {"ranks", ranks},
          {"hardware_threads", std::thread::hardware_concurrency()},
          {"samples", samples},
          {"samples_run_now", samples_run_now},
          {"variants", variants},
          {"runs", runs},
          {"runs_per_second", wall_seconds > 0 ? runs / wall_seconds : 0.0},
          {"resumed_from_sample", optional(resumed_from_sample)},
          {"torn_bytes_dropped", torn_bytes_dropped},
          {"interrupted", interrupted},
          {"merged_from", merged_from},
          {"sensitivity_seed_wall_seconds", optional(sensitivity_seed_wall_seconds)},
          {"max_rss_bytes", max_rss_bytes},
          {"max_rss_of", max_rss_of}};
}

std::uint64_t MaxResidentBytes() {
  struct rusage usage {};
  if (::getrusage(RUSAGE_SELF, &usage) != 0) return 0;
  return static_cast<std::uint64_t>(usage.ru_maxrss) * 1024;  // Linux: KiB
}

Status WriteRunInfo(OutputFolder& folder, const RunInfo& info) {
  return folder.WriteFile("run_info.json", info.ToJson().dump(2) + "\n");
}

}  // namespace perch
