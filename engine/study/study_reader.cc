#include "engine/study/study_reader.h"

#include <filesystem>
#include <memory>
#include <set>
#include <stdexcept>
#include <system_error>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "controllers/plugin_loader.h"
#include "engine/core/config_reader.h"
#include "engine/core/format.h"
#include "engine/core/text_file.h"
#include "engine/sampling/plant_validity.h"
#include "engine/sampling/sampler.h"
#include "engine/study/cases_file.h"
#include "engine/study/plausibility.h"
#include "engine/study/section_readers.h"
#include "engine/study/set_overrides.h"
#include "engine/study/study_names.h"

namespace perch {
namespace {

// The name is a folder name under perch-out/: one plain path component, of the plainest characters.
void ReadStudyName(ConfigMap& root, Study* study) {
  root.Read("name", &study->name);
  RequireName(root, "name", "name", study->name);
  if (study->name.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_.-") !=
      std::string::npos) {
    root.Fail("name", "name = " + ShowName(study->name) + ". Violated constraint: letters, digits, '_', '.', '-' only "
                                                        "(it names the output folder), not . or ..");
  }
}

// `plugins:`: controller plugins (controllers/plugin.h), each relative to the study file, opened
// before the controllers are read so that their types exist. The resolved study names each by its
// absolute path (a run's folder replays from anywhere); the file's hash joins the run's identity as
// `plugins[i]`, like a cases file's.
void ReadPlugins(ConfigMap& root, Study* study) {
  if (!root.Has("plugins")) return;
  const YAML::Node list = root.Raw("plugins");
  if (!list.IsSequence() || list.size() == 0) {
    root.Fail("plugins", "plugins: expected a non-empty list of plugin files (shared libraries built with "
                         "perch_add_controller_plugin), relative to the study file");
  }
  YAML::Node resolved(YAML::NodeType::Sequence);
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string key = "plugins[" + std::to_string(i) + "]";
    // Refusals name the entry's own line (a list over several lines), or the --set that gave it.
    const auto fail = [&](const std::string& message) {
      throw ConfigError(root.LocationOf(list[i], key) + ": " + message);
    };
    if (!list[i].IsScalar() || list[i].Scalar().empty()) fail(key + ": expected the path of a plugin file");
    const std::string written = list[i].Scalar();
    std::filesystem::path path(written);
    if (path.is_relative()) path = std::filesystem::path(study->source).parent_path() / path;
    std::error_code ec;
    const std::filesystem::path absolute = std::filesystem::absolute(path, ec).lexically_normal();
    LoadedPlugin plugin;
    if (Status loaded = LoadControllerPlugin(absolute.string(), &plugin); !loaded.ok()) {
      fail(key + " = " + written + ": " + loaded.message +
           (std::filesystem::path(written).is_relative() ? " (a relative path is relative to the study file's folder)"
                                                         : ""));
    }
    for (const InputFile& earlier : study->input_files) {
      if (earlier.opened == plugin.path) fail(key + " = " + written + ": names a plugin listed before it");
    }
    study->input_files.push_back({key, written, plugin.path, plugin.hash});
    resolved.push_back(plugin.path);
  }
  root.RecordResolved("plugins", resolved);
}

// The placeholder a cases file's rows take in the resolved form until it is emitted: a row as a
// YAML map costs some 25 KB of yaml-cpp nodes (21 keys), so 200k rows took 5 GB (issue 25 item 4);
// the rows are written as text instead, in the emitter's own form (ResolvedCaseText).
constexpr const char* kCasesFilePlaceholder = "perch-cases-file-rows-placeholder";

// One case as yaml-cpp emits it as an entry of the top-level `cases:` list: the name as the
// emitter would quote it, every target with FormatDouble's plain number.
void AppendResolvedCase(const Case& c, std::string* text) {
  YAML::Emitter name;
  name << YAML::BeginMap << YAML::Key << "name" << YAML::Value << c.name << YAML::EndMap;
  *text += "  - ";
  *text += name.c_str();
  *text += '\n';
  for (std::size_t t = 0; t < kPerturbationCount; ++t) {
    *text += "    " + ToString(static_cast<PerturbationTarget>(t)) + ": " + FormatDouble(c.perturbation[t]) + '\n';
  }
}

// `cases_file:`: its rows join the study's cases (names unique across both, each plant physical),
// the file is recorded with its hash, and the resolved study holds its cases inline: it must load
// beside a run's results, where the file is not (perch replay RUN_DIR, perch merge, the report).
// Their text goes to *resolved_cases (a placeholder entry holds its place: ReadStudy splices it).
void ReadCasesFileInto(ConfigMap& root, YAML::Node resolved, std::set<std::string>* case_names, Study* study,
                       std::string* resolved_cases) {
  std::string cases_file;
  root.Read("cases_file", &cases_file);
  if (cases_file.empty()) return;
  // Relative to the study file, so a study and its cases travel together.
  std::filesystem::path path(cases_file);
  if (path.is_relative()) path = std::filesystem::path(study->source).parent_path() / path;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    root.Fail("cases_file", "cases_file = " + cases_file + ": " +
                                (std::filesystem::exists(path, ec) ? "is not a regular file" : "no such file") +
                                " (" + path.string() + "; a relative path is relative to the study file's folder)");
  }
  std::string content_hash;
  std::vector<Case> file_cases;
  if (const Status read = ReadCasesFile(path.string(), cases_file, &file_cases, &content_hash); !read.ok()) {
    root.Fail("cases_file", read.message);  // the study's line, then the file's
  }
  study->input_files.push_back({"cases_file", cases_file, path.string(), content_hash});
  study->cases.reserve(study->cases.size() + file_cases.size());
  for (Case& c : file_cases) {
    if (!case_names->insert(c.name).second) {
      root.Fail("cases_file", "case name " + c.name + " in " + cases_file + " is used twice");
    }
    if (Status physical = CheckPerturbationIsPhysical(study->vehicle, c.perturbation); !physical.ok()) {
      root.Fail("cases_file", "case " + c.name + " in " + cases_file + ": " + physical.message);
    }
    if (Status pitch = CheckCaseInitialPitch(c); !pitch.ok()) {
      root.Fail("cases_file", "in " + cases_file + ": " + pitch.message);
    }
    AppendResolvedCase(c, resolved_cases);
    study->cases.push_back(std::move(c));
  }
  if (!file_cases.empty()) resolved["cases"].push_back(kCasesFilePlaceholder);
  resolved["cases_file"] = "";
}

// The emitted resolved form with the cases file's rows in place of their placeholder entry.
std::string SpliceResolvedCases(std::string emitted, const std::string& resolved_cases) {
  if (resolved_cases.empty()) return emitted;
  const std::string line = std::string("  - ") + kCasesFilePlaceholder + "\n";
  const std::size_t at = emitted.find(line);
  if (at == std::string::npos) throw std::logic_error("the resolved study lost its cases file placeholder");
  return emitted.replace(at, line.size(), resolved_cases);
}

// The command line's --samples and --seed, recorded in the resolved form; then the sampler's limits,
// which depend on the final sample count, so a run fails at load time, not mid-run.
void ApplyOverrides(const ConfigMap& root, const StudyOverrides& overrides, YAML::Node resolved, Study* study) {
  if (overrides.samples >= 0) {
    if (overrides.samples < 1) throw ConfigError("--samples = 0. Violated constraint: samples >= 1");
    study->monte_carlo.samples = overrides.samples;
    resolved["monte_carlo"]["samples"] = overrides.samples;
  }
  if (overrides.seed) {
    study->monte_carlo.seed = *overrides.seed;
    resolved["monte_carlo"]["seed"] = *overrides.seed;
  }
  // Latin hypercube keeps one permutation of all samples per dimension, indexed in 32 bits
  // (engine/sampling/sampler.h).
  if (study->monte_carlo.sampler == SamplerKind::kLatinHypercube && study->has_monte_carlo_perturbations() &&
      study->monte_carlo.samples >= (std::int64_t{1} << 32)) {
    root.Fail("monte_carlo", "monte_carlo.samples = " + std::to_string(study->monte_carlo.samples) +
                                 ". Violated constraint: samples < 2^32 with sampler latin_hypercube");
  }
  RequireLatinHypercubeMemory(root, study->monte_carlo);
}

// The sections after the cases, each checked against those read before it.
void ReadRunSections(ConfigMap& root, Study* study) {
  study->monte_carlo = ReadMonteCarlo(root.Child("monte_carlo"), study->vehicle);
  if (root.Has("sweep")) study->sweep = ReadSweep(root.Child("sweep"), study->monte_carlo, study->vehicle, *study);
  RequireDragForWind(root, *study);
  if (root.Has("gate")) {
    std::vector<std::string> controller_names;
    for (const ControllerSpec& c : study->controllers) controller_names.push_back(c.name);
    ReadGate(root.Child("gate"), controller_names, &study->gate);
  }
  if (root.Has("ablation")) ReadAblation(root.Child("ablation"), *study, &study->ablation);
  if (root.Has("tune")) study->tune = ReadTune(root.Child("tune"));
  study->gate.bounds = {study->success.min_normal_speed_mps, study->success.max_normal_speed_mps,
                        study->plan_options.target_z_m};
}

// `label` names the text in messages: the source, or its resolved form when --set applies to that.
Study ReadStudy(const YAML::Node& document, const std::string& source, const StudyOverrides& overrides,
                const std::string& label) {
  // An empty file, one of comments only, or `~`: nothing that says it is a study.
  if (!document || document.IsNull()) {
    throw ConfigError(source + ":1: the study is empty (no YAML map, or a null document). Expected a map of keys "
                               "such as name, vehicle, plan, monte_carlo");
  }
  auto file = std::make_shared<const std::string>(label);
  // --set edits the document in place: LoadStudyFromText parsed it for this read alone (a clone
  // would lose every node's line).
  YAML::Node read = document;
  auto origins = std::make_shared<ValueOrigins>();
  if (!overrides.set.empty()) ApplySetArguments(overrides.set, read, origins.get());
  YAML::Node resolved(YAML::NodeType::Map);
  ConfigMap root(read, "", file, resolved, origins);
  Study study;
  study.source = source;
  ReadStudyName(root, &study);
  ReadPlugins(root, &study);
  ReadVehicle(root.Child("vehicle"), &study.vehicle);
  ReadPlan(root.Child("plan"), &study.plan_options);
  ReadSimulation(root.Child("simulation"), &study.simulation);
  ReadSuccess(root.Child("success"), &study.success);
  if (Status built = Plan::Build(study.vehicle, study.plan_options, &study.plan); !built.ok()) {
    root.Fail("plan", built.message);
  }
  RequireStartAboveFloor(root, study);
  ReadFlightComputer(root.Child("flight_computer"), &study.flight_computer);
  study.controllers = ReadControllers(root, study.vehicle, study.plan, study.flight_computer);
  std::set<std::string> case_names;
  study.cases = ReadCases(root, study.vehicle, &case_names);
  std::string resolved_cases;
  ReadCasesFileInto(root, resolved, &case_names, &study, &resolved_cases);
  ReadRunSections(root, &study);
  root.RejectUnknownKeys();
  ApplyOverrides(root, overrides, resolved, &study);

  for (ControllerSpec& spec : study.controllers) SetInitialRotors(study, &spec);
  YAML::Emitter out;
  out << resolved;
  study.resolved_yaml = SpliceResolvedCases(std::string(out.c_str()) + "\n", resolved_cases);
  return study;
}

}  // namespace

Status LoadStudyFromText(const std::string& yaml_text, const std::string& source_name, Study* study,
                         const StudyOverrides& overrides) {
  try {
    if (overrides.set.empty()) {
      *study = ReadStudy(ParseYaml(yaml_text, source_name), source_name, overrides, source_name);
      return Status::Ok();
    }
    // --set addresses the resolved form, where every key is written out and every list entry
    // (the default controllers included) has its name; the files the study read stay its inputs.
    const Study as_written = ReadStudy(ParseYaml(yaml_text, source_name), source_name, {}, source_name);
    const std::string label = source_name + " (resolved, with --set)";
    Study applied = ReadStudy(ParseYaml(as_written.resolved_yaml, label), source_name, overrides, label);
    applied.input_files = as_written.input_files;
    *study = std::move(applied);
    return Status::Ok();
  } catch (const ConfigError& e) {
    return Status::BadInput(e.what());
  }
}

Status LoadStudyFromFile(const std::string& path, Study* study, const StudyOverrides& overrides) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {  // it opens, and reads as an empty study
    return Status::BadInput(path + ": is a directory. Expected a study YAML file");
  }
  std::string text;
  const FileRead read = ReadFile(path, kStudyFileLimitBytes, &text);
  if (read != FileRead::kOk) {
    std::string message = read == FileRead::kCannotOpen
                              ? path + ": cannot open the study file for reading (" + OpenFailureReason(path) + ")"
                              : FileReadMessage(read, path, kStudyFileLimitBytes);
    // A path that names no readable study is the user's input; an error mid-read is the system's.
    return read == FileRead::kReadError ? Status::Failure(std::move(message)) : Status::BadInput(std::move(message));
  }
  return LoadStudyFromText(text, path, study, overrides);
}

}  // namespace perch
