#include "reports/pages/report_assets.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include <unistd.h>

#include "engine/core/format.h"
#include "engine/run.h"
#include "engine/success.h"
#include "engine/study/derived_study.h"
#include "engine/study/output_names.h"
#include "engine/study/study_format.h"
#include "engine/study/study_reader.h"
#include "engine/core/text_file.h"
#include "reports/forms/controller_state_fields.h"
#include "reports/pages/child_process.h"
#include "reports/pages/html_report.h"
#include "reports/files/records_csv.h"
#include "reports/files/trace_csv.h"
#include "reports/files/zstd_frames.h"

#ifndef PERCH_SOURCE_DIR
#define PERCH_SOURCE_DIR "."
#endif

namespace perch {
namespace {

namespace fs = std::filesystem;

struct Pick {
  std::string controller;
  std::string kind;  // "success" or "failure"
  std::uint64_t sample = 0;
  Perturbation perturbation{};
  std::string why;  // how this run was chosen, for the figure's legend
};

// The records a report reads: records.csv, else records.csv.zst (perch mc --records csv.zst); ""
// when the folder has neither (--records failures or none: no record figures, no traces).
std::string ReportRecordsFile(const std::string& dir) {
  std::error_code ec;
  for (const char* name : {"records.csv", "records.csv.zst"}) {
    if (fs::exists(dir + "/" + name, ec)) return name;
  }
  return "";
}

// Calls visit(sample, results, perturbation) for every sample of records.csv or records.csv.zst of
// perch mc, a shard of it, or perch sweep (read with reports/files/records_csv.h), in record order, while
// visit returns true; a row that does not parse ends the scan.
template <typename Visit>
void ForEachRecordedSample(const std::string& records_path, const Study& study, std::vector<std::string>* names,
                           Visit visit) {
  CsvLineReader in;
  std::string line;
  if (!in.Open(records_path) || !in.ReadLine(&line)) return;
  std::vector<PerturbationTarget> columns;
  std::vector<std::string> state_names;
  if (!ParseRecordsHeader(line, &columns, &state_names).ok()) return;
  const RecordsLayout layout = MakeRecordsLayout(study, columns);
  if (layout.state_names != state_names) return;
  *names = layout.controller_names;
  const std::size_t variants = layout.controller_names.size();
  std::string rows;
  std::uint64_t sample = 0;
  for (;;) {
    rows.clear();
    for (std::size_t k = 0; k < variants && in.ReadLine(&line); ++k) rows += line + '\n';
    // Read, not counted: a shard starts beyond 0 and an adaptive sweep's run numbers have gaps.
    if (!ParseRecordSample(rows, &sample)) return;
    std::vector<RunResult> results;
    std::vector<Perturbation> perturbations;
    std::uint64_t samples = 0;
    // A row that does not parse ends the scan.
    if (rows.empty() || !ParseRecordRows(layout, rows, sample, &results, &samples, &perturbations).ok()) return;
    if (!visit(sample, results, perturbations[0])) return;
  }
}

// One controller's failures of one kind (the same failing criteria, or no contact): how many, and
// the running sums for the mean and spread of their perturbations.
struct FailureMode {
  std::int64_t count = 0;
  Perturbation sum{}, sum_squares{};
};

// Per controller, the first success in record order and a typical failure: of the failures of its
// most common kind (the same failing criteria, or no contact), the one nearest their mean
// perturbation, each target in units of its spread over those failures. The first failure in
// record order would show one sample for every controller (often sample 0), whatever each fails on.
std::vector<Pick> PickRepresentatives(const std::string& records_path, const Study& study) {
  std::vector<std::string> names;
  std::map<std::string, std::uint64_t> first_success;
  std::map<std::string, Perturbation> success_perturbation;
  std::map<std::string, std::map<std::string, FailureMode>> modes;  // controller -> failure text -> mode
  std::map<std::string, std::int64_t> failures;
  ForEachRecordedSample(records_path, study, &names, [&](std::uint64_t sample, const std::vector<RunResult>& results,
                                                         const Perturbation& p) {
    for (std::size_t k = 0; k < results.size(); ++k) {
      // An invalid sample has no flight to show, and it is no controller's failure.
      if (results[k].outcome.kind == OutcomeKind::kInvalidSample) continue;
      if (results[k].verdict.success) {
        if (first_success.emplace(names[k], sample).second) success_perturbation[names[k]] = p;
        continue;
      }
      FailureMode& mode = modes[names[k]][FailureText(results[k].outcome.kind, results[k].verdict.contact,
                                                      FailingCriteria(results[k].verdict))];
      ++mode.count;
      ++failures[names[k]];
      for (std::size_t t = 0; t < kPerturbationCount; ++t) {
        mode.sum[t] += p[t];
        mode.sum_squares[t] += p[t] * p[t];
      }
    }
    return true;
  });
  struct Typical {
    std::string mode;
    Perturbation mean{}, scale{};
    double best = std::numeric_limits<double>::infinity();
    std::uint64_t sample = 0;
    Perturbation perturbation{};
  };
  std::map<std::string, Typical> typical;
  for (const auto& [controller, by_mode] : modes) {
    const auto most = std::max_element(by_mode.begin(), by_mode.end(), [](const auto& a, const auto& b) {
      return a.second.count < b.second.count;  // the first of equal counts, in name order
    });
    Typical& t = typical[controller];
    t.mode = most->first;
    const double n = static_cast<double>(most->second.count);
    for (std::size_t i = 0; i < kPerturbationCount; ++i) {
      t.mean[i] = most->second.sum[i] / n;
      const double variance = most->second.sum_squares[i] / n - t.mean[i] * t.mean[i];
      t.scale[i] = variance > 0.0 ? std::sqrt(variance) : 0.0;  // a target that does not vary is left out
    }
  }
  if (!typical.empty()) {
    ForEachRecordedSample(records_path, study, &names, [&](std::uint64_t sample,
                                                           const std::vector<RunResult>& results,
                                                           const Perturbation& p) {
      for (std::size_t k = 0; k < results.size(); ++k) {
        const RunResult& r = results[k];
        if (r.outcome.kind == OutcomeKind::kInvalidSample || r.verdict.success) continue;
        const auto it = typical.find(names[k]);
        if (it == typical.end()) continue;
        Typical& t = it->second;
        if (FailureText(r.outcome.kind, r.verdict.contact, FailingCriteria(r.verdict)) != t.mode) continue;
        double distance = 0.0;
        for (std::size_t i = 0; i < kPerturbationCount; ++i) {
          if (t.scale[i] > 0.0) distance += std::pow((p[i] - t.mean[i]) / t.scale[i], 2);
        }
        if (distance < t.best) {  // strictly: the earliest of equally near failures
          t.best = distance;
          t.sample = sample;
          t.perturbation = p;
        }
      }
      return true;
    });
  }
  std::vector<Pick> picks;
  for (const std::string& controller : names) {
    if (const auto it = first_success.find(controller); it != first_success.end()) {
      picks.push_back({controller, "success", it->second, success_perturbation[controller], "first success"});
    }
  }
  for (const std::string& controller : names) {
    const auto it = typical.find(controller);
    if (it == typical.end()) continue;
    const Typical& t = it->second;
    const std::string why = "typical failure: " + t.mode + " (" + std::to_string(modes[controller][t.mode].count) +
                            " of " + std::to_string(failures[controller]) + " failures)";
    picks.push_back({controller, "failure", t.sample, t.perturbation, why});
  }
  return picks;
}

nlohmann::json OutcomeJson(const RunResult& r) {
  return {{"outcome", ToString(r.outcome.kind)}, {"success", r.verdict.success}, {"time_s", r.outcome.time_s},
          {"z_m", r.outcome.state[kZ]}, {"u_mps", r.outcome.state[kU]}, {"w_mps", r.outcome.state[kW]},
          {"pitch_rad", r.outcome.state[kPitch]}, {"q_radps", r.outcome.state[kQ]},
          {"failed_on", FailureText(r.outcome.kind, r.verdict.contact, FailingCriteria(r.verdict))}};
}

Status WriteRepresentativeTraces(OutputFolder& folder, const Study& study) {
  const std::string name = ReportRecordsFile(folder.dir());
  if (name.empty()) return Status::Ok();
  const std::string records = folder.Path(name);
  if (Status s = folder.MakeFolder("traces"); !s.ok()) return s;
  Simulator simulator(study.simulation.solver);
  nlohmann::json index = nlohmann::json::array();
  for (const Pick& pick : PickRepresentatives(records, study)) {
    const int k = study.FindController(pick.controller);
    if (k < 0) continue;
    std::vector<TraceRow> trace;
    const RunResult r = RunOne(study, static_cast<std::size_t>(k), pick.perturbation, pick.sample, &simulator, &trace);
    const std::string file = "traces/" + pick.controller + "_" + pick.kind + ".csv";
    const std::vector<std::string> states = StateNames(study.controllers[static_cast<std::size_t>(k)].controller->States());
    if (Status s = folder.WriteTable(file, TraceCsv(trace, states), TraceSchema(states)); !s.ok()) return s;
    nlohmann::json perturbation = nlohmann::json::object();
    for (std::size_t t = 0; t < kPerturbationCount; ++t) {
      if (pick.perturbation[t] != 0.0) perturbation[ToString(PerturbationTarget(t))] = pick.perturbation[t];
    }
    index.push_back({{"controller", pick.controller}, {"kind", pick.kind}, {"sample", pick.sample},
                     {"chosen_as", pick.why}, {"perturbation", perturbation}, {"result", OutcomeJson(r)},
                     {"file", file}});
  }
  return folder.WriteFile("traces/traces.json", index.dump(2) + "\n");
}

// The paper's cases behind its trajectory figures, as configs/paper_cases.yaml (Table 2) lists them:
// Case0 the nominal start, Case1 and Case2 with u0 = +0.2 and -0.2 m/s.
struct PaperCase {
  const char* name;
  double u0_mps;
};
constexpr PaperCase kPaperFigureCases[] = {{"Case0", 0.0}, {"Case1", 0.2}, {"Case2", -0.2}};

// paper/plan.csv: the planned reference at 401 equally spaced times.
TableSchema PlanSchema() {
  TableSchema schema;
  schema.name = "perch plan";
  schema.version = 1;
  schema.description = "The study's planned perching trajectory (the reference), at 401 equally spaced times.";
  schema.primary_key = {"time_s"};
  for (const char* name : {"time_s", "x_m", "z_m", "u_mps", "w_mps", "pitch_rad", "pitch_rate_radps",
                           "pitch_accel_radps2", "thrust_N"}) {
    schema.fields.push_back(NumberField(name, std::string("reference: ") + name));
  }
  return schema;
}

// GTC with every feedback gain zero. Its gains are the number options its own factory reads (the
// study format's table of the type, engine/study/study_format.h), so a gain added to the law is zeroed
// too; its switches (feedforwards, pitch command) keep their defaults.
StudyDerivation::Controller OpenLoopController() {
  StudyDerivation::Controller open_loop{kOpenLoopControllerName, "gtc", {}};
  for (const ControllerTypeSpec& type : StudyFormat().controller_types) {
    if (type.type != open_loop.type) continue;
    for (const FieldSpec& option : type.options) {
      if (option.type == FieldType::kNumber) open_loop.options.emplace_back(option.key, 0.0);
    }
  }
  return open_loop;
}

// The paper's figures from perch's own runs: the study's vehicle and plan with its controllers plus
// an open loop (GTC with every feedback gain zero: the plan's feedforward alone), on the nominal
// start and on kPaperFigureCases.
Status WritePaperRuns(OutputFolder& folder, const Study& study) {
  StudyDerivation derivation;
  derivation.drop_sections = {"cases", "cases_file", "monte_carlo", "sweep"};
  derivation.extra_controllers.push_back(OpenLoopController());
  for (const PaperCase& paper_case : kPaperFigureCases) {
    derivation.cases.push_back({paper_case.name, {{"u0_mps", paper_case.u0_mps}}});
  }
  derivation.source_suffix = " (paper figures)";
  Study paper;
  if (Status loaded = LoadDerivedStudy(study, derivation, &paper); !loaded.ok()) return loaded;
  if (Status s = folder.MakeFolder("paper"); !s.ok()) return s;
  Simulator simulator(paper.simulation.solver);
  nlohmann::json index = nlohmann::json::array();
  for (std::size_t i = 0; i < paper.cases.size(); ++i) {
    const Case& c = paper.cases[i];
    for (std::size_t k = 0; k < paper.controllers.size(); ++k) {
      std::vector<TraceRow> trace;
      const RunResult r = RunOne(paper, k, c.perturbation, i, &simulator, &trace);
      const std::string file = "paper/" + c.name + "_" + paper.controllers[k].name + ".csv";
      const std::vector<std::string> states = StateNames(paper.controllers[k].controller->States());
      if (Status s = folder.WriteTable(file, TraceCsv(trace, states), TraceSchema(states)); !s.ok()) return s;
      index.push_back({{"case", c.name}, {"controller", paper.controllers[k].name}, {"file", file},
                       {"result", OutcomeJson(r)}});
    }
  }
  // The plan itself, for the pitch time history.
  std::ostringstream plan;
  const TableSchema schema = PlanSchema();
  plan << CsvHeader(schema) << '\n';
  const double duration = paper.plan.duration_s();
  for (int i = 0; i <= 400; ++i) {
    const ReferencePoint r = paper.plan.AtTime(duration * i / 400.0);
    plan << FormatDouble(r.time_s) << ',' << FormatDouble(r.x_m) << ',' << FormatDouble(r.z_m) << ','
         << FormatDouble(r.u_mps) << ',' << FormatDouble(r.w_mps) << ',' << FormatDouble(r.pitch_rad) << ','
         << FormatDouble(r.pitch_rate_radps) << ',' << FormatDouble(r.pitch_accel_radps2) << ','
         << FormatDouble(r.thrust_N) << '\n';
  }
  if (Status s = folder.WriteTable("paper/plan.csv", plan.str(), schema); !s.ok()) return s;
  return folder.WriteFile("paper/runs.json", index.dump(2) + "\n");
}

}  // namespace

FiguresScript LocateFiguresScript() {
  if (const char* env = std::getenv("PERCH_FIGURES_SCRIPT"); env != nullptr && *env != '\0') {
    return {env, "PERCH_FIGURES_SCRIPT"};
  }
  // An installed perch has no source or build tree: its script is at <prefix>/share/perch, beside
  // <prefix>/bin (the install rule of reports/pages/CMakeLists.txt).
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "perch" / "figures.py";
    if (fs::is_regular_file(installed, ec)) return {installed.lexically_normal().string(), "installed"};
  }
  // The copy the build puts into its own tree (configure_file), for perch run where it was built.
  const std::string built = PERCH_BUILD_FIGURES_SCRIPT;
  if (fs::is_regular_file(built, ec)) return {built, "build tree"};
  return {built, "missing"};
}

std::string FiguresScriptPath() { return LocateFiguresScript().path; }

std::string PythonInterpreter() {
  if (const char* env = std::getenv("PERCH_PYTHON"); env != nullptr && *env != '\0') return env;
  if (fs::exists("/usr/bin/python3")) return "/usr/bin/python3";
  return "python3";
}

namespace {

// Runs the figure script with its figures written into a staging folder (listed in the manifest
// while it exists), then records each figure in the manifest and moves it into figures/: every
// figure file perch leaves is listed before it is there. Not ok only when a write fails
// (or a figure's name is taken by a file that is not perch's).
Status DrawFigures(OutputFolder& folder, const ReportOptions& options, HtmlReportStatus* status) {
  const std::string script = FiguresScriptPath();
  if (!fs::exists(script)) {
    status->figures_note = "figures are unavailable: the figure script " + script + " is missing";
    return Status::Ok();
  }
  const std::string staging = ".perch-figures.tmp." + std::to_string(::getpid());
  if (Status s = folder.MakeFolder(staging); !s.ok()) return s;
  if (options.notice) options.notice("drawing figures (" + script + ")");
  ChildResult run;
  if (Status s = RunChild({PythonInterpreter(), script, folder.dir(), folder.Path(staging)}, &run); !s.ok()) {
    run.exit_status = -1;
    run.output = s.message + "\n";
  }
  const int rc = run.exit_status;
  std::vector<std::string> drawn;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder.Path(staging), ec)) {
    if (entry.is_regular_file(ec)) drawn.push_back("figures/" + entry.path().filename().string());
  }
  std::sort(drawn.begin(), drawn.end());
  if (Status s = folder.ClaimAll(drawn); !s.ok()) return s;
  for (const std::string& file : drawn) {
    fs::rename(folder.Path(staging + "/" + fs::path(file).filename().string()), folder.Path(file), ec);
    if (ec) {
      return Status::Failure(folder.Path(file) + ": cannot move the figure into place: " + ec.message());
    }
  }
  fs::remove_all(folder.Path(staging), ec);
  if (Status s = folder.Release(staging + "/"); !s.ok()) return s;
  // The script's output goes through the folder's checked writer: never through a planted symlink.
  if (Status s = folder.WriteFile("figures/figures.log", run.output); !s.ok()) return s;
  std::istringstream in(run.output);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  if (rc == 0) {
    status->figures_available = true;
  } else {
    status->figures_note = "figures are unavailable: " + PythonInterpreter() + " " + script + " failed (" +
                           (last.empty() ? "exit status " + std::to_string(rc) : last) + ")";
  }
  return Status::Ok();
}

}  // namespace

Status CheckReportInputs(const std::string& dir) {
  for (const char* name : {"records.csv", "records.csv.zst"}) {
    const FileRead records = CheckRegularFile(dir + "/" + name);
    if (records == FileRead::kNotRegular) {
      return Status::BadInput(FileReadMessage(records, dir + "/" + name, kDataFileLimitBytes));
    }
  }
  return CheckHtmlReportInputs(dir);
}

Status HasReportableResults(const std::string& dir) {
  if (fs::exists(dir + "/summary.json") || fs::exists(dir + "/sweep.json") || fs::exists(dir + "/tune.json")) {
    return Status::Ok();
  }
  return Status::BadInput(dir + ": no summary.json, sweep.json or tune.json: not the output folder of perch mc, sweep or tune");
}

Status MakeReport(OutputFolder& folder, const ReportOptions& options) {
  const std::string& dir = folder.dir();
  if (Status s = HasReportableResults(dir); !s.ok()) return s;
  HtmlReportStatus status;
  Study study;
  const Status loaded = LoadStudyFromFile(dir + "/study.resolved.yaml", &study);
  if (loaded.ok()) {
    Status traced = WriteRepresentativeTraces(folder, study);
    if (traced.ok()) traced = WritePaperRuns(folder, study);
    if (!traced.ok()) status.traces_note = "trajectories unavailable: " + traced.message;
  } else {
    status.traces_note = "trajectories unavailable: the resolved study does not load: " + loaded.message;
  }
  if (Status s = folder.MakeFolder("figures"); !s.ok()) return s;
  if (status.traces_note.find("does not load") == std::string::npos) {
    // The success limits, for the U_min / U_max lines of the figures.
    const nlohmann::json criteria = {{"min_normal_speed_mps", study.success.min_normal_speed_mps},
                                     {"max_normal_speed_mps", study.success.max_normal_speed_mps},
                                     {"max_tangential_speed_mps", study.success.max_tangential_speed_mps},
                                     {"pitch_tolerance_rad", study.success.pitch_tolerance_rad}};
    if (Status s = folder.WriteFile("figures/criteria.json", criteria.dump(2) + "\n"); !s.ok()) return s;
  }
  if (Status s = DrawFigures(folder, options, &status); !s.ok()) return s;
  std::string html;
  if (Status s = HtmlReport(dir, status, &html); !s.ok()) return s;
  return folder.WriteFile("index.html", html);
}

}  // namespace perch
