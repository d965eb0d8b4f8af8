// A study's resolved form as JSON text (Python's Study.to_dict): every value the study used, the
// same tree as study.resolved.yaml, with numbers, booleans and null typed as YAML's core schema
// reads them and everything else text. perch.Study.from_dict reads such a tree back (JSON is YAML).
#pragma once

#include <string>

#include "engine/study/study.h"

namespace perch {

std::string ResolvedStudyJson(const Study& study);

}  // namespace perch
