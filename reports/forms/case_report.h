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

// The pieces of the three, for writing them a row at a time (cli/cases_command.cc, issue 25 item 4):
// the table's header and plan lines and one result's line; one result's cases.csv row; cases.json
// with an empty "results" and one result's entry of it.
std::string CaseTableHead(const Study& study);
std::string CaseTableRow(const CaseResult& result);
void AppendCaseCsvRow(const CaseResult& result, std::string* text);
nlohmann::json CaseJsonHead(const Study& study);
nlohmann::json CaseJsonRow(const CaseResult& result);

}  // namespace perch
