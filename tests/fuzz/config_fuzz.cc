// libFuzzer target on the study loader (YAML text -> validated Study): any input must either load
// or be refused with an error value. An escaping exception, a crash, a sanitizer report or a hang
// is a bug. Built with clang when PERCH_FUZZ=ON; run by .ci/fuzz.sh for a bounded time. Plugins are
// opened by tests/fuzz/fuzz_plugin_opener.h, never by the dynamic loader; plugins_fuzz starts from
// studies with `plugins:` (tests/configs/plugins/).
#include <cstddef>
#include <cstdint>
#include <string>

#include "engine/study/study_reader.h"
#include "tests/fuzz/fuzz_plugin_opener.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  perch::SetPluginOpenerForTesting(perch::fuzz::OpenWithoutDlopen);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  perch::Study study;
  (void)perch::LoadStudyFromText(text, "fuzz.yaml", &study);
  return 0;
}
