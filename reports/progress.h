// Progress of a long batch on stderr: a bar with rate and ETA when stderr is a terminal, a plain
// line every few seconds otherwise (logs, CI), nothing when quiet.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace perch {

class Progress {
 public:
  Progress(std::string label, std::uint64_t total, bool quiet);
  void Update(std::uint64_t done);
  void Finish(std::uint64_t done);

 private:
  std::string Line(std::uint64_t done) const;

  std::string label_;
  std::uint64_t total_;
  bool quiet_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_print_;
};

}  // namespace perch
