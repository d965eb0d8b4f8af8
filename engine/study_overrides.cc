#include "engine/study_overrides.h"

#include <string>
#include <utility>
#include <vector>

namespace perch {

Status ApplyOverrides(const StudyOverrides& overrides, Study* study) {
  if (overrides.samples < 0 && !overrides.seed) return Status::Ok();
  // The resolved form holds every value the study used (a cases_file's cases inline), so loading it
  // with the overrides is the loader's own path: the same checks, the same resolved text.
  Study applied;
  if (Status loaded = LoadStudyFromText(study->resolved_yaml, study->source, &applied, overrides); !loaded.ok()) {
    return loaded.Prefixed("invalid study");
  }
  applied.input_files = std::move(study->input_files);
  *study = std::move(applied);
  return Status::Ok();
}

}  // namespace perch
