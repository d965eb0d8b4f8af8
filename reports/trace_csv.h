// A single run's time series (state, reference, commands) as CSV for plotting.
#pragma once

#include <string>
#include <vector>

#include "engine/simulator.h"

namespace perch {

inline constexpr int kTraceSchemaVersion = 1;

std::string TraceCsv(const std::vector<TraceRow>& rows);

}  // namespace perch
