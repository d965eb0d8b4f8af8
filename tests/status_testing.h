// GoogleTest's view of a Status (engine/core/status.h): EXPECT_TRUE(IsOk(f())) fails with the
// Status's message, and HasCode checks whose fault a refusal says it is.
#pragma once

#include <string>

#include <gtest/gtest.h>

#include "engine/core/status.h"

namespace perch {

inline ::testing::AssertionResult IsOk(const Status& status) {
  if (status.ok()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "not ok (code " << static_cast<int>(status.code) << "): " << status.message;
}

inline ::testing::AssertionResult HasCode(const Status& status, StatusCode code) {
  if (status.code == code) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "code " << static_cast<int>(status.code) << ", expected "
                                       << static_cast<int>(code) << ": " << status.message;
}

// Success when `status` is kBadInput (the user's input is refused); its message goes to *message for
// the test's own checks.
inline ::testing::AssertionResult IsBadInput(const Status& status, std::string* message = nullptr) {
  if (message != nullptr) *message = status.message;
  return HasCode(status, StatusCode::kBadInput);
}

}  // namespace perch
