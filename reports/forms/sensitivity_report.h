// The text and JSON forms of engine/sensitivity_analysis.h: what `perch sensitivity` prints per
// controller (the Jacobian table, the envelopes side by side, the worst-case directions) and its
// sensitivity.json.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/sensitivity_analysis.h"

namespace perch {

// {"u_mps": ..., "w_mps": ..., ...}: one value per contact quantity, under its name.
nlohmann::json ContactValuesJson(const ContactValues& values);

// The lines printed for one controller.
std::string SensitivityText(const SensitivityAnalysis& analysis);

// sensitivity.json: the study's name and one entry per analysed controller.
nlohmann::json SensitivityJson(const std::string& study_name, const std::vector<SensitivityAnalysis>& analyses);

}  // namespace perch
