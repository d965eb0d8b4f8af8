// GoogleTest's view of a perch Status (engine/core/status.h): EXPECT_TRUE(IsOk(status)) prints the
// message when it fails, EXPECT_TRUE(IsBadInput(status, &message)) checks whose fault a refusal is
// and keeps its message for the test's own checks.
#pragma once

#include <string>

#include <gtest/gtest.h>

#include "engine/core/status.h"

namespace perch {

inline ::testing::AssertionResult IsOk(const Status& status) {
  if (status.ok()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << status.message;
}

inline ::testing::AssertionResult IsBadInput(const Status& status, std::string* message = nullptr) {
  if (message != nullptr) *message = status.message;
  if (status.code == StatusCode::kBadInput) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "expected kBadInput, got code " << static_cast<int>(status.code) << ": "
                                       << status.message;
}

}  // namespace perch
