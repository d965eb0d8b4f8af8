// The `ablation:` section of a study: which controller variant `perch ablate` takes apart, and
// whether it runs every combination of the modelling choices or one choice at a time
// (sweeps/ablation.h builds and runs the variants).
#pragma once

#include <string>

namespace perch {

struct AblationSpec {
  std::string controller;  // the variant's name; empty: perch ablate needs --controller
  bool factorial = false;  // every combination of the factors' values; false: one factor at a time
};

}  // namespace perch
