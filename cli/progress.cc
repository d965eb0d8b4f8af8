#include "cli/progress.h"

#include <cstdio>

#include <unistd.h>

namespace perch {

Progress::Progress(std::string label, std::uint64_t total, bool quiet)
    : label_(std::move(label)),
      total_(total),
      quiet_(quiet),
      terminal_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

Progress::Progress(bool quiet) : Progress("", 0, quiet) {}

void Progress::Start(const std::string& label, std::uint64_t total) {
  label_ = label;
  total_ = total;
  start_ = std::chrono::steady_clock::now();
  last_print_ = start_;
}

std::string Progress::Line(std::uint64_t done) const {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0 ? done / elapsed : 0.0;
  const double eta = rate > 0 && total_ > done ? (total_ - done) / rate : 0.0;
  const double fraction = total_ > 0 ? static_cast<double>(done) / total_ : 1.0;
  char text[384];
  const char* unit = unit_.c_str();
  const std::string detail = detail_.empty() ? "" : "  " + detail_;
  if (terminal_) {
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(fraction * kWidth);
    std::string bar(filled, '#');
    bar.resize(kWidth, '.');
    std::snprintf(text, sizeof(text), "\r%s [%s] %3.0f%% %llu/%llu  %.0f %s/s  ETA %.0f s%s ", label_.c_str(),
                  bar.c_str(), 100.0 * fraction, static_cast<unsigned long long>(done),
                  static_cast<unsigned long long>(total_), rate, unit, eta, detail.c_str());
  } else {
    std::snprintf(text, sizeof(text), "%s: %llu/%llu %s (%.0f%%), %.0f %s/s, ETA %.0f s%s\n", label_.c_str(),
                  static_cast<unsigned long long>(done), static_cast<unsigned long long>(total_), unit,
                  100.0 * fraction, rate, unit, eta, detail.c_str());
  }
  return text;
}

void Progress::Update(std::uint64_t done) {
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_print_).count();
  if (since < (terminal_ ? 0.2 : 5.0)) return;
  last_print_ = now;
  std::fputs(Line(done).c_str(), stderr);
}

void Progress::Finish(std::uint64_t done) {
  if (quiet_) return;
  std::fputs(Line(done).c_str(), stderr);
  if (terminal_) std::fputs("\n", stderr);
}

}  // namespace perch
