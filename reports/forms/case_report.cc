#include "reports/forms/case_report.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "engine/core/format.h"
#include "reports/forms/run_result_fields.h"

namespace perch {

std::string VerdictText(const RunResult& run) {
  if (run.verdict.success) return "pass";
  if (!run.verdict.contact) return "FAIL (" + run.outcome.message + ")";
  std::string failed;
  for (std::size_t c = 0; c < kCriterionCount; ++c) {
    if (!(run.verdict.margins[c] >= 0.0)) failed += (failed.empty() ? "" : ", ") + ToString(Criterion(c));
  }
  return "FAIL (" + failed + ")";
}

std::string CaseTableHead(const Study& study) {
  std::ostringstream out;
  const Plan& plan = study.plan;
  char line[512];
  std::snprintf(line, sizeof(line), "%-14s %-13s %7s %8s %7s %8s %7s %8s  %s\n", "case", "outcome", "T_att_s",
                "z_m", "U_mps", "W_mps", "theta", "q_radps", "verdict (failed criteria)");
  out << line;
  std::snprintf(line, sizeof(line), "%-14s %-13s %7.3f %8.4f %7.3f %8.3f %7.3f %8.3f  %s\n", "Plan",
                "reference", plan.duration_s(), plan.contact().z_m, plan.contact().u_mps, plan.contact().w_mps,
                plan.contact().pitch_rad, plan.contact().pitch_rate_radps, "-");
  out << line;
  return out.str();
}

std::string CaseTableRow(const CaseResult& r) {
  const Outcome& o = r.run.outcome;
  const std::string verdict = VerdictText(r.run);
  const std::string name = r.case_name + "-" + r.controller_name;
  char line[512];
  std::snprintf(line, sizeof(line), "%-14s %-13s %7.3f %8.4f %7.3f %8.3f %7.3f %8.3f  %s\n", name.c_str(),
                ToString(o.kind).c_str(), o.time_s, o.state[kZ], o.state[kU], o.state[kW], o.state[kPitch],
                o.state[kQ], verdict.c_str());
  return line;
}

std::string CaseTableText(const Study& study, const std::vector<CaseResult>& results) {
  std::string out = CaseTableHead(study);
  for (const CaseResult& r : results) out += CaseTableRow(r);
  return out;
}

TableSchema CasesSchema() {
  TableSchema schema;
  schema.name = "perch cases";
  schema.version = kCasesSchemaVersion;
  schema.description = "One row per case and controller (case-major), as the paper's Table 3.";
  schema.primary_key = {"case", "controller"};
  schema.fields.push_back({"case", "string", "case name (the study's cases)", "", {}});
  schema.fields.push_back({"controller", "string", "controller variant name", "", {}});
  for (TableField& f : RunResultFields()) schema.fields.push_back(std::move(f));
  return schema;
}

void AppendCaseCsvRow(const CaseResult& r, std::string* text) {
  std::ostringstream out;
  const Outcome& o = r.run.outcome;
  out << r.case_name << ',' << r.controller_name << ',' << ToString(o.kind) << ',' << (r.run.verdict.success ? 1 : 0)
      << ',' << FormatDouble(o.time_s);
  for (std::size_t i : {kX, kZ, kPitch, kU, kW, kQ}) out << ',' << FormatDouble(o.state[i]);
  for (double m : r.run.verdict.margins) out << ',' << FormatDouble(m);
  std::string message = o.message;
  for (char& ch : message) ch = (ch == ',' || ch == '\n' || ch == '"') ? ';' : ch;
  out << ',' << o.steps << ',' << o.rhs_evaluations << ',' << message << '\n';
  *text += out.str();
}

std::string CaseCsv(const Study& study, const std::vector<CaseResult>& results) {
  (void)study;
  std::string out = CsvHeader(CasesSchema()) + '\n';
  for (const CaseResult& r : results) AppendCaseCsvRow(r, &out);
  return out;
}

nlohmann::json CaseJsonHead(const Study& study) {
  nlohmann::json doc;
  doc["schema_version"] = kCasesSchemaVersion;
  doc["study"] = study.name;
  const Plan& plan = study.plan;
  doc["plan"] = {{"beta_max_radps2", plan.max_pitch_accel_radps2()},
                 {"min_flight_time_s", plan.min_flight_time_s()},
                 {"duration_s", plan.duration_s()},
                 {"initial", {{"x_m", plan.start().x_m}, {"z_m", plan.start().z_m}, {"u_mps", plan.start().u_mps},
                              {"w_mps", plan.start().w_mps}}},
                 {"contact", {{"x_m", plan.contact().x_m}, {"z_m", plan.contact().z_m},
                              {"u_mps", plan.contact().u_mps}, {"w_mps", plan.contact().w_mps},
                              {"pitch_rad", plan.contact().pitch_rad}}}};
  doc["results"] = nlohmann::json::array();
  return doc;
}

nlohmann::json CaseJsonRow(const CaseResult& r) {
  const Outcome& o = r.run.outcome;
  nlohmann::json row = {{"case", r.case_name},
                        {"controller", r.controller_name},
                        {"outcome", ToString(o.kind)},
                        {"success", r.run.verdict.success},
                        {"time_s", o.time_s},
                        {"x_m", o.state[kX]},
                        {"z_m", o.state[kZ]},
                        {"pitch_rad", o.state[kPitch]},
                        {"u_mps", o.state[kU]},
                        {"w_mps", o.state[kW]},
                        {"q_radps", o.state[kQ]},
                        {"steps", o.steps},
                        {"rhs_evaluations", o.rhs_evaluations},
                        {"message", o.message}};
  nlohmann::json margins = nlohmann::json::object();
  for (std::size_t c = 0; c < kCriterionCount; ++c) {
    const double m = r.run.verdict.margins[c];
    margins[ToString(Criterion(c))] = std::isfinite(m) ? nlohmann::json(m) : nlohmann::json(nullptr);
  }
  row["margins"] = margins;
  return row;
}

nlohmann::json CaseJson(const Study& study, const std::vector<CaseResult>& results) {
  nlohmann::json doc = CaseJsonHead(study);
  for (const CaseResult& r : results) doc["results"].push_back(CaseJsonRow(r));
  return doc;
}

}  // namespace perch
