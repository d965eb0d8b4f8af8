// Progress of a long batch on stderr: a bar with rate and ETA when stderr is a terminal, a plain
// line every few seconds otherwise (logs, CI), nothing when quiet.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include "engine/run_control.h"

namespace perch {

class Progress : public ProgressReporter {
 public:
  explicit Progress(bool quiet);
  Progress(std::string label, std::uint64_t total, bool quiet);
  void Start(const std::string& label, std::uint64_t total) override;
  void Update(std::uint64_t done) override;
  void Finish(std::uint64_t done) override;
  // Text shown after the counts until replaced (perch tune: the best value so far); empty: none.
  void SetDetail(const std::string& detail) override { detail_ = detail; }
  // What is counted ("samples" unless set).
  void SetUnit(const std::string& unit) override { unit_ = unit; }

 private:
  std::string Line(std::uint64_t done) const;

  std::string label_;
  std::string detail_;
  std::string unit_ = "samples";
  std::uint64_t total_;
  bool quiet_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_print_;
};

}  // namespace perch
