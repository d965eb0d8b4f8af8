#include "sweeps/replay_source.h"

#include <filesystem>

#include <nlohmann/json.hpp>

#include "engine/core/format.h"
#include "engine/core/text_file.h"
#include "engine/study/study_reader.h"
#include "reports/files/folder_identity.h"
#include "reports/files/rare_folder.h"
#include "reports/forms/rare_report.h"

namespace perch {
namespace {

namespace fs = std::filesystem;

// The file that says which command wrote a folder, in the order they are looked for.
struct FolderMark {
  const char* file;
  ReplayKind kind;
};
constexpr FolderMark kFolderMarks[] = {{"sweep.json", ReplayKind::kSweep},
                                       {kRareFileName, ReplayKind::kRare},
                                       {"cases.json", ReplayKind::kCases},
                                       {"shard.json", ReplayKind::kShard},
                                       {"summary.json", ReplayKind::kMonteCarlo}};

std::vector<std::size_t> AllControllers(const Study& study) {
  std::vector<std::size_t> all(study.controllers.size());
  for (std::size_t k = 0; k < all.size(); ++k) all[k] = k;
  return all;
}

}  // namespace

Status ReplaySource::Open(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return OpenFolder(path);
  if (!fs::exists(fs::symlink_status(path, ec))) {
    return Status::BadInput(path + ": no such file or folder. Expected a run folder perch wrote (mc, a shard, "
                                   "merge, cases, sweep, rare --out) or a study YAML file");
  }
  if (const Status loaded = LoadStudyFromFile(path, &study_); !loaded.ok()) return loaded.Prefixed("invalid study");
  if (study_.sweep.enabled()) {
    return Status::BadInput(path + " has a sweep: section, and a sweep numbers its records by grid point and inner "
                                   "sample, not by this study's Monte Carlo design. Replay the sweep's run folder "
                                   "instead: perch replay RUN_DIR --sample I (RUN_DIR as written by perch sweep, "
                                   "default perch-out/" + study_.name + "/sweep)");
  }
  kind_ = ReplayKind::kStudy;
  controllers_ = AllControllers(study_);
  const bool sampled = study_.has_monte_carlo_perturbations();
  count_ = sampled ? static_cast<std::uint64_t>(study_.monte_carlo.samples) : study_.cases.size();
  if (Status s = MakeSampleSource(study_, count_, &draw_, &columns_); !s.ok()) return s.Prefixed("invalid study");
  return Status::Ok();
}

Status ReplaySource::OpenFolder(const std::string& dir) {
  std::error_code ec;
  const FolderMark* mark = nullptr;
  for (const FolderMark& m : kFolderMarks) {
    if (mark == nullptr && fs::exists(dir + "/" + m.file, ec)) mark = &m;
  }
  if (mark == nullptr) {
    return Status::BadInput(dir + ": not a folder perch wrote. Expected one of sweep.json, rare.json, cases.json, "
                                  "shard.json or summary.json beside study.resolved.yaml");
  }
  kind_ = mark->kind;
  // First: a changed study.resolved.yaml (or rare.json) would rerun something else with no warning.
  if (Status s = CheckFolderIdentity(dir, &note_); !s.ok()) return s.Prefixed("replay refused");
  const std::string resolved = dir + "/" + kResolvedStudyFileName;
  if (const Status loaded = LoadStudyFromFile(resolved, &study_); !loaded.ok()) {
    return loaded.Prefixed(resolved + ": the run's study does not load");
  }
  if (Status s = CheckInputsAsRecorded(dir, study_.input_files); !s.ok()) return s.Prefixed("replay refused");
  controllers_ = AllControllers(study_);
  switch (kind_) {
    case ReplayKind::kSweep: {
      if (!study_.sweep.enabled()) return Status::BadInput(resolved + ": no sweep: section beside sweep.json");
      grid_ = std::make_unique<const Grid>(study_, study_.sweep);
      count_ = grid_->node_count() * grid_->samples_per_node();
      columns_ = grid_->RecordColumns();
      return Status::Ok();
    }
    case ReplayKind::kRare: return OpenRare(dir);
    case ReplayKind::kCases:
      count_ = study_.cases.size();
      if (Status s = MakeCaseSource(study_, &draw_, &columns_); !s.ok()) return s.Prefixed(resolved);
      return Status::Ok();
    default: {
      // perch mc (a shard, a merge): the design of monte_carlo.samples samples, or the cases.
      const bool sampled = study_.has_monte_carlo_perturbations();
      count_ = sampled ? static_cast<std::uint64_t>(study_.monte_carlo.samples) : study_.cases.size();
      if (Status s = MakeSampleSource(study_, count_, &draw_, &columns_); !s.ok()) return s.Prefixed(resolved);
      return Status::Ok();
    }
  }
}

Status ReplaySource::OpenRare(const std::string& dir) {
  const std::string file = dir + "/" + kRareFileName;
  std::string text;
  if (const FileRead read = ReadFile(file, kDataFileLimitBytes, &text); read != FileRead::kOk) {
    return Status::BadInput(FileReadMessage(read, file, kDataFileLimitBytes));
  }
  RareProposal proposal;
  if (Status s = ReadRareProposal(nlohmann::json::parse(text, nullptr, false), &proposal); !s.ok()) {
    return Status::BadInput(dir + "/" + s.message);
  }
  const int k = study_.FindController(proposal.controller);
  if (k < 0) return Status::BadInput(file + ": controller " + proposal.controller + " is not in the run's study");
  controllers_ = {static_cast<std::size_t>(k)};
  try {
    rare_ = std::make_unique<const ImportanceDesign>(study_.monte_carlo, proposal.shifts, proposal.nominal_fraction,
                                                     study_.monte_carlo.seed);
  } catch (const std::invalid_argument& e) {
    return Status::BadInput(file + ": " + e.what());
  }
  count_ = proposal.samples;
  for (const PerturbationSpec& s : study_.monte_carlo.perturbations) columns_.push_back(s.target);
  return Status::Ok();
}

Status ReplaySource::Sample(std::uint64_t sample, ReplaySample* out) const {
  if (sample >= count_) {
    return Status::BadInput("--sample " + std::to_string(sample) + ": out of range. Violated constraint: 0 <= sample < " +
                            std::to_string(count_) + " (the " + ToString(kind_) + "'s samples)");
  }
  out->run_index = sample;
  out->where.clear();
  out->controllers = nullptr;
  if (grid_) {
    std::size_t node = 0;
    std::uint64_t inner = 0;
    grid_->PointOf(sample, &node, &inner);
    out->perturbation = grid_->Draw(node, inner);
    if (grid_->sets_controller_options()) out->controllers = &grid_->ControllersAt(node);
    out->where = "grid point " + std::to_string(node) + " (" + grid_->axes()[0].TargetName() + " index " +
                 std::to_string(grid_->I(node)) +
                 (grid_->dimensions() == 2
                      ? ", " + grid_->axes()[1].TargetName() + " index " + std::to_string(grid_->J(node))
                      : std::string()) +
                 "), inner sample " + std::to_string(inner);
  } else if (rare_) {
    double weight = 0.0;
    std::size_t component = 0;
    out->perturbation = rare_->Draw(sample, &weight, &component);
    out->where = "importance draw from " + (component == 0 ? std::string("the nominal component")
                                                           : "shifted component " + std::to_string(component)) +
                 ", weight " + FormatDouble(weight);
  } else {
    out->perturbation = draw_(sample);
  }
  return Status::Ok();
}

}  // namespace perch
