#include "cli/cli_support.h"

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "cli/embedded_config.h"
#include "engine/study/output_names.h"
#include "reports/files/output_files.h"

namespace perch {
namespace {

constexpr const char* kDefaultOutputRoot = "perch-out";

std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};

extern "C" void OnStopSignal(int signal_number) {
  g_signal.store(signal_number);
  g_stop.store(true);
  std::signal(signal_number, SIG_DFL);  // a second one ends the process at once
}

}  // namespace

std::string DefaultOutputDir(const Study& study, const std::string& leaf) {
  return std::string(kDefaultOutputRoot) + "/" + study.name + "/" + leaf;
}

bool LoadStudyOrComplain(const std::string& config, Study* study, const StudyOverrides& overrides,
                         const std::string& prefix, std::ostream& err) {
  Status loaded = config.empty()
                      ? LoadStudyFromText(kEmbeddedDefaultStudy, kEmbeddedDefaultStudyName, study, overrides)
                      : LoadStudyFromFile(config, study, overrides);
  // Checked here, on the study the user gave, and not in the reader: the studies perch derives for
  // its own figures add the reserved OpenLoop controller on purpose.
  if (loaded.ok()) loaded = CheckOutputNames(*study).Prefixed(study->source);
  if (!loaded.ok()) err << prefix << ": invalid study: " << loaded.message << "\n";
  return loaded.ok();
}

int FindControllerOrComplain(const Study& study, const std::string& name, int fallback) {
  if (name.empty()) return fallback;
  std::size_t k = 0;
  if (ReportStatus(study.ControllerIndex("--controller", name, &k)) != kExitSuccess) return -1;
  return static_cast<int>(k);
}

std::vector<std::size_t> ChosenControllersOrComplain(const Study& study, const std::string& name) {
  if (!name.empty()) {
    const int k = FindControllerOrComplain(study, name);
    return k < 0 ? std::vector<std::size_t>{} : std::vector<std::size_t>{static_cast<std::size_t>(k)};
  }
  std::vector<std::size_t> all(study.controllers.size());
  for (std::size_t k = 0; k < all.size(); ++k) all[k] = k;
  return all;
}

int WriteOrComplain(const std::string& path, const std::string& content) {
  return ReportStatus(WriteFileAtomically(path, content));
}

int WriteOrComplain(OutputFolder& folder, const std::string& name, const std::string& content) {
  return ReportStatus(folder.WriteFile(name, content));
}

int WriteTableOrComplain(const std::string& path, const std::string& csv, const TableSchema& schema) {
  if (const int code = WriteOrComplain(SchemaSidecarPath(path), TableSchemaJson(schema)); code != kExitSuccess) {
    return code;
  }
  return WriteOrComplain(path, csv);
}

int WriteTableOrComplain(OutputFolder& folder, const std::string& name, const std::string& csv,
                       const TableSchema& schema) {
  return ReportStatus(folder.WriteTable(name, csv, schema));
}

int EnsureParentOrComplain(const std::string& file) {
  const std::filesystem::path parent = std::filesystem::path(file).parent_path();
  return parent.empty() ? kExitSuccess : ReportStatus(EnsureDirectory(parent.string()));
}

std::string PlanSummary(const Study& study) {
  const Plan& p = study.plan;
  char text[512];
  std::snprintf(text, sizeof(text),
                "plan: beta_max = %.3f rad/s^2, T = %.4f s, T_est = %.4f s; start x0 = %.4f m, z0 = %.4f m, "
                "U0 = %.4f m/s, W0 = %.4f m/s; contact U = %.4f m/s at (x, z) = (%.4f, %.4f) m\n",
                p.max_pitch_accel_radps2(), p.min_flight_time_s(), p.duration_s(), p.start().x_m, p.start().z_m,
                p.start().u_mps, p.start().w_mps, p.contact().u_mps, p.contact().x_m, p.contact().z_m);
  return text;
}

ReportOptions ReportOptionsFor(bool quiet) {
  ReportOptions options;
  if (!quiet) options.notice = [](const std::string& line) { std::cerr << "perch report: " << line << "\n"; };
  return options;
}

void ThrowOptionError(const std::string& name, const std::string& text, const std::string& why) {
  std::string lower = why;
  if (!lower.empty()) lower[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(lower[0])));
  throw CLI::ValidationError(name + " = " + text + ": " + lower);  // the one-argument form: no "NAME: " prefix twice
}

CLI::Option* AddNumberOption(CLI::App* app, const std::string& name, double* value, double min, double max,
                             const std::string& help) {
  const auto parse = [name, value, min, max](const std::string& text) {
    double parsed = 0.0;
    std::string why;
    if (!ParseNumber(text, &parsed, &why)) ThrowOptionError(name, text, why);
    if (!(parsed >= min && parsed <= max)) {
      ThrowOptionError(name, text, "Violated constraint: " + FormatDouble(min) + " <= " + name + " <= " + FormatDouble(max));
    }
    *value = parsed;
  };
  return app->add_option_function<std::string>(name, parse, help)->type_name("NUMBER");
}

CLI::Option* AddThreadsOption(CLI::App* app, int* threads) {
  return AddIntegerOption(app, "--threads", threads, 1, kMaxThreads, "Worker threads (default: all cores)");
}

CLI::Option* AddSamplesOption(CLI::App* app, std::int64_t* samples, std::int64_t max, const std::string& help) {
  return AddIntegerOption(app, "--samples", samples, std::int64_t{1}, max, help);
}

CLI::Option* AddSeedOption(CLI::App* app, std::optional<std::uint64_t>* seed) {
  return AddIntegerOption<std::uint64_t>(
      app, "--seed", [seed](std::uint64_t value) { *seed = value; }, 0, std::numeric_limits<std::uint64_t>::max(),
      "Master seed, 0 to 2^64 - 1 (replaces monte_carlo.seed)");
}

void AddOverrideOptions(CLI::App* app, StudyOverrides* overrides) {
  AddSamplesOption(app, &overrides->samples, std::int64_t{1} << 40, "Number of samples (replaces monte_carlo.samples)");
  AddSeedOption(app, &overrides->seed);
  AddSetOption(app, overrides);
}

CLI::Option* AddSetOption(CLI::App* app, StudyOverrides* overrides) {
  return app->add_option("--set", overrides->set,
                  "KEY=VALUE: replace one value of the study, checked as the file is and recorded in "
                  "study.resolved.yaml; repeatable. KEY is the resolved study's dotted path, a list entry by its name: "
                  "--set controllers.Mod.position_gain_Npm=9.1 --set monte_carlo.samples=500")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
}

void SetRunControl(RunControl* control, int threads, ProgressReporter* progress) {
  control->threads = threads;
  control->stop = StopOnSignals::flag();
  control->progress = progress;
}

int MakeReportOrComplain(OutputFolder& folder, bool quiet) {
  const Status made = MakeReport(folder, ReportOptionsFor(quiet));
  if (made.ok()) return kExitSuccess;
  std::cerr << "perch: " << made.message << "\n";
  return kExitRuntimeFailure;  // from the files this run just wrote: never the user's input
}

int FinishResults(OutputFolder& folder, const ResultsEnd& end) {
  if (end.interrupted) {
    std::cerr << "perch: INTERRUPTED: " << end.partial << " in " << folder.dir() << " (" << end.results_file
              << " says \"complete\": false)\n";
    return StopOnSignals::ExitCode();
  }
  if (end.report) {
    if (const int code = MakeReportOrComplain(folder, end.quiet); code != kExitSuccess) return code;
  }
  if (!end.quiet) std::cout << "wrote " << folder.dir() << "/{" << end.written << "}\n";
  return kExitSuccess;
}

StopOnSignals::StopOnSignals() {
  g_stop.store(false);
  g_signal.store(0);
  std::signal(SIGINT, OnStopSignal);
  std::signal(SIGTERM, OnStopSignal);
}

StopOnSignals::~StopOnSignals() {
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

std::atomic<bool>* StopOnSignals::flag() { return &g_stop; }

int StopOnSignals::ExitCode() { return g_signal.load() == SIGTERM ? kExitTerminated : kExitInterrupted; }

CLI::Validator NonEmptyPath() {
  return CLI::Validator(
      [](std::string& value) { return value.empty() ? std::string("expected a path, not an empty string") : ""; },
      "PATH");
}

int OpenOutputFolderOrComplain(OutputFolder& folder, const OutputFolderOptions& options) {
  return ReportStatus(folder.Open(options));
}

std::vector<std::string> CommandInputs(const std::string& config, const Study& study) {
  std::vector<std::string> inputs;
  if (!config.empty()) inputs.push_back(config);
  for (const InputFile& file : study.input_files) inputs.push_back(file.opened);
  return inputs;
}

int OpenOutputFolderOrComplain(OutputFolder& folder, const std::string& dir, const std::string& command, bool force,
                               const std::vector<std::string>& inputs, const std::vector<std::string>& writes) {
  OutputFolderOptions options;
  options.dir = dir;
  options.command = command;
  options.force = force;
  options.inputs = inputs;
  options.writes = writes;
  return OpenOutputFolderOrComplain(folder, options);
}

int CheckOutputFileOrComplain(const std::string& path, const std::string& option,
                              const std::vector<std::string>& inputs, bool force, const std::string& content) {
  return ReportStatus(CheckOutputFile(path, option, inputs, force, FileSignature(content)));
}

namespace {

// The title ("perch trace", "perch records") of the schema sidecar at `path`, or "" when it is not a
// sidecar perch writes. Every sidecar opens with the same "$schema" key, so its first key alone
// would let a trace's sidecar vouch for replacing that trace with records (issue 25 item 9): the
// kind is the title, the line after it. `ours` is a sidecar perch writes, whose opening it shares.
std::string SidecarTitle(const std::string& path, const std::string& ours) {
  const std::string key = "\"title\": \"";
  const std::string opening = ours.substr(0, ours.find(key) + key.size());
  std::ifstream in(path, std::ios::binary);
  std::string head(opening.size() + 256, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  if (!head.starts_with(opening)) return "";
  const std::size_t end = head.find("\",\n", opening.size());
  return end == std::string::npos ? "" : head.substr(opening.size(), end - opening.size());
}

}  // namespace

int CheckTableFileOrComplain(const std::string& path, const std::string& option, const std::vector<std::string>& inputs,
                             bool force, const std::string& csv, const TableSchema& schema) {
  // A CSV perch wrote with other columns (the records of another study) has another header line:
  // its sidecar, perch's and of the same kind, marks it as perch's. One of another kind is not.
  const std::string sidecar = SchemaSidecarPath(path);
  const std::string sidecar_text = TableSchemaJson(schema);
  const std::string title = SidecarTitle(sidecar, sidecar_text);
  if (!force && !title.empty() && title != schema.name) {
    return ReportStatus(Status::BadInput(option + " " + path + ": is a " + title + " table (its sidecar " + sidecar +
                                         " says so), not a " + schema.name + " one: perch replaces only a file of "
                                         "the same kind; pass --force to replace it, or choose another path"));
  }
  const int code = CheckOutputFileOrComplain(path, option, inputs, force || title == schema.name, csv);
  if (code != kExitSuccess) return code;
  return CheckOutputFileOrComplain(sidecar, option + " (its schema sidecar)", inputs, force, sidecar_text);
}

int ExitCodeOf(const Status& status) {
  switch (status.code) {
    case StatusCode::kOk: return kExitSuccess;
    case StatusCode::kBadInput: return kExitBadInput;
    case StatusCode::kFailure: return kExitRuntimeFailure;
    case StatusCode::kInternal: return kExitRuntimeFailure;
    case StatusCode::kStopped: return StopOnSignals::ExitCode();
    case StatusCode::kTargetNotReached: return kExitTargetNotReached;
  }
  return kExitRuntimeFailure;
}

int ReportStatus(const Status& status, const std::string& prefix, std::ostream& err) {
  if (!status.ok()) {
    err << prefix << ": " << (status.code == StatusCode::kInternal ? "internal error: " : "") << status.message << "\n";
  }
  return ExitCodeOf(status);
}

void SetExample(CLI::App* command, const std::string& example) { command->footer("Example:\n  " + example); }

}  // namespace perch
