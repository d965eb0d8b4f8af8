// The command-line values that replace a loaded study's own (perch mc/ablate --samples, --seed; the
// Python module's run_mc samples=, seed=), applied to the study in memory: never by reading its file
// again, which may have changed since it was loaded. A later `--set KEY=VALUE` extends StudyOverrides
// and ApplyOverrides, nothing else.
#pragma once

#include "engine/core/status.h"
#include "engine/study/study.h"
#include "engine/study/study_reader.h"

namespace perch {

// The study with `overrides` applied, as the loader applies them (LoadStudyFromFile's `overrides`):
// monte_carlo.samples and .seed replaced in the study and in its resolved form, and every check that
// depends on them made again. What the resolved form does not hold is kept: the source, and the
// content hashes of the files the study read (Study::input_files, a part of a run's resume identity).
// Bad input (the study unchanged) when a value is refused.
Status ApplyOverrides(const StudyOverrides& overrides, Study* study);

}  // namespace perch
