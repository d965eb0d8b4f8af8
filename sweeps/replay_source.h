// What one sample index stands for, in a folder perch wrote (mc, a shard, merge, cases, sweep,
// rare --out) or in a study file's own Monte Carlo design: the study that ran (a folder's own
// study.resolved.yaml, command-line overrides included), the sample's perturbation, the run index
// that selects its sensor noise, the record columns and the controllers recorded. It lives in
// sweeps/ because a sweep's run number maps back to a grid point and an inner sample (sweeps/grid.h).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/core/enum_names.h"
#include "engine/core/status.h"
#include "engine/monte_carlo.h"
#include "engine/sampling/importance_sampling.h"
#include "engine/study/study.h"
#include "engine/study/study_reader.h"
#include "sweeps/grid.h"

namespace perch {

enum class ReplayKind { kStudy, kMonteCarlo, kShard, kCases, kSweep, kRare };
inline constexpr EnumName<ReplayKind> kReplayKindNames[] = {
    {ReplayKind::kStudy, "study"},       {ReplayKind::kMonteCarlo, "mc"}, {ReplayKind::kShard, "shard"},
    {ReplayKind::kCases, "cases"},       {ReplayKind::kSweep, "sweep"},   {ReplayKind::kRare, "rare"}};
constexpr std::span<const EnumName<ReplayKind>> NamesOf(ReplayKind) { return kReplayKindNames; }

struct ReplaySample {
  Perturbation perturbation{};
  std::uint64_t run_index = 0;  // RunOne's run_index
  std::string where;            // sweep: the grid point and inner sample; else empty
  // A sweep over a controller option: the controller entries of the sample's grid point (owned by
  // the source); null: the study's.
  const std::vector<ControllerSpec>* controllers = nullptr;
};

class ReplaySource {
 public:
  ReplaySource() = default;
  ReplaySource(const ReplaySource&) = delete;  // the sample map points into study_
  ReplaySource& operator=(const ReplaySource&) = delete;

  // `path`: a folder perch wrote (it holds study.resolved.yaml, and summary.json, shard.json,
  // cases.json, sweep.json or rare.json says which kind), checked against its identity.json first
  // (reports/files/folder_identity.h: a changed study.resolved.yaml or rare.json, or a symlink in
  // their place, is refused with what differs), or a study file. Bad input: neither, a
  // study file with a sweep: section (its runs are numbered by grid point: replay the sweep's
  // folder), or a folder whose files do not load.
  // `overrides` (--set) apply to a study file only: a run folder replays what it ran.
  Status Open(const std::string& path, const StudyOverrides& overrides = {});

  ReplayKind kind() const { return kind_; }
  const Study& study() const { return study_; }
  std::uint64_t sample_count() const { return count_; }
  const std::vector<PerturbationTarget>& columns() const { return columns_; }
  // The controllers the records hold, in study order: every variant, or the one of rare --out.
  const std::vector<std::size_t>& controllers() const { return controllers_; }

  // Not empty when the folder could not be checked against its identity.json (an older perch's
  // folder has none: reports/files/folder_identity.h); the caller shows it as a note.
  const std::string& note() const { return note_; }

  // Bad input when `sample` >= sample_count().
  Status Sample(std::uint64_t sample, ReplaySample* out) const;

 private:
  Status OpenFolder(const std::string& dir);
  Status OpenRare(const std::string& dir);

  ReplayKind kind_ = ReplayKind::kStudy;
  Study study_;
  std::uint64_t count_ = 0;
  std::vector<PerturbationTarget> columns_;
  std::vector<std::size_t> controllers_;
  std::string note_;
  SampleSource draw_;                       // study, mc, shard, cases
  std::unique_ptr<const Grid> grid_;        // sweep
  std::unique_ptr<const ImportanceDesign> rare_;  // rare
};

}  // namespace perch
