// libFuzzer target on the study loader (YAML text -> validated Study): any input must either load
// or be refused with an error value. An escaping exception, a crash, a sanitizer report or a hang
// is a bug. Built with clang when PERCH_FUZZ=ON; run by .ci/fuzz.sh for a bounded time.
#include <cstddef>
#include <cstdint>
#include <string>

#include "engine/study/study_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  perch::Study study;
  (void)perch::LoadStudyFromText(text, "fuzz.yaml", &study);
  return 0;
}
