#include "reports/mc_merge.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "engine/exit_codes.h"
#include "reports/mc_summary.h"
#include "reports/output_files.h"
#include "reports/records_checkpoint.h"
#include "reports/records_csv.h"

namespace perch {
namespace {

struct Shard {
  std::string dir;
  nlohmann::json info;
  std::string resolved_yaml;
  int index = 0;
};

bool ReadWhole(const std::string& path, std::string* text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream out;
  out << in.rdbuf();
  *text = out.str();
  return true;
}

}  // namespace

McResult MergeShards(const MergeOptions& options) {
  McResult result;
  const auto fail = [&](int code, const std::string& message) {
    std::cerr << "perch merge: " << message << "\n";
    result.exit_code = code;
    return result;
  };
  std::vector<Shard> shards;
  for (const std::string& dir : options.shard_dirs) {
    Shard s;
    s.dir = dir;
    std::string text;
    if (!ReadWhole(dir + "/shard.json", &text)) {
      return fail(kExitBadInput, dir + "/shard.json: missing or unreadable. Is " + dir +
                                     " a finished `perch mc --shard K/N` folder?");
    }
    s.info = nlohmann::json::parse(text, nullptr, false);
    if (s.info.is_discarded() || !s.info.is_object() || !s.info.contains("shard") || !s.info.contains("shards") ||
        !s.info.contains("config_hash") || !s.info.contains("first_sample") || !s.info.contains("end_sample") ||
        !s.info.contains("controllers") || !s.info.contains("columns")) {
      return fail(kExitBadInput, dir + "/shard.json: not a perch shard description");
    }
    if (!s.info.value("complete", false)) {
      return fail(kExitBadInput, dir + ": shard " + s.info["shard"].dump() +
                                     " is not complete; rerun it with --resume, then merge");
    }
    if (!ReadWhole(dir + "/study.resolved.yaml", &s.resolved_yaml)) {
      return fail(kExitBadInput, dir + "/study.resolved.yaml: missing or unreadable");
    }
    s.index = s.info["shard"].get<int>();
    shards.push_back(std::move(s));
  }
  if (shards.empty()) return fail(kExitBadInput, "no shard folders given");
  std::sort(shards.begin(), shards.end(), [](const Shard& a, const Shard& b) { return a.index < b.index; });
  const Shard& head = shards.front();
  const int count = head.info["shards"].get<int>();
  for (const Shard& s : shards) {
    for (const char* key : {"config_hash", "shards", "engine_version", "seed", "sampler", "samples_requested"}) {
      if (s.info[key] != head.info[key]) {
        return fail(kExitBadInput, s.dir + " and " + head.dir + " are shards of different runs: " + key + " = " +
                                       s.info[key].dump() + " vs " + head.info[key].dump());
      }
    }
    if (s.resolved_yaml != head.resolved_yaml) {
      return fail(kExitBadInput, s.dir + "/study.resolved.yaml differs from " + head.dir + "'s: " +
                                     DescribeStudyDifference(head.resolved_yaml, s.resolved_yaml));
    }
  }
  for (std::size_t i = 0; i < shards.size(); ++i) {
    if (i > 0 && shards[i].index == shards[i - 1].index) {
      return fail(kExitBadInput, "shard " + std::to_string(shards[i].index) + " is given twice (" +
                                     shards[i - 1].dir + ", " + shards[i].dir + ")");
    }
  }
  std::string missing;
  for (int k = 1, i = 0; k <= count; ++k) {
    if (i < static_cast<int>(shards.size()) && shards[i].index == k) ++i;
    else missing += (missing.empty() ? "" : ", ") + std::to_string(k);
  }
  if (!missing.empty() || static_cast<int>(shards.size()) != count) {
    return fail(kExitBadInput, "shard(s) " + (missing.empty() ? std::string("beyond ") + std::to_string(count) : missing) +
                                   " of " + std::to_string(count) + " missing");
  }

  // The summary needs the study's name and its variants only; shard.json carries them.
  Study study;
  study.name = head.info.value("study", std::string("study"));
  for (const auto& c : head.info["controllers"]) {
    ControllerSpec spec;
    spec.name = c.value("name", std::string());
    spec.type = c.value("type", std::string());
    study.controllers.push_back(spec);
  }
  std::vector<PerturbationTarget> columns;
  for (const auto& name : head.info["columns"]) {
    PerturbationTarget t;
    if (!name.is_string() || !FromString(name.get<std::string>(), &t)) {
      return fail(kExitBadInput, head.dir + "/shard.json: unknown column " + name.dump());
    }
    columns.push_back(t);
  }
  const RecordsLayout layout = MakeRecordsLayout(study, columns);
  const std::string preamble = RecordsCsvPreamble(columns);
  const std::uint64_t samples = head.info["samples_requested"].get<std::uint64_t>();

  std::string error;
  std::error_code ec;
  if (std::filesystem::is_directory(options.out_dir, ec) && !std::filesystem::is_empty(options.out_dir, ec) &&
      !options.force) {
    return fail(kExitBadInput, options.out_dir + " is not empty: pass --force to replace its results or choose "
                                                 "another --out");
  }
  if (!EnsureDirectory(options.out_dir, &error)) return fail(kExitRuntimeFailure, error);
  for (const char* name : {"records.csv", "records.chunks", "summary.json", "run_info.json", "study.resolved.yaml",
                           "shard.json"}) {
    std::filesystem::remove(options.out_dir + "/" + name, ec);
  }
  RecordsCheckpoint records;
  const std::string identity = "config=" + head.info["config_hash"].get<std::string>() + " first=0 end=" +
                               std::to_string(samples) + " merged=" + std::to_string(count);
  if (!records.Create(options.out_dir, preamble, identity, 0, &error)) return fail(kExitRuntimeFailure, error);
  McSummary summary(study);
  std::uint64_t next = 0;
  bool write_failed = false;
  for (const Shard& s : shards) {
    const std::uint64_t first = s.info["first_sample"].get<std::uint64_t>();
    const std::uint64_t end = s.info["end_sample"].get<std::uint64_t>();
    if (first != next) {
      return fail(kExitBadInput, s.dir + ": shard " + std::to_string(s.index) + " starts at sample " +
                                     std::to_string(first) + ", expected " + std::to_string(next));
    }
    std::string shard_identity, parse_error;
    std::uint64_t shard_end = 0;
    const ChunkVisitor visit = [&](std::uint64_t chunk_first, std::uint64_t chunk_samples, std::string_view rows) {
      std::vector<RunResult> parsed;
      std::uint64_t n = 0;
      if (!ParseRecordRows(layout, rows, chunk_first, &parsed, &n, &parse_error) || n != chunk_samples) return false;
      summary.Add(chunk_first, parsed);
      if (!records.Append(chunk_first, chunk_samples, rows, &error)) {
        write_failed = true;
        return false;
      }
      return true;
    };
    if (!ReadCheckpointedRecords(s.dir, preamble, visit, &shard_identity, &shard_end, &error)) {
      if (write_failed) return fail(kExitRuntimeFailure, error);
      return fail(kExitBadInput, error + (parse_error.empty() ? "" : " (" + parse_error + ")"));
    }
    if (shard_end != end) {
      return fail(kExitBadInput, s.dir + ": records end at sample " + std::to_string(shard_end) + ", shard.json says " +
                                     std::to_string(end));
    }
    next = end;
  }
  if (next != samples) {
    return fail(kExitBadInput, "the shards cover samples [0, " + std::to_string(next) + ") of " + std::to_string(samples));
  }
  if (!records.Close(&error)) return fail(kExitRuntimeFailure, error);
  McSummary::Provenance provenance;
  provenance.config_hash = head.info["config_hash"].get<std::string>();
  provenance.engine_version = head.info.value("engine_version", std::string());
  provenance.seed = head.info["seed"].get<std::uint64_t>();
  provenance.sampler = head.info.value("sampler", std::string());
  provenance.samples_requested = samples;
  provenance.complete = true;
  nlohmann::json info = {{"merged_from", options.shard_dirs}, {"shards", count}, {"samples", samples}};
  if (!WriteFileAtomically(options.out_dir + "/study.resolved.yaml", head.resolved_yaml, &error) ||
      !WriteFileAtomically(options.out_dir + "/summary.json", summary.ToJson(provenance).dump(2) + "\n", &error) ||
      !WriteFileAtomically(options.out_dir + "/run_info.json", info.dump(2) + "\n", &error)) {
    return fail(kExitRuntimeFailure, error);
  }
  result.samples_done = samples;
  result.summary_text = summary.ToText();
  return result;
}

}  // namespace perch
