// The section tables of the study format: for each table-driven section, its keys with type,
// unit, default, range and meaning, bound to the members of the section's struct. The one place
// they are written; the readers (engine/study/section_readers.h) read through them and the format
// description (StudySections()) lists them.
#pragma once

#include <vector>

#include "engine/core/flight_computer.h"
#include "engine/core/plan.h"
#include "engine/core/vehicle.h"
#include "engine/sampling/perturbation_design.h"
#include "engine/study/ablation_spec.h"
#include "engine/study/field_binding.h"
#include "engine/study/gate_spec.h"
#include "engine/study/study.h"
#include "engine/study/sweep_spec.h"
#include "engine/study/tune_spec.h"

namespace perch {

const std::vector<Field<VehicleParams>>& VehicleFields();
const std::vector<Field<PlanOptions>>& PlanFields();
const std::vector<Field<SimulationOptions>>& SimulationFields();
const std::vector<Field<SolverOptions>>& SolverFields();
const std::vector<Field<SuccessCriteria>>& SuccessFields();
const std::vector<Field<FlightComputer>>& FlightComputerFields();
const std::vector<Field<FlightComputer>>& NoiseFields();
const std::vector<Field<MonteCarloSpec>>& MonteCarloFields();
const std::vector<Field<SweepSpec>>& SweepFields();
const std::vector<Field<SweepAxis>>& SweepAxisFields();
const std::vector<Field<GateSpec>>& GateFields();
const std::vector<Field<AblationSpec>>& AblationFields();
const std::vector<Field<TuneSpec>>& TuneFields();
const std::vector<Field<TuneParameter>>& TuneParameterFields();
// The keys every controllers[] entry takes besides its type's options (which the type's factory
// reads from its own table, controllers/option_table.h).
const std::vector<Field<ControllerSpec>>& ControllerEntryFields();

}  // namespace perch
