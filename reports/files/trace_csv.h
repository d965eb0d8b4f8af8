// A single run's time series (state, reference, commands) as CSV for plotting: the header on the
// first line, the units and descriptions in the Table Schema sidecar (TraceSchema, reports/forms/table_schema.h).
#pragma once

#include <string>
#include <vector>

#include "engine/simulator.h"
#include "reports/forms/table_schema.h"

namespace perch {

// 2: the header on the first line (1 had a "#" comment line above it).
inline constexpr int kTraceSchemaVersion = 2;

TableSchema TraceSchema();
std::string TraceCsv(const std::vector<TraceRow>& rows);

}  // namespace perch
