#include "reports/records_csv.h"

#include <cerrno>
#include <cstring>

#include "engine/format.h"

namespace perch {

std::string RecordsCsvHeader(const std::vector<PerturbationTarget>& columns) {
  std::string header = "sample,controller";
  for (PerturbationTarget t : columns) header += ",d_" + ToString(t);
  header += ",outcome,success,time_s,x_m,z_m,pitch_rad,u_mps,w_mps,q_radps";
  for (std::size_t c = 0; c < kCriterionCount; ++c) {
    std::string unit = UnitOf(Criterion(c));
    for (char& ch : unit) ch = ch == '/' ? 'p' : ch;
    header += ",margin_" + ToString(Criterion(c)) + "_" + unit;
  }
  header += ",steps,rhs_evaluations,message";
  return header;
}

RecordsCsvWriter::~RecordsCsvWriter() {
  if (file_ != nullptr) std::fclose(file_);
}

bool RecordsCsvWriter::Open(const std::string& path, const Study& study, std::vector<PerturbationTarget> columns,
                            std::string* error) {
  path_ = path;
  columns_ = std::move(columns);
  for (const ControllerSpec& c : study.controllers) controller_names_.push_back(c.name);
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) {
    *error = path + ": cannot write: " + std::strerror(errno);
    return false;
  }
  buffer_ = "# perch records, schema " + std::to_string(kRecordsSchemaVersion) +
            "; one row per sample and controller; d_* are the perturbations (additive, units in the name); "
            "margins are positive inside the success envelope, empty without contact\n" +
            RecordsCsvHeader(columns_) + "\n";
  if (std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size() || std::fflush(file_) != 0) {
    *error = path + ": write failed: " + std::strerror(errno);
    return false;
  }
  return true;
}

bool RecordsCsvWriter::Append(std::uint64_t first_index, std::span<const Perturbation> perturbations,
                              std::span<const RunResult> results, std::string* error) {
  buffer_.clear();
  const std::size_t variants = controller_names_.size();
  for (std::size_t j = 0; j < perturbations.size(); ++j) {
    for (std::size_t k = 0; k < variants; ++k) {
      const RunResult& r = results[j * variants + k];
      buffer_ += std::to_string(first_index + j);
      buffer_ += ',';
      buffer_ += controller_names_[k];
      for (PerturbationTarget t : columns_) {
        buffer_ += ',';
        buffer_ += FormatDouble(perturbations[j][static_cast<std::size_t>(t)]);
      }
      buffer_ += ',';
      buffer_ += ToString(r.outcome.kind);
      buffer_ += r.verdict.success ? ",1" : ",0";
      buffer_ += ',';
      buffer_ += FormatDouble(r.outcome.time_s);
      for (std::size_t i : {kX, kZ, kPitch, kU, kW, kQ}) {
        buffer_ += ',';
        buffer_ += FormatDouble(r.outcome.state[i]);
      }
      for (double m : r.verdict.margins) {
        buffer_ += ',';
        if (r.verdict.contact) buffer_ += FormatDouble(m);
      }
      buffer_ += ',';
      buffer_ += std::to_string(r.outcome.steps);
      buffer_ += ',';
      buffer_ += std::to_string(r.outcome.rhs_evaluations);
      buffer_ += ',';
      for (char ch : r.outcome.message) buffer_ += (ch == ',' || ch == '\n' || ch == '"') ? ';' : ch;
      buffer_ += '\n';
    }
  }
  if (std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size() || std::fflush(file_) != 0) {
    *error = path_ + ": write failed: " + std::strerror(errno);
    return false;
  }
  return true;
}

bool RecordsCsvWriter::Close(std::string* error) {
  if (file_ == nullptr) return true;
  const bool ok = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!ok) *error = path_ + ": close failed: " + std::strerror(errno);
  return ok;
}

}  // namespace perch
