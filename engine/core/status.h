// What a library function reports when it cannot do its job: a code saying whose fault it is and
// a message naming the file, key or value. The command-line layer turns the code into an exit code
// (cli/exit_codes.h, one table) and prints the message; libraries print nothing. Every library
// function that can fail returns a Status (or fills one): never a bool beside a `std::string* error`,
// which loses whose fault it was.
#pragma once

#include <string>
#include <utility>

namespace perch {

enum class StatusCode {
  kOk,
  kBadInput,         // the user's input: a study, an option, a file read back, a folder's contents (exit 2)
  kFailure,          // a run-time failure: I/O, a full disk, another perch holding the lock (exit 3)
  kInternal,         // a defect of perch itself: an invariant broken (exit 3, and a bug to report)
  kStopped,          // the caller's stop flag was raised (SIGINT/SIGTERM): what was finished is written
  kTargetNotReached, // finished and written, but the stopping target was not met (exit 4)
};

struct Status {
  StatusCode code = StatusCode::kOk;
  std::string message;

  bool ok() const { return code == StatusCode::kOk; }
  static Status Ok() { return {}; }
  static Status BadInput(std::string message) { return {StatusCode::kBadInput, std::move(message)}; }
  static Status Failure(std::string message) { return {StatusCode::kFailure, std::move(message)}; }
  static Status Internal(std::string message) { return {StatusCode::kInternal, std::move(message)}; }
  static Status Stopped(std::string message = "stopped") { return {StatusCode::kStopped, std::move(message)}; }
  static Status TargetNotReached(std::string message) {
    return {StatusCode::kTargetNotReached, std::move(message)};
  }

  // The same code with "context: " in front of the message (the file or key the failure is about).
  Status Prefixed(const std::string& context) const { return {code, context + ": " + message}; }
};

}  // namespace perch
