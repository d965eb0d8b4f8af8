// The study format as a JSON Schema (draft 2020-12) and as its reference page (docs/study-format.md),
// both generated from the loader's own description of it (engine/study/study_format.h, StudyFormat()), so
// neither can drift from what the loader accepts. YAML tags have no JSON form: a tagged distribution
// `!Uniform {min: -0.3, max: 0.3}` is the one-key object {"!Uniform": {"min": -0.3, "max": 0.3}} here.
#pragma once

#include <string>

namespace perch {

// The schema's JSON text (two-space indent, ending in a newline): what `perch schema` prints and
// docs/study.schema.json holds.
std::string StudySchemaJson();

// The Markdown of docs/study-format.md, generated from the same schema (`perch schema --markdown`).
std::string StudyFormatMarkdown();

// How to regenerate both checked-in files, for the staleness test's message and the page itself.
inline constexpr char kRegenerateStudyFormatDocs[] =
    "build/perch schema > docs/study.schema.json && build/perch schema --markdown > docs/study-format.md";

}  // namespace perch
