// The gate's record of a study: every sample (its Monte Carlo design or its cases) run through every
// controller variant on the same draws, kept as reports/gate/gate.h compares it and reports/gate/baseline.h
// stores it: counts, per-sample outcomes and the contact-envelope quantiles.
#pragma once

#include <string>

#include "engine/core/status.h"
#include "engine/run_control.h"
#include "engine/study/study.h"
#include "reports/gate/baseline.h"

namespace perch {

struct GateRunOptions {
  RunControl control;  // threads and the stop flag (stop after the current block); no progress
};

// The record of a study before it runs: identity and variant names, enough to check a baseline.
// Bad input when the study defines no samples.
Status GateRecordSkeleton(const Study& study, const std::string& engine_version, GateRecord* record);

// Every sample through every variant, recorded as the gate compares it: counts, per-sample
// outcomes, and the envelope quantiles the baseline keeps plus those `study.gate` asks for. Ok with
// *interrupted set (and the record partial) when stopped by options.control.stop.
Status RecordGateStudy(const Study& study, const GateRunOptions& options, const std::string& engine_version,
                       GateRecord* record, bool* interrupted);

}  // namespace perch
