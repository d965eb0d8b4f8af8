#include "reports/gate/baseline.h"

#include <algorithm>
#include <bit>
#include <fstream>
#include <functional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "engine/core/config_reader.h"
#include "engine/core/format.h"
#include "engine/core/hash.h"
#include "engine/mc_summary.h"
#include "engine/monte_carlo.h"
#include "engine/core/text_file.h"
#include "reports/files/json_fields.h"

namespace perch {
namespace {

// Top-level keys of a resolved study that do not generate or judge the samples.
// flight_computer is how the controllers run: each controller entry's resolved form (its options hash) carries its own.
// tune, sweep and ablation are read by other commands only (perch tune's tuned.yaml keeps its tune:
// section); a study without them resolves without them, so leaving them out keeps every baseline's hash.
const std::vector<std::string> kNotInSampleSet = {"name", "controllers", "flight_computer", "gate",
                                                  "tune", "sweep",  "ablation"};

// FNV-1a over doubles, each as its 8 bytes in little-endian order whatever the machine's.
class DoubleHash {
 public:
  void AddDouble(double value) {
    const std::uint64_t bits = std::bit_cast<std::uint64_t>(value);
    char bytes[8];
    for (int byte = 0; byte < 8; ++byte) bytes[byte] = static_cast<char>((bits >> (8 * byte)) & 0xffu);
    hash_ = Fnv1a64(std::string_view(bytes, 8), hash_);
  }
  std::string Hex() const { return HashHex(hash_); }

 private:
  std::uint64_t hash_ = kFnv1aOffsetBasis;
};

std::string Checksum(nlohmann::json document) {
  document.erase("checksum");
  return "fnv1a64:" + ConfigHash(document.dump());
}

using Fields = JsonFields;  // typed access with messages that name the field (reports/files/json_fields.h)

bool IsSolverFailure(const std::string& outcome) {
  return outcome == ToString(OutcomeKind::kTooManySteps) || outcome == ToString(OutcomeKind::kNonFinite) ||
         outcome == ToString(OutcomeKind::kSolverFailure);
}

VariantRecord ParseVariant(const Fields& f, const nlohmann::json& v, const std::string& path, std::int64_t samples) {
  VariantRecord r;
  r.name = f.String(v, "name", path);
  r.type = f.String(v, "type", path);
  r.options_hash = f.String(v, "options_hash", path);
  if (v.contains("plugin_hash")) {
    r.plugin_hash = f.String(v, "plugin_hash", path);
    r.plugin = f.String(v, "plugin", path);
  }
  r.samples = f.Count(v, "samples", path);
  r.successes = f.Count(v, "successes", path);
  r.contacts = f.Count(v, "contacts", path);
  r.solver_failures = f.Count(v, "solver_failures", path);
  if (r.samples != samples) {
    f.Fail(path + "samples = " + std::to_string(r.samples) + " but sample_set.samples = " + std::to_string(samples));
  }
  const nlohmann::json& outcomes = f.Get(v, "outcomes", path);
  if (!outcomes.is_object()) f.Fail("field " + path + "outcomes is not an object");
  std::int64_t runs = 0, solver_failures = 0;
  for (const auto& [name, count] : outcomes.items()) {
    OutcomeKind kind;
    if (!FromString(name, &kind)) f.Fail("field " + path + "outcomes." + name + ": unknown outcome");
    r.outcomes[name] = f.Count(outcomes, name, path + "outcomes.");
    runs += r.outcomes[name];
    if (IsSolverFailure(name)) solver_failures += r.outcomes[name];
  }
  const std::int64_t contacts = r.outcomes.count("contact") ? r.outcomes["contact"] : 0;
  if (runs != r.samples || contacts != r.contacts || solver_failures != r.solver_failures ||
      r.successes > r.contacts) {
    f.Fail(path + "outcomes, contacts, solver_failures and successes disagree with each other and with samples");
  }
  const nlohmann::json& envelope = f.Get(v, "envelope", path);
  if (!envelope.is_object()) f.Fail("field " + path + "envelope is not an object");
  for (const auto& [quantity, quantiles] : envelope.items()) {
    if (!quantiles.is_object()) f.Fail("field " + path + "envelope." + quantity + " is not an object");
    for (const auto& [key, value] : quantiles.items()) {
      r.envelope[quantity][key] = f.NumberValue(value, path + "envelope." + quantity + "." + key);
    }
  }
  if (v.contains("success_bits")) {
    const nlohmann::json& bits = v.at("success_bits");
    std::vector<std::string> lines;
    if (!bits.is_array()) f.Fail("field " + path + "success_bits is not a list of hex lines");
    for (const nlohmann::json& line : bits) lines.push_back(f.StringValue(line, path + "success_bits[]"));
    if (!UnpackOutcomes(lines, r.samples, &r.success)) {
      f.Fail("field " + path + "success_bits does not hold " + std::to_string(r.samples) +
             " per-sample outcomes in hex (4 samples per digit, zero padding)");
    }
    std::int64_t ones = 0;
    for (std::uint8_t s : r.success) ones += s;
    if (ones != r.successes) {
      f.Fail("field " + path + "success_bits holds " + std::to_string(ones) + " successes but successes = " +
             std::to_string(r.successes));
    }
  }
  return r;
}

}  // namespace

const VariantRecord* GateRecord::Find(const std::string& name) const {
  for (const VariantRecord& v : variants) {
    if (v.name == name) return &v;
  }
  return nullptr;
}

Status IdentifySampleSet(const Study& study, SampleSetIdentity* identity) {
  const bool cases_only = !study.has_monte_carlo_perturbations();
  SampleSetIdentity id;
  id.samples = cases_only ? static_cast<std::int64_t>(study.cases.size()) : study.monte_carlo.samples;
  id.seed = study.monte_carlo.seed;
  id.sampler = cases_only ? "cases" : ToString(study.monte_carlo.sampler);
  std::function<Perturbation(std::uint64_t)> draw;
  std::vector<PerturbationTarget> columns;
  if (Status s = MakeSampleSource(study, static_cast<std::uint64_t>(id.samples), &draw, &columns); !s.ok()) return s;
  DoubleHash samples_hash;
  for (std::int64_t i = 0; i < id.samples; ++i) {
    for (double value : draw(static_cast<std::uint64_t>(i))) samples_hash.AddDouble(value);
  }
  id.samples_hash = samples_hash.Hex();

  for (const YamlSection& section : EmitTopLevelSections(study.resolved_yaml)) {
    const auto end = kNotInSampleSet.end();
    if (std::find(kNotInSampleSet.begin(), end, section.key) == end) {
      id.section_hashes[section.key] = ConfigHash(section.emitted);
    }
  }
  id.study_hash = ConfigHash(EmitWithoutKeys(study.resolved_yaml, kNotInSampleSet));
  *identity = id;
  return Status::Ok();
}

std::string VariantOptionsHash(const Study& study, std::size_t k) {
  return ConfigHash(EmitSequenceEntry(study.resolved_yaml, "controllers", k));
}

std::vector<std::string> PackOutcomes(const std::vector<std::uint8_t>& outcomes) {
  constexpr std::size_t kDigitsPerLine = 64;
  std::vector<std::string> lines;
  std::string line;
  for (std::size_t i = 0; i < outcomes.size(); i += 4) {
    unsigned digit = 0;
    for (std::size_t j = 0; j < 4; ++j) {
      if (i + j < outcomes.size() && outcomes[i + j]) digit |= 8u >> j;
    }
    line += "0123456789abcdef"[digit];
    if (line.size() == kDigitsPerLine) lines.push_back(std::move(line)), line.clear();
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

bool UnpackOutcomes(const std::vector<std::string>& lines, std::int64_t count, std::vector<std::uint8_t>* outcomes) {
  std::vector<std::uint8_t> out;
  out.reserve(static_cast<std::size_t>(count));
  std::string digits;
  for (const std::string& line : lines) digits += line;
  if (static_cast<std::int64_t>(digits.size()) != (count + 3) / 4) return false;
  for (std::size_t d = 0; d < digits.size(); ++d) {
    const char c = digits[d];
    unsigned value = 0;
    if (c >= '0' && c <= '9') value = static_cast<unsigned>(c - '0');
    else if (c >= 'a' && c <= 'f') value = static_cast<unsigned>(c - 'a' + 10);
    else return false;
    for (std::size_t j = 0; j < 4; ++j) {
      const bool bit = (value & (8u >> j)) != 0;
      if (static_cast<std::int64_t>(4 * d + j) < count) out.push_back(bit ? 1 : 0);
      else if (bit) return false;  // padding must be zero
    }
  }
  *outcomes = std::move(out);
  return true;
}

std::string BaselineToJson(const GateRecord& record, bool per_sample_outcomes) {
  nlohmann::json doc;
  doc["comment"] = "perch gate baseline, written by `perch gate STUDY --update-baseline FILE`. Regenerate it rather "
                   "than editing it: the checksum covers every value.";
  doc["format"] = kBaselineFormatName;
  doc["format_version"] = kBaselineFormatVersion;
  doc["study"] = record.study;
  doc["engine_version"] = record.engine_version;
  const SampleSetIdentity& id = record.identity;
  doc["sample_set"] = {{"study_hash", id.study_hash}, {"sections", id.section_hashes},
                       {"samples_hash", id.samples_hash}, {"seed", id.seed},
                       {"samples", id.samples},         {"sampler", id.sampler}};
  nlohmann::json variants = nlohmann::json::array();
  for (const VariantRecord& v : record.variants) {
    nlohmann::json j = {{"name", v.name},
                        {"type", v.type},
                        {"options_hash", v.options_hash},
                        {"samples", v.samples},
                        {"successes", v.successes},
                        {"contacts", v.contacts},
                        {"solver_failures", v.solver_failures},
                        {"outcomes", v.outcomes},
                        {"envelope", nlohmann::json::object()}};
    for (const auto& [quantity, quantiles] : v.envelope) j["envelope"][quantity] = quantiles;
    if (!v.plugin_hash.empty()) {  // only for a plugin's law: a baseline of shipped laws is as before
      j["plugin_hash"] = v.plugin_hash;
      j["plugin"] = v.plugin;
    }
    if (per_sample_outcomes && v.has_per_sample_outcomes()) j["success_bits"] = PackOutcomes(v.success);
    variants.push_back(j);
  }
  doc["variants"] = variants;
  doc["checksum"] = Checksum(doc);
  return doc.dump(2) + "\n";
}

Status ParseBaseline(const std::string& text, const std::string& file, GateRecord* record) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range for 1e999 (number overflow)
    return Status::BadInput(file + ": not a valid baseline: not JSON (" + e.what() + ")");
  }
  const Fields f(file);
  try {
    if (!doc.is_object()) f.Fail("not a valid baseline: expected a JSON object");
    if (!doc.contains("format") || doc["format"] != kBaselineFormatName) {
      f.Fail(std::string("not a perch gate baseline (field format is not \"") + kBaselineFormatName + "\")");
    }
    const nlohmann::json& version = f.Get(doc, "format_version", "");
    if (!version.is_number_integer() || version != kBaselineFormatVersion) {
      f.Fail("format_version = " + version.dump() + ". This perch reads version " +
             std::to_string(kBaselineFormatVersion) + "; regenerate the baseline with --update-baseline");
    }
    const std::string stored = f.String(doc, "checksum", "");
    const std::string computed = Checksum(doc);
    if (stored != computed) {
      // Neither checksum is printed: the message would hand anyone the value that makes an edit pass.
      // It is a corruption check all the same, not a seal (docs/gate.md): anyone can recompute it.
      f.Fail("checksum mismatch: the file is corrupted or was edited by hand. Regenerate it with `perch gate STUDY "
             "--update-baseline FILE` (docs/gate.md)");
    }
    GateRecord r;
    r.study = f.String(doc, "study", "");
    r.engine_version = f.String(doc, "engine_version", "");
    const nlohmann::json& set = f.Get(doc, "sample_set", "");
    r.identity.study_hash = f.String(set, "study_hash", "sample_set.");
    r.identity.samples_hash = f.String(set, "samples_hash", "sample_set.");
    r.identity.sampler = f.String(set, "sampler", "sample_set.");
    r.identity.samples = f.Count(set, "samples", "sample_set.");
    r.identity.seed = f.Unsigned(set, "seed", "sample_set.");
    const nlohmann::json& sections = f.Get(set, "sections", "sample_set.");
    if (!sections.is_object()) f.Fail("field sample_set.sections is not an object");
    for (const auto& [key, value] : sections.items()) {
      r.identity.section_hashes[key] = f.String(sections, key, "sample_set.sections.");
    }
    const nlohmann::json& variants = f.Get(doc, "variants", "");
    if (!variants.is_array() || variants.empty()) f.Fail("field variants is not a non-empty list");
    for (std::size_t k = 0; k < variants.size(); ++k) {
      VariantRecord v = ParseVariant(f, variants[k], "variants[" + std::to_string(k) + "].", r.identity.samples);
      if (r.Find(v.name) != nullptr) f.Fail("variant " + v.name + " appears twice");
      r.variants.push_back(std::move(v));
    }
    *record = std::move(r);
    return Status::Ok();
  } catch (const JsonFieldError& e) {
    return Status::BadInput(e.what());
  } catch (const nlohmann::json::exception& e) {  // a value the readers above do not check (JSON_DIAGNOSTICS names it)
    return Status::BadInput(file + ": not a valid baseline: " + e.what());
  } catch (const std::exception& e) {
    return Status::BadInput(e.what());
  }
}

Status ReadBaselineFile(const std::string& path, GateRecord* record) {
  std::string text;
  const FileRead read = ReadFile(path, kDataFileLimitBytes, &text);
  if (read == FileRead::kCannotOpen) {
    return Status::BadInput(path + ": cannot open the baseline for reading (create one with `perch gate STUDY "
                            "--update-baseline " + path + "`)");
  }
  if (read != FileRead::kOk) return Status::BadInput(FileReadMessage(read, path, kDataFileLimitBytes));
  return ParseBaseline(text, path, record);
}

Status CheckSameSampleSet(const GateRecord& baseline, const SampleSetIdentity& current,
                          const std::string& baseline_file, const std::string& study_file) {
  const SampleSetIdentity& b = baseline.identity;
  std::vector<std::string> differences;
  if (b.seed != current.seed) {
    differences.push_back("seed " + std::to_string(b.seed) + " in the baseline, " + std::to_string(current.seed) +
                          " in the study");
  }
  if (b.samples != current.samples) {
    differences.push_back("N = " + std::to_string(b.samples) + " samples in the baseline, " +
                          std::to_string(current.samples) + " in the study");
  }
  if (b.sampler != current.sampler) {
    differences.push_back("sampler " + b.sampler + " in the baseline, " + current.sampler + " in the study");
  }
  if (b.study_hash != current.study_hash) {
    std::string sections;
    for (const auto& [key, hash] : current.section_hashes) {
      const auto it = b.section_hashes.find(key);
      if (it == b.section_hashes.end() || it->second != hash) sections += (sections.empty() ? "" : ", ") + key;
    }
    for (const auto& [key, hash] : b.section_hashes) {
      if (!current.section_hashes.count(key)) sections += (sections.empty() ? "" : ", ") + key + " (only in the baseline)";
    }
    differences.push_back("study hash " + b.study_hash + " in the baseline, " + current.study_hash +
                          " in the study; sections that differ: " + (sections.empty() ? "none listed" : sections));
  } else if (b.samples_hash != current.samples_hash) {
    differences.push_back("the same study text draws other samples (samples hash " + b.samples_hash +
                          " in the baseline, " + current.samples_hash + " now; baseline engine " +
                          baseline.engine_version + ")");
  }
  if (differences.empty()) return Status::Ok();
  std::string message = baseline_file + ": the baseline was made for a different sample set than " + study_file + ": ";
  for (std::size_t i = 0; i < differences.size(); ++i) message += (i ? "; " : "") + differences[i];
  message += ". The gate compares controllers on the same samples (vehicle, plan, simulation, success envelope, "
             "perturbations, sampler, seed and N must match; controllers may differ). If the new sample set is "
             "intended, regenerate the baseline with `perch gate " + study_file + " --update-baseline " +
             baseline_file + "`";
  return Status::BadInput(message);
}

}  // namespace perch
