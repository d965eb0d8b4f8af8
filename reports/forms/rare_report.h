// rare.json, the JSON form of a rare-event estimate: the estimate, its zero-failure bound, and the
// proposal itself (design-point shifts, nominal share, seed and sample count), so that every
// importance draw can be rebuilt by its index. The folder it is written into and read back from is
// reports/files/rare_folder.h.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "engine/rare_event.h"
#include "engine/study/study.h"

namespace perch {

inline constexpr int kRareSchemaVersion = 1;
inline constexpr const char* kRareFileName = "rare.json";

nlohmann::json RareJson(const Study& study, const RareOptions& options, const RareResult& result);

}  // namespace perch
