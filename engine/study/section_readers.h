// The readers of a study's sections and the rules between fields and sections, each reading one
// ConfigMap through its table (engine/study/section_tables.h) and failing with ConfigError at the
// offending key. ReadStudy (engine/study/study_reader.cc) strings them together; the controller
// rebuild (engine/study/derived_study.h) reuses the controller entry's reader.
#pragma once

#include <set>
#include <string>
#include <vector>

#include "engine/core/config_reader.h"
#include "engine/core/flight_computer.h"
#include "engine/core/plan.h"
#include "engine/core/vehicle.h"
#include "engine/study/study.h"

namespace perch {

void ReadVehicle(ConfigMap map, VehicleParams* v);
void ReadPlan(ConfigMap map, PlanOptions* p);
void ReadSimulation(ConfigMap map, SimulationOptions* s);
void ReadSuccess(ConfigMap map, SuccessCriteria* c);
// Keys absent from `map` keep *computer's values (and are recorded as used).
void ReadFlightComputer(ConfigMap map, FlightComputer* computer);

// `controllers:` (the paper's GTC and Mod when absent), each entry with its resolved options. Their
// initial rotor speeds are set by SetInitialRotors, once the simulation section is known.
std::vector<ControllerSpec> ReadControllers(ConfigMap& root, const VehicleParams& nominal, const Plan& plan,
                                            const FlightComputer& default_computer);
void SetInitialRotors(const Study& study, ControllerSpec* spec);
// Controller `base` built again with `options` (key, value as YAML text) replacing its own resolved
// ones, as ReadControllers builds an entry, with its initial rotor speeds. `path` names the entry in
// messages. Throws ConfigError.
ControllerSpec RebuildEntry(const Study& study, const ControllerSpec& base, const std::vector<ControllerOption>& options,
                            const std::string& path);

// Inline `cases:`; `names` collects the case names (the cases_file's rows are checked against them).
std::vector<Case> ReadCases(ConfigMap& root, const VehicleParams& vehicle, std::set<std::string>* names);
MonteCarloSpec ReadMonteCarlo(ConfigMap map, const VehicleParams& vehicle);
// `sweep:`, checked against the monte_carlo section it draws inner samples from and against the
// study's controllers read so far (an axis over a controller option).
SweepSpec ReadSweep(ConfigMap map, const MonteCarloSpec& mc, const VehicleParams& vehicle, const Study& study);
// `gate:`, checked against the names of the study's controller variants.
void ReadGate(ConfigMap map, const std::vector<std::string>& controller_names, GateSpec* gate);
// `ablation:`; its controller must be one of the study's.
void ReadAblation(ConfigMap map, const Study& study, AblationSpec* ablation);
TuneSpec ReadTune(ConfigMap map);

// Rules between sections, checked once the sections they relate are read.
void RequireDragForWind(ConfigMap& root, const Study& study);
void RequireStartAboveFloor(const ConfigMap& root, const Study& study);
void RequireLatinHypercubeMemory(const ConfigMap& root, const MonteCarloSpec& mc);

}  // namespace perch
