#include "reports/mc_run.h"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "engine/batch.h"
#include "engine/exit_codes.h"
#include "engine/format.h"
#include "reports/mc_summary.h"
#include "reports/mpi_ranks.h"
#include "reports/output_files.h"
#include "reports/progress.h"
#include "reports/records_checkpoint.h"
#include "reports/records_csv.h"
#include "sweeps/perturbation_design.h"

namespace perch {
namespace {

// Files perch writes into an mc output folder; --force removes these (and only these).
constexpr const char* kOwnFiles[] = {"records.csv", "records.chunks", "summary.json", "run_info.json",
                                     "study.resolved.yaml", "shard.json"};

// Rank 0's end of the pipeline: takes finished blocks in sample order, appends their rows as one
// checkpointed chunk, adds them to the summary and decides whether --until-halfwidth is reached.
class BlockWriter {
 public:
  BlockWriter(const Study& study, RecordsCheckpoint* records, McSummary* summary, Progress* progress,
              double halfwidth, std::uint64_t next_sample)
      : study_(study), records_(records), summary_(summary), progress_(progress), halfwidth_(halfwidth),
        next_(next_sample) {}

  SinkVerdict Write(std::uint64_t first, std::uint64_t samples, const std::string& rows,
                    std::span<const RunResult> results) {
    if (!records_->Append(first, samples, rows, &error_)) return SinkVerdict::kFailed;
    summary_->Add(first, results);
    next_ = first + samples;
    progress_->Update(next_);
    return Narrow() ? SinkVerdict::kStop : SinkVerdict::kContinue;
  }
  bool Narrow() const {
    if (halfwidth_ <= 0.0) return false;
    bool narrow = true;
    for (std::size_t k = 0; k < study_.controllers.size(); ++k) narrow = narrow && summary_->SuccessHalfWidth(k) <= halfwidth_;
    return narrow;
  }
  std::uint64_t next() const { return next_; }
  const std::string& error() const { return error_; }
  void set_error(std::string error) { error_ = std::move(error); }

 private:
  const Study& study_;
  RecordsCheckpoint* records_;
  McSummary* summary_;
  Progress* progress_;
  double halfwidth_;
  std::uint64_t next_;
  std::string error_;
};

// The whole run in this process: local indices are global ones.
class LocalSink : public BatchSink {
 public:
  LocalSink(const RecordsLayout& layout, BlockWriter* writer) : layout_(layout), writer_(writer) {}
  SinkVerdict ConsumeBlock(std::uint64_t first_index, std::span<const Perturbation> perturbations,
                           std::span<const RunResult> results) override {
    rows_.clear();
    FormatRecordRows(layout_, first_index, perturbations, results, &rows_);
    return writer_->Write(first_index, perturbations.size(), rows_, results);
  }

 private:
  const RecordsLayout& layout_;
  BlockWriter* writer_;
  std::string rows_;
};

// MPI: global blocks of `block` samples from `start`; rank r owns blocks r, r + N, ... and runs them
// as its local index space [0, LocalCount), block by block.
struct BlockPlan {
  std::uint64_t start = 0, end = 0, block = 1;
  int ranks = 1;
  std::uint64_t Blocks() const { return end > start ? (end - start + block - 1) / block : 0; }
  std::uint64_t GlobalFirst(int rank, std::uint64_t local_index) const {
    return start + ((local_index / block) * ranks + rank) * block + local_index % block;
  }
  std::uint64_t LocalCount(int rank) const {
    const std::uint64_t blocks = Blocks();
    if (blocks <= static_cast<std::uint64_t>(rank)) return 0;
    const std::uint64_t owned = (blocks - rank + ranks - 1) / ranks;
    std::uint64_t count = owned * block;
    if ((blocks - 1) % ranks == static_cast<std::uint64_t>(rank)) count -= blocks * block - (end - start);
    return count;
  }
};

class MpiRootSink : public BatchSink {
 public:
  MpiRootSink(const RecordsLayout& layout, const BlockPlan& plan, McRanks* ranks, BlockWriter* writer)
      : layout_(layout), plan_(plan), ranks_(ranks), writer_(writer) {}
  SinkVerdict ConsumeBlock(std::uint64_t first_index, std::span<const Perturbation> perturbations,
                           std::span<const RunResult> results) override {
    const std::uint64_t own_block = (first_index / plan_.block) * plan_.ranks;
    const SinkVerdict drained = DrainUntil(own_block);
    if (drained != SinkVerdict::kContinue) return drained;
    const std::uint64_t global = plan_.start + own_block * plan_.block;
    rows_.clear();
    FormatRecordRows(layout_, global, perturbations, results, &rows_);
    next_block_ = own_block + 1;
    return writer_->Write(global, perturbations.size(), rows_, results);
  }
  // Receives and writes the other ranks' blocks up to (not including) global block `until`.
  SinkVerdict DrainUntil(std::uint64_t until) {
    while (next_block_ < until) {
      const int from = static_cast<int>(next_block_ % plan_.ranks);
      std::uint64_t first = 0, samples = 0;
      ranks_->ReceiveBlock(from, &first, &samples, &rows_);
      results_.clear();
      std::uint64_t parsed = 0;
      std::string error;
      if (first != plan_.start + next_block_ * plan_.block ||
          !ParseRecordRows(layout_, rows_, first, &results_, &parsed, &error) || parsed != samples) {
        writer_->set_error("internal error: block from rank " + std::to_string(from) + " is malformed: " + error);
        return SinkVerdict::kFailed;
      }
      ++next_block_;
      const SinkVerdict verdict = writer_->Write(first, samples, rows_, results_);
      if (verdict != SinkVerdict::kContinue) return verdict;
    }
    return SinkVerdict::kContinue;
  }

 private:
  const RecordsLayout& layout_;
  BlockPlan plan_;
  McRanks* ranks_;
  BlockWriter* writer_;
  std::uint64_t next_block_ = 0;
  std::string rows_;
  std::vector<RunResult> results_;
};

class MpiWorkerSink : public BatchSink {
 public:
  MpiWorkerSink(const RecordsLayout& layout, const BlockPlan& plan, McRanks* ranks)
      : layout_(layout), plan_(plan), ranks_(ranks) {}
  SinkVerdict ConsumeBlock(std::uint64_t first_index, std::span<const Perturbation> perturbations,
                           std::span<const RunResult> results) override {
    const std::uint64_t global = plan_.GlobalFirst(ranks_->rank(), first_index);
    rows_.clear();
    FormatRecordRows(layout_, global, perturbations, results, &rows_);
    ranks_->SendBlock(global, perturbations.size(), rows_);
    return SinkVerdict::kContinue;
  }

 private:
  const RecordsLayout& layout_;
  BlockPlan plan_;
  McRanks* ranks_;
  std::string rows_;
};

std::string ReadText(const std::string& path, bool* ok) {
  std::ifstream in(path, std::ios::binary);
  *ok = static_cast<bool>(in);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string ShowNode(const YAML::Node& node) {
  if (!node || node.IsNull()) return "(absent)";
  if (node.IsScalar()) return node.Scalar();
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

std::string FirstDifference(const YAML::Node& a, const YAML::Node& b, const std::string& path) {
  const std::string here = path.empty() ? "(the document)" : path;
  if (a.Type() != b.Type()) return here + ": " + ShowNode(a) + " (before) vs " + ShowNode(b) + " (now)";
  if (a.IsMap()) {
    for (const auto& entry : a) {
      const std::string key = entry.first.Scalar();
      const std::string sub = path.empty() ? key : path + "." + key;
      if (!b[key]) return sub + ": " + ShowNode(entry.second) + " (before) vs (absent) (now)";
      const std::string d = FirstDifference(entry.second, b[key], sub);
      if (!d.empty()) return d;
    }
    for (const auto& entry : b) {
      const std::string key = entry.first.Scalar();
      if (!a[key]) return (path.empty() ? key : path + "." + key) + ": (absent) (before) vs " + ShowNode(entry.second) + " (now)";
    }
    return "";
  }
  if (a.IsSequence()) {
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
      const std::string d = FirstDifference(a[i], b[i], path + "[" + std::to_string(i) + "]");
      if (!d.empty()) return d;
    }
    if (a.size() != b.size()) {
      return here + ": " + std::to_string(a.size()) + " entries (before) vs " + std::to_string(b.size()) + " (now)";
    }
    return "";
  }
  if (a.IsScalar() && a.Scalar() != b.Scalar()) return here + ": " + a.Scalar() + " (before) vs " + b.Scalar() + " (now)";
  return "";
}

bool DirectoryHasEntries(const std::string& dir) {
  std::error_code ec;
  return std::filesystem::is_directory(dir, ec) && !std::filesystem::is_empty(dir, ec);
}

// True when `dir` holds nothing but perch's own files (and temporaries of WriteFileAtomically):
// what a run killed before its first records chunk leaves behind.
bool OnlyOwnFiles(const std::string& dir) {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    bool own = false;
    for (const char* file : kOwnFiles) own = own || name == file || name.starts_with(std::string(file) + ".tmp.");
    if (!own) return false;
  }
  return true;
}

}  // namespace

std::string DescribeStudyDifference(const std::string& before_yaml, const std::string& now_yaml) {
  if (before_yaml == now_yaml) return "";
  try {
    const std::string d = FirstDifference(YAML::Load(before_yaml), YAML::Load(now_yaml), "");
    return d.empty() ? "the resolved studies differ in formatting only" : d;
  } catch (const YAML::Exception&) {
    return "the folder's study.resolved.yaml is not readable YAML";
  }
}

void ShardRange(std::uint64_t samples, int index, int count, std::uint64_t* first, std::uint64_t* end) {
  // samples <= 2^40 and count <= 2^20 keep the products inside 64 bits.
  *first = samples * static_cast<std::uint64_t>(index - 1) / static_cast<std::uint64_t>(count);
  *end = samples * static_cast<std::uint64_t>(index) / static_cast<std::uint64_t>(count);
}

bool MakeSampleSource(const Study& study, std::uint64_t sample_count,
                      std::function<Perturbation(std::uint64_t)>* draw, std::vector<PerturbationTarget>* columns,
                      std::string* error) {
  columns->clear();
  if (study.has_monte_carlo_perturbations()) {
    auto design = std::make_shared<const PerturbationDesign>(study.monte_carlo, sample_count, study.monte_carlo.seed);
    for (const PerturbationSpec& s : design->specs()) columns->push_back(s.target);
    *draw = [design](std::uint64_t i) { return design->Draw(i); };
    return true;
  }
  if (!study.cases.empty()) {
    for (std::size_t t = 0; t < kPerturbationCount; ++t) {
      for (const Case& c : study.cases) {
        if (c.perturbation[t] != 0.0) {
          columns->push_back(static_cast<PerturbationTarget>(t));
          break;
        }
      }
    }
    const std::vector<Case>* cases = &study.cases;
    *draw = [cases](std::uint64_t i) { return (*cases)[i].perturbation; };
    return true;
  }
  *error = study.source + ": the study has neither monte_carlo.perturbations nor cases: nothing to sample";
  return false;
}

McResult RunMonteCarlo(const Study& study, const McOptions& options) {
  McResult result;
  McRanks single(false);  // a single rank, used when the caller gave none
  McRanks& ranks = options.ranks != nullptr ? *options.ranks : single;
  const bool root = ranks.rank() == 0;
  result.writer = root;
  const auto fail = [&](int code, const std::string& message) {
    if (root && !message.empty()) std::cerr << "perch: " << message << "\n";
    result.exit_code = code;
    return result;
  };
  const bool cases_only = !study.has_monte_carlo_perturbations();
  const bool sharded = options.shard_count > 0;
  std::uint64_t samples = cases_only ? study.cases.size() : static_cast<std::uint64_t>(study.monte_carlo.samples);
  if (options.until_halfwidth > 0.0) {
    if (!cases_only && study.monte_carlo.sampler == SamplerKind::kLatinHypercube) {
      return fail(kExitBadInput, "--until-halfwidth needs a prefix-stable sampler (pseudo_random or sobol); "
                                 "latin_hypercube depends on the sample count");
    }
    if (sharded || ranks.size() > 1) {
      return fail(kExitBadInput, "--until-halfwidth decides after each block whether to go on, so it runs in one "
                                 "process only: not with --shard or under mpirun");
    }
    if (!cases_only) samples = options.max_samples;
  }
  if (sharded && (options.shard_index < 1 || options.shard_index > options.shard_count ||
                  options.shard_count > (1 << 20))) {
    return fail(kExitBadInput, "--shard " + std::to_string(options.shard_index) + "/" +
                                   std::to_string(options.shard_count) +
                                   ". Violated constraint: 1 <= K <= N <= 2^20");
  }
  std::uint64_t first = 0, end = samples;
  if (sharded) ShardRange(samples, options.shard_index, options.shard_count, &first, &end);
  std::function<Perturbation(std::uint64_t)> draw;
  std::vector<PerturbationTarget> columns;
  std::string error;
  if (!MakeSampleSource(study, samples, &draw, &columns, &error)) return fail(kExitBadInput, "invalid study: " + error);
  const RecordsLayout layout = MakeRecordsLayout(study, columns);
  const std::uint64_t block = std::max<std::uint64_t>(1, options.block_size);
  const std::string config_hash = ConfigHash(study.resolved_yaml);
  const std::string identity =
      "config=" + config_hash + " first=" + std::to_string(first) + " end=" + std::to_string(end) +
      " block=" + std::to_string(block) + " until_halfwidth=" + FormatDouble(options.until_halfwidth) +
      (options.until_halfwidth > 0.0 ? " max_samples=" + std::to_string(options.max_samples) : "") +
      (sharded ? " shard=" + std::to_string(options.shard_index) + "/" + std::to_string(options.shard_count) : "");

  // Rank 0 prepares the folder (fresh, forced or resumed) and tells the others where to start.
  McSummary summary(study);
  RecordsCheckpoint records;
  std::uint64_t start = first, dropped_bytes = 0;
  std::uint64_t status[2] = {kExitSuccess, 0};
  bool resumed = false;
  if (root) {
    const auto prepare = [&]() -> int {
      const std::string& dir = options.out_dir;
      const std::string chunks = dir + "/" + kChunksFileName;
      std::error_code ec;
      if (options.resume && std::filesystem::exists(chunks, ec)) {
        bool ok = false;
        const std::string before = ReadText(dir + "/study.resolved.yaml", &ok);
        if (!ok) {
          error = dir + "/study.resolved.yaml: missing, so the run there cannot be checked; use --force to start over";
          return kExitBadInput;
        }
        const std::string difference = DescribeStudyDifference(before, study.resolved_yaml);
        if (!difference.empty()) {
          error = "--resume refused: the study differs from the one the run in " + dir + " was started with: " +
                  difference + ". Resume with the same study and options, or use --force to start over";
          return kExitBadInput;
        }
        bool incompatible = false;
        const ChunkVisitor visit = [&](std::uint64_t chunk_first, std::uint64_t chunk_samples, std::string_view rows) {
          std::vector<RunResult> parsed;
          std::uint64_t n = 0;
          std::string parse_error;
          if (!ParseRecordRows(layout, rows, chunk_first, &parsed, &n, &parse_error) || n != chunk_samples) return false;
          summary.Add(chunk_first, parsed);
          return true;
        };
        if (!records.Resume(dir, RecordsCsvPreamble(columns), identity, first, visit, &start, &dropped_bytes,
                            &incompatible, &error)) {
          if (incompatible) error = "--resume refused: " + error;
          return incompatible ? kExitBadInput : kExitRuntimeFailure;
        }
        resumed = true;
        return kExitSuccess;
      }
      // A resume of a run killed before its first chunk simply starts it again.
      const bool restartable = options.resume && DirectoryHasEntries(dir) && OnlyOwnFiles(dir);
      if (DirectoryHasEntries(dir) && !options.force && !restartable) {
        error = dir + (options.resume ? " is not empty but holds no records.chunks, so there is nothing to resume"
                                      : " is not empty") +
                ": pass --resume to continue the run there, --force to replace its results, or choose another --out";
        return kExitBadInput;
      }
      if (!EnsureDirectory(dir, &error)) return kExitRuntimeFailure;
      for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
        const std::string name = entry.path().filename().string();
        for (const char* file : kOwnFiles) {
          if (name == file || name.starts_with(std::string(file) + ".tmp.")) std::filesystem::remove(entry.path(), ec);
        }
      }
      if (!WriteFileAtomically(dir + "/study.resolved.yaml", study.resolved_yaml, &error) ||
          !records.Create(dir, RecordsCsvPreamble(columns), identity, first, &error)) {
        return kExitRuntimeFailure;
      }
      return kExitSuccess;
    };
    status[0] = static_cast<std::uint64_t>(prepare());
    status[1] = start;
  }
  ranks.Broadcast(status, 2);
  if (status[0] != kExitSuccess) return fail(static_cast<int>(status[0]), error);
  start = status[1];
  result.resumed_from = start;

  Progress progress("perch mc " + study.name, end, options.quiet || !root);
  BlockWriter writer(study, &records, &summary, &progress, options.until_halfwidth, start);
  BatchReport report;
  const bool already_narrow = root && writer.Narrow();
  BatchOptions batch;
  batch.threads = options.threads;
  batch.block_size = block;
  if (already_narrow) {
    report.stopped_by_sink = true;
  } else if (ranks.size() == 1) {
    batch.first_sample = start;
    batch.sample_count = end - start;
    batch.stop = options.stop;
    LocalSink sink(layout, &writer);
    report = RunBatch(study, draw, batch, &sink);
  } else {
    // Ctrl-C under mpirun is mpirun's to handle (it ends every rank); --resume continues such a run.
    const BlockPlan plan{start, end, block, ranks.size()};
    batch.first_sample = 0;
    batch.sample_count = plan.LocalCount(ranks.rank());
    const auto local_draw = [&](std::uint64_t local) { return draw(plan.GlobalFirst(ranks.rank(), local)); };
    if (root) {
      MpiRootSink sink(layout, plan, &ranks, &writer);
      report = RunBatch(study, local_draw, batch, &sink);
      if (!report.sink_failed && sink.DrainUntil(plan.Blocks()) == SinkVerdict::kFailed) report.sink_failed = true;
    } else {
      MpiWorkerSink sink(layout, plan, &ranks);
      report = RunBatch(study, local_draw, batch, &sink);
      return result;  // rank 0 writes the files
    }
  }
  const std::uint64_t done = writer.next();
  progress.Finish(done);
  if (report.sink_failed || !records.Close(&error)) {
    const std::string message = report.sink_failed ? writer.error() : error;
    if (ranks.size() > 1) {
      std::cerr << "perch: " << message << "\n";
      ranks.Abort(kExitRuntimeFailure);  // the other ranks would wait for rank 0 forever
    }
    return fail(kExitRuntimeFailure, message);
  }

  McSummary::Provenance provenance;
  provenance.config_hash = config_hash;
  provenance.engine_version = options.engine_version;
  provenance.seed = study.monte_carlo.seed;
  provenance.sampler = cases_only ? "cases" : ToString(study.monte_carlo.sampler);
  provenance.samples_requested = samples;
  provenance.complete = !report.interrupted;
  const bool stopped_by_halfwidth = report.stopped_by_sink;
  nlohmann::json json = summary.ToJson(provenance);
  if (options.until_halfwidth > 0.0) {
    json["until_halfwidth"] = {
        {"target", options.until_halfwidth}, {"reached", stopped_by_halfwidth}, {"samples_used", done}};
  }
  const std::uint64_t ran = done - start;
  nlohmann::json info = {{"wall_seconds", report.wall_seconds},
                         {"threads", report.threads},
                         {"ranks", ranks.size()},
                         {"hardware_threads", std::thread::hardware_concurrency()},
                         {"samples", done - first},
                         {"samples_run_now", ran},
                         {"resumed_from_sample", resumed ? nlohmann::json(start) : nlohmann::json(nullptr)},
                         {"torn_bytes_dropped", dropped_bytes},
                         {"runs_per_second",
                          report.wall_seconds > 0 ? ran * study.controllers.size() / report.wall_seconds : 0.0},
                         {"interrupted", report.interrupted}};
  std::string file_name = "summary.json";
  std::string content = json.dump(2) + "\n";
  if (sharded) {
    // A shard's statistics are only a part: shard.json says what the shard is, perch merge does the rest.
    nlohmann::json controllers = nlohmann::json::array();
    for (const ControllerSpec& c : study.controllers) controllers.push_back({{"name", c.name}, {"type", c.type}});
    nlohmann::json column_names = nlohmann::json::array();
    for (PerturbationTarget t : columns) column_names.push_back(ToString(t));
    const nlohmann::json shard = {{"schema_version", 1},
                                  {"shard", options.shard_index},
                                  {"shards", options.shard_count},
                                  {"first_sample", first},
                                  {"end_sample", end},
                                  {"complete", done == end},
                                  {"study", study.name},
                                  {"controllers", controllers},
                                  {"columns", column_names},
                                  {"config_hash", config_hash},
                                  {"engine_version", options.engine_version},
                                  {"seed", study.monte_carlo.seed},
                                  {"sampler", provenance.sampler},
                                  {"samples_requested", samples}};
    file_name = "shard.json";
    content = shard.dump(2) + "\n";
  }
  if (!WriteFileAtomically(options.out_dir + "/" + file_name, content, &error) ||
      !WriteFileAtomically(options.out_dir + "/run_info.json", info.dump(2) + "\n", &error)) {
    return fail(kExitRuntimeFailure, error);
  }
  result.samples_done = done;
  result.interrupted = report.interrupted;
  result.summary_text = summary.ToText();
  if (resumed) {
    result.summary_text = "resumed at sample " + std::to_string(start) + " (" + std::to_string(start - first) +
                          " samples were already done" +
                          (dropped_bytes > 0 ? ", a torn chunk of " + std::to_string(dropped_bytes) + " bytes redone" : "") +
                          ")\n" + result.summary_text;
  }
  if (options.until_halfwidth > 0.0) {
    result.summary_text += "until-halfwidth " + std::to_string(options.until_halfwidth) + ": " +
                           (stopped_by_halfwidth ? "reached" : "NOT reached") + " after " + std::to_string(done) +
                           " samples\n";
  }
  result.exit_code = report.interrupted ? kExitInterrupted : kExitSuccess;
  return result;
}

}  // namespace perch
