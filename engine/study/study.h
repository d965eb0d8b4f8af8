// A study: the validated, plain-struct form of a YAML study file (vehicle, plan, simulation,
// success envelope, controller variants, explicit cases), with its plan built once and the resolved
// configuration (every value used, defaults included) kept for writing beside the results, and the
// closed loop of one run built from it. Reading YAML is engine/study/study_reader.h's; this header
// reaches no YAML.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "controllers/controller.h"
#include "engine/study/ablation_spec.h"
#include "engine/study/gate_spec.h"
#include "engine/core/perturbation.h"
#include "engine/core/status.h"
#include "engine/core/plan.h"
#include "engine/closed_loop.h"
#include "engine/success.h"
#include "engine/core/vehicle.h"
#include "engine/sampling/perturbation_design.h"
#include "engine/study/sweep_spec.h"
#include "engine/study/tune_spec.h"

namespace perch {

// One scalar key of a controller entry and its value as text, as study.resolved.yaml writes it.
using ControllerOption = std::pair<std::string, std::string>;

struct ControllerSpec {
  std::string name;  // as reported ("GTC")
  std::string type;  // registry name ("gtc")
  std::shared_ptr<const Controller> controller;
  // The entry's scalar keys as the loader resolved them (name, type, mixer, its own initial_rotors,
  // every option its factory read, defaults included), in reading order: what a rebuild with other
  // options (engine/study/derived_study.h), the ablation and the tuner start from, so nothing reads
  // the resolved YAML again to learn them.
  std::vector<ControllerOption> resolved_options;
  MixerKind mixer = MixerKind::kPerRotorClip;  // `mixer:` (controllers/mixer.h)
  // The entry's own `initial_rotors:` when it has one (the ablation's variants do), else none: the
  // study's simulation.initial_rotors.
  std::optional<InitialRotors> initial_rotors;
  RotorSpeeds initial_rotors_radps{};  // from initial_rotors or simulation.initial_rotors, through this entry's mixer
  // This entry's own `flight_computer:` if it has one (replacing the study's whole), else the study's.
  FlightComputer flight_computer;

  // The resolved options whose value reads as a number (defaults included), in the entry's order.
  std::vector<std::pair<std::string, double>> NumericOptions() const;
  // The value of resolved option `key`, or null.
  const std::string* FindOption(const std::string& key) const;
};

struct Case {
  std::string name;
  Perturbation perturbation{};
};

// A file the study read besides itself, with its content hash (engine/core/hash.h, ConfigHash): a
// resume compares these (reports/files/run_folder.h, RunIdentity), since the resolved study names the file
// but a run must not mix two versions of it.
struct InputFile {
  std::string key;   // the study key that named it ("cases_file")
  std::string path;  // as the study wrote it
  std::string opened;  // the path read (a relative `path` is relative to the study file's folder)
  std::string hash;  // ConfigHash of its bytes
};

struct Study {
  std::string name = "study";
  std::string source;  // file the study came from ("<embedded>" for the default)
  VehicleParams vehicle;
  PlanOptions plan_options;
  SimulationOptions simulation;
  SuccessCriteria success;
  FlightComputer flight_computer;  // `flight_computer:`, every controller's default
  std::vector<ControllerSpec> controllers;
  std::vector<Case> cases;       // inline `cases:` then the rows of `cases_file:`
  MonteCarloSpec monte_carlo;    // `monte_carlo:`; without perturbations, perch mc runs the cases
  bool has_monte_carlo_perturbations() const { return !monte_carlo.perturbations.empty(); }
  GateSpec gate;                 // `gate:`, how `perch gate` judges a controller change
  SweepSpec sweep;               // `sweep:`; empty axes without one (perch sweep needs it)
  AblationSpec ablation;         // `ablation:`, what perch ablate runs without options
  TuneSpec tune;                 // `tune:`, what perch tune tunes; its defaults without one

  Plan plan;                        // built from vehicle and plan_options at load time
  std::string resolved_yaml;        // every value used, defaults included
  std::vector<InputFile> input_files;  // files read besides the study (its cases_file), in reading order

  // Index of the controller named `name`, or -1.
  int FindController(const std::string& name) const;
  // The same for a name the user gave (`what`: the option or key that gave it, "--controller"):
  // bad input naming the study's controllers when it has none of that name.
  Status ControllerIndex(const std::string& what, const std::string& name, std::size_t* index) const;
};

// The closed loop and initial state of one run of the study. `run_index` (the sample index of a
// Monte Carlo run, the case index of a case) selects the sensor noise of a discrete flight computer.
ClosedLoop MakeClosedLoop(const Study& study, std::size_t controller_index, const Perturbation& perturbation,
                          std::uint64_t run_index = 0);
// The same with the controller entry given (a sweep over a controller option builds one per grid
// point, sweeps/grid.h); everything else is the study's.
ClosedLoop MakeClosedLoop(const Study& study, const ControllerSpec& controller, const Perturbation& perturbation,
                          std::uint64_t run_index = 0);
// The controller's planned start (its own initial rotor speeds) plus the sample's errors.
State MakeInitialState(const Study& study, std::size_t controller_index, const Perturbation& perturbation);
State MakeInitialState(const Study& study, const ControllerSpec& controller, const Perturbation& perturbation);

}  // namespace perch
