// What a library function reports when it cannot do its job: a code saying whose fault it is and
// a message naming the file, key or value. The command-line layer turns the code into an exit code
// and prints the message; libraries print nothing.
#pragma once

#include <string>
#include <utility>

namespace perch {

enum class StatusCode {
  kOk,
  kBadInput,  // the user's input: a study, an option, a folder's contents
  kFailure,   // a run-time failure, e.g. I/O
};

struct Status {
  StatusCode code = StatusCode::kOk;
  std::string message;

  bool ok() const { return code == StatusCode::kOk; }
  static Status Ok() { return {}; }
  static Status BadInput(std::string message) { return {StatusCode::kBadInput, std::move(message)}; }
  static Status Failure(std::string message) { return {StatusCode::kFailure, std::move(message)}; }
};

}  // namespace perch
