// Results of a study's explicit cases (one run per case and controller, engine/case_runs.h) as the
// paper's Table 3: a terminal table, a CSV file and a JSON document.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/case_runs.h"
#include "engine/run.h"
#include "engine/study/study.h"
#include "reports/forms/table_schema.h"

namespace perch {

// 2: cases.csv has its header on the first line (1 had a "#" comment line above it).
inline constexpr int kCasesSchemaVersion = 2;

// "pass", "FAIL (tangential_speed, pitch)" naming every failed criterion, or without contact
// "FAIL (<the outcome's message>)": the verdict as cases, replay and simulate print it.
std::string VerdictText(const RunResult& run);

std::string CaseTableText(const Study& study, const std::vector<CaseResult>& results);
// The columns of cases.csv: the header and the sidecar cases.schema.json.
TableSchema CasesSchema();
std::string CaseCsv(const Study& study, const std::vector<CaseResult>& results);
nlohmann::json CaseJson(const Study& study, const std::vector<CaseResult>& results);

}  // namespace perch
