// A single run's time series (state, reference, commands) as CSV for plotting: the header on the
// first line, the units and descriptions in the Table Schema sidecar (TraceSchema, reports/forms/table_schema.h).
// A law with memory adds its states over time at the end (columns "controller_<state>",
// reports/forms/controller_state_fields.h); a law without memory has none.
#pragma once

#include <string>
#include <vector>

#include "engine/simulator.h"
#include "reports/forms/table_schema.h"

namespace perch {

// 2: the header on the first line (1 had a "#" comment line above it).
inline constexpr int kTraceSchemaVersion = 2;

// `state_names`: the run's controller's (StateNames of its States()), empty for a law without memory.
TableSchema TraceSchema(const std::vector<std::string>& state_names);
std::string TraceCsv(const std::vector<TraceRow>& rows, const std::vector<std::string>& state_names);

}  // namespace perch
