#include "reports/files/folder_identity.h"

#include <algorithm>
#include <filesystem>
#include <map>

#include <nlohmann/json.hpp>

#include "engine/core/config_reader.h"
#include "engine/core/hash.h"
#include "engine/core/text_file.h"
#include "reports/files/json_fields.h"

namespace perch {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kFieldsNamed = 3;  // fields a refusal names before "and N more"

nlohmann::ordered_json StudyFields(const std::string& resolved_yaml) {
  nlohmann::ordered_json fields = nlohmann::ordered_json::object();
  std::vector<YamlLeaf> leaves;
  FlattenYamlLeaves(resolved_yaml, &leaves);  // perch's own emitted form: it parses
  for (const YamlLeaf& leaf : leaves) fields[leaf.path] = ConfigHash(leaf.value);
  return fields;
}

// "monte_carlo.seed (now 8), controllers[0].gains.k_x (now 3.5) and 2 more"; empty when every
// recorded field hash matches and no field was added or removed.
std::string ChangedFields(const std::map<std::string, std::string>& recorded, const std::string& now_yaml) {
  std::vector<YamlLeaf> now;
  if (!FlattenYamlLeaves(now_yaml, &now)) return "it is no longer readable YAML";
  std::vector<std::string> changed;
  std::map<std::string, bool> seen;
  for (const YamlLeaf& leaf : now) {
    seen[leaf.path] = true;
    const auto then = recorded.find(leaf.path);
    if (then == recorded.end()) {
      changed.push_back(leaf.path + " (added: " + leaf.value + ")");
    } else if (then->second != ConfigHash(leaf.value)) {
      changed.push_back(leaf.path + " (now " + leaf.value + ")");
    }
  }
  for (const auto& [path, hash] : recorded) {
    if (!seen.count(path)) changed.push_back(path + " (removed)");
  }
  if (changed.empty()) return "";
  std::string text;
  for (std::size_t i = 0; i < changed.size() && i < kFieldsNamed; ++i) text += (i == 0 ? "" : ", ") + changed[i];
  if (changed.size() > kFieldsNamed) text += " and " + std::to_string(changed.size() - kFieldsNamed) + " more";
  return text;
}

Status RefuseSymlink(const std::string& path) {
  std::error_code ec;
  if (!fs::is_symlink(path, ec)) return Status::Ok();
  return Status::BadInput(path + " is a symlink, and perch writes none into a run folder: the file it wrote was "
                                 "replaced, so the folder cannot be read back as the run it holds. Put the file "
                                 "perch wrote back, or rerun the study");
}

struct RecordedIdentity {
  std::map<std::string, std::string> files;   // name -> hash
  std::map<std::string, std::string> fields;  // key path -> hash
  std::vector<InputFile> inputs;
};

Status ReadIdentity(const std::string& file, RecordedIdentity* identity) {
  std::string text;
  if (const FileRead read = ReadFile(file, kStudyFileLimitBytes, &text); read != FileRead::kOk) {
    return Status::BadInput(FileReadMessage(read, file, kStudyFileLimitBytes));
  }
  const nlohmann::json json = nlohmann::json::parse(text, nullptr, false);
  const JsonFields f(file);
  try {
    if (!json.is_object() || !json.contains("schema_version") || json["schema_version"] != kIdentitySchemaVersion) {
      f.Fail("not a perch identity.json of schema " + std::to_string(kIdentitySchemaVersion));
    }
    RecordedIdentity read;
    for (const auto& entry : f.Object(json, "files", "").items()) {
      const std::string name = entry.key();
      if (name.empty() || name.find('/') != std::string::npos || name == "." || name == "..") {
        f.Fail("field files: " + name + " is not a file name of the folder");
      }
      read.files[name] = f.StringValue(entry.value(), "files." + name);
    }
    if (!read.files.count(kResolvedStudyFileName)) f.Fail(std::string("field files: no ") + kResolvedStudyFileName);
    for (const auto& entry : f.Object(json, "study_fields", "").items()) {
      read.fields[entry.key()] = f.StringValue(entry.value(), "study_fields." + entry.key());
    }
    const nlohmann::json& inputs = f.Array(json, "inputs", "");
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      const std::string at = "inputs[" + std::to_string(i) + "].";
      InputFile input;
      input.key = f.String(inputs[i], "key", at);
      input.path = f.String(inputs[i], "path", at);
      input.hash = f.String(inputs[i], "hash", at);
      read.inputs.push_back(input);
    }
    *identity = std::move(read);
    return Status::Ok();
  } catch (const JsonFieldError& e) {
    return Status::BadInput(e.what());
  }
}

Status CheckDefiningFile(const std::string& dir, const std::string& name, const std::string& recorded_hash,
                         const RecordedIdentity& identity) {
  const std::string path = dir + "/" + name;
  if (Status s = RefuseSymlink(path); !s.ok()) return s;
  std::string content;
  if (const FileRead read = ReadFile(path, kDataFileLimitBytes, &content); read != FileRead::kOk) {
    return Status::BadInput(FileReadMessage(read, path, kDataFileLimitBytes) + ", though " + dir + "/" +
                            kIdentityFileName + " records it");
  }
  const std::string now = ConfigHash(content);
  if (now == recorded_hash) return Status::Ok();
  std::string what;
  if (name == kResolvedStudyFileName) {
    const std::string fields = ChangedFields(identity.fields, content);
    what = fields.empty() ? "it differs in formatting only" : "the fields that differ: " + fields;
  }
  return Status::BadInput(path + " has changed since perch wrote it (content hash " + recorded_hash + " in " +
                          kIdentityFileName + ", " + now + " now" + (what.empty() ? "" : "; " + what) +
                          "). Reading it back would rerun something other than the run whose results the folder "
                          "holds. Put the file back as perch wrote it, or run the edited study anew");
}

}  // namespace

std::string FolderIdentityJson(const Study& study, const std::vector<InputFile>& inputs,
                               std::span<const DefiningFile> defining) {
  nlohmann::ordered_json json;
  json["schema_version"] = kIdentitySchemaVersion;
  json["files"][kResolvedStudyFileName] = ConfigHash(study.resolved_yaml);
  for (const DefiningFile& file : defining) json["files"][file.name] = ConfigHash(file.content);
  json["study_fields"] = StudyFields(study.resolved_yaml);
  json["inputs"] = nlohmann::ordered_json::array();
  for (const InputFile& input : inputs) {
    json["inputs"].push_back({{"key", input.key}, {"path", input.path}, {"hash", input.hash}});
  }
  return json.dump(2) + "\n";
}

Status WriteFolderIdentity(OutputFolder& folder, const Study& study, const std::vector<InputFile>& inputs,
                           std::span<const DefiningFile> defining) {
  return folder.WriteFile(kIdentityFileName, FolderIdentityJson(study, inputs, defining));
}

Status WriteStudyAndIdentity(OutputFolder& folder, const Study& study, const std::vector<InputFile>& inputs) {
  if (Status s = folder.WriteFile(kResolvedStudyFileName, study.resolved_yaml); !s.ok()) return s;
  return WriteFolderIdentity(folder, study, inputs, {});
}

Status WriteStudyAndIdentity(OutputFolder& folder, const Study& study) {
  return WriteStudyAndIdentity(folder, study, study.input_files);
}

Status ReadIdentityInputs(const std::string& dir, std::vector<InputFile>* inputs) {
  inputs->clear();
  const std::string file = dir + "/" + kIdentityFileName;
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(file, ec))) return Status::Ok();
  if (Status s = RefuseSymlink(file); !s.ok()) return s;
  RecordedIdentity identity;
  if (Status s = ReadIdentity(file, &identity); !s.ok()) return s;
  *inputs = identity.inputs;
  return Status::Ok();
}

Status CheckInputsAsRecorded(const std::string& dir, const std::vector<InputFile>& loaded) {
  std::error_code ec;
  if (loaded.empty() || !fs::exists(fs::symlink_status(dir + "/" + kIdentityFileName, ec))) return Status::Ok();
  std::vector<InputFile> recorded;
  if (Status s = ReadIdentityInputs(dir, &recorded); !s.ok()) return s;
  for (const InputFile& now : loaded) {
    const auto then = std::find_if(recorded.begin(), recorded.end(),
                                   [&](const InputFile& r) { return r.key == now.key; });
    if (then != recorded.end() && then->hash == now.hash) continue;
    return Status::BadInput(
        now.key + " " + now.opened + " " +
        (then == recorded.end() ? "was not part of the run in " + dir + " (its identity.json does not record it)"
                                : "has changed since the run in " + dir + " (content hash " + then->hash +
                                      " then, " + now.hash + " now)") +
        ": its results would not be the run's. Restore the file the run used, or run the study again");
  }
  return Status::Ok();
}

std::string InputsDifference(const std::vector<InputFile>& ours, const std::string& our_dir,
                             const std::vector<InputFile>& theirs, const std::string& their_dir) {
  for (const InputFile& their : theirs) {
    const auto our = std::find_if(ours.begin(), ours.end(), [&](const InputFile& o) { return o.key == their.key; });
    const std::string our_hash = our != ours.end() ? our->hash : "none";
    if (our_hash == their.hash) continue;
    return their.key + " " + their.path + ": content hash " + our_hash + " (" + our_dir + ") vs " + their.hash +
           " (" + their_dir + ")";
  }
  return ours.size() == theirs.size() ? "" : "their identity.json record different input files";
}

Status CheckFolderIdentity(const std::string& dir, std::string* note) {
  note->clear();
  const std::string file = dir + "/" + kIdentityFileName;
  if (Status s = RefuseSymlink(dir + "/" + kResolvedStudyFileName); !s.ok()) return s;
  if (Status s = RefuseSymlink(file); !s.ok()) return s;
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(file, ec))) {
    *note = dir + " has no " + kIdentityFileName + " (written by a perch before run folders recorded one), so its " +
            kResolvedStudyFileName + " cannot be checked against the run it holds";
    return Status::Ok();
  }
  RecordedIdentity identity;
  if (Status s = ReadIdentity(file, &identity); !s.ok()) return s;
  for (const auto& [name, hash] : identity.files) {
    if (Status s = CheckDefiningFile(dir, name, hash, identity); !s.ok()) return s;
  }
  return Status::Ok();
}

}  // namespace perch
