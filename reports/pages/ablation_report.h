// The ablation's page: DIR/index.html of perch ablate, from its ablation.json and the study it ran
// (study.resolved.yaml): the table of variants (values of every modelling choice, success rate with
// its Wilson interval, the change against the configured variant with McNemar's exact p, and the
// criterion whose failure count changes most) and, for a factorial run, the main effects.
// Self-contained and offline, as the other report pages (reports/pages/html_report.h).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "engine/core/status.h"

namespace perch {

// Bad input naming the field when `ablation` is not ablation.json as perch writes it.
Status AblationHtml(const nlohmann::json& ablation, const std::string& resolved_yaml, std::string* html);

}  // namespace perch
