// The checks `perch report` makes on the summary.json and sweep.json it reads back before it renders
// a page or runs figures.py: a person may have edited them, so every value the page and the figures
// read is checked for type, range and counts that add up (an empty variants list crashed the page; a
// success rate of 1e308 printed 300 digits). A mismatch is bad input naming the file and the field.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "engine/core/status.h"

namespace perch {

// `file` names the file in messages ("RUN/summary.json").
Status CheckSummaryJson(const nlohmann::json& summary, const std::string& file);
Status CheckSweepJson(const nlohmann::json& sweep, const std::string& file);

}  // namespace perch
