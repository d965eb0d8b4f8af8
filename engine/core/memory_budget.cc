#include "engine/core/memory_budget.h"

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>

namespace perch {

std::uint64_t AvailableMemoryBytes() {
  std::ifstream meminfo("/proc/meminfo");
  std::string line;
  while (std::getline(meminfo, line)) {
    if (line.rfind("MemAvailable:", 0) != 0) continue;
    std::istringstream fields(line.substr(13));
    std::uint64_t kib = 0;
    if (fields >> kib) return kib * 1024;
  }
  const long pages = sysconf(_SC_AVPHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page) : 0;
}

std::string ShowBytes(std::uint64_t bytes) {
  char text[64];
  const double gib = static_cast<double>(bytes) / static_cast<double>(std::uint64_t{1} << 30);
  const double mib = static_cast<double>(bytes) / static_cast<double>(std::uint64_t{1} << 20);
  if (gib >= 1.0) {
    std::snprintf(text, sizeof(text), "%.1f GiB", gib);
  } else {
    std::snprintf(text, sizeof(text), "%.1f MiB", mib);
  }
  return std::string(text) + " (" + std::to_string(bytes) + " bytes)";
}

Status CheckMemoryBudget(const std::string& what, std::uint64_t estimate_bytes, std::uint64_t budget_bytes,
                         const std::string& how) {
  const bool machine = budget_bytes == 0;
  if (machine) budget_bytes = AvailableMemoryBytes();
  if (budget_bytes == 0 || estimate_bytes <= budget_bytes) return Status::Ok();
  return Status::BadInput(what + " needs about " + ShowBytes(estimate_bytes) + " of memory (" + how + "). " +
                          "Violated constraint: the estimate fits the " +
                          (machine ? "machine's available memory (MemAvailable) of " : "memory budget of ") +
                          ShowBytes(budget_bytes));
}

}  // namespace perch
