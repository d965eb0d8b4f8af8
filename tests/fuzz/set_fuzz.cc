// libFuzzer target on --set (engine/study/set_overrides.h): each line of the input is one
// KEY=VALUE argument applied to a small study with every kind of list (controllers, cases, sweep
// axes) and a distribution; any input must load or be refused with an error value. Run by
// .ci/fuzz.sh from the seeds in tests/configs/set/.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/study/study_reader.h"
#include "tests/fuzz/fuzz_plugin_opener.h"

namespace {

constexpr const char* kStudy = R"(name: set_fuzz
controllers:
  - {name: GTC, type: gtc}
  - {name: Mod, type: mod, position_gain_Npm: 7}
cases:
  - {name: nominal}
  - {name: fast, u0_mps: 0.2}
monte_carlo:
  samples: 16
  perturbations:
    u0_mps: !Uniform {min: -0.3, max: 0.3}
sweep:
  samples_per_point: 2
  axes:
    - {target: u0_mps, min: -0.2, max: 0.2, points: 3}
)";

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  perch::SetPluginOpenerForTesting(perch::fuzz::OpenWithoutDlopen);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  perch::StudyOverrides overrides;
  std::size_t from = 0;
  while (from <= text.size() && overrides.set.size() < 16) {
    const std::size_t end = text.find('\n', from);
    overrides.set.push_back(text.substr(from, end == std::string::npos ? std::string::npos : end - from));
    if (end == std::string::npos) break;
    from = end + 1;
  }
  perch::Study study;
  (void)perch::LoadStudyFromText(kStudy, "set_fuzz.yaml", &study, overrides);
  return 0;
}
