#include "engine/study/study.h"

#include "engine/core/format.h"

namespace perch {

std::vector<std::pair<std::string, double>> ControllerSpec::NumericOptions() const {
  std::vector<std::pair<std::string, double>> options;
  for (const auto& [key, text] : resolved_options) {
    double value = 0.0;
    std::string why;
    if (ParseNumber(text, &value, &why)) options.emplace_back(key, value);
  }
  return options;
}

const std::string* ControllerSpec::FindOption(const std::string& key) const {
  for (const auto& [option, value] : resolved_options) {
    if (option == key) return &value;
  }
  return nullptr;
}

int Study::FindController(const std::string& controller_name) const {
  for (std::size_t i = 0; i < controllers.size(); ++i) {
    if (controllers[i].name == controller_name) return static_cast<int>(i);
  }
  return -1;
}

Status Study::ControllerIndex(const std::string& what, const std::string& name, std::size_t* index) const {
  const int k = FindController(name);
  if (k >= 0) {
    *index = static_cast<std::size_t>(k);
    return Status::Ok();
  }
  std::string names;
  for (const ControllerSpec& c : controllers) names += (names.empty() ? "" : ", ") + c.name;
  return Status::BadInput(what + " " + name + ": no such controller in " + source + ". Expected one of: " + names);
}

ClosedLoop MakeClosedLoop(const Study& study, std::size_t controller_index, const Perturbation& perturbation,
                          std::uint64_t run_index) {
  return MakeClosedLoop(study, study.controllers.at(controller_index), perturbation, run_index);
}

ClosedLoop MakeClosedLoop(const Study& study, const ControllerSpec& spec, const Perturbation& perturbation,
                          std::uint64_t run_index) {
  ClosedLoop loop;
  loop.plan = &study.plan;
  loop.controller = spec.controller.get();
  loop.mixer = spec.mixer;
  loop.flight_computer = &spec.flight_computer;
  loop.noise_seed = study.monte_carlo.seed;
  loop.noise_index = run_index;
  loop.nominal = study.vehicle;
  loop.plant = PerturbedPlant(study.vehicle, perturbation);
  loop.wind = PerturbedWind(perturbation);
  loop.wall_x_m = study.plan_options.wall_x_m;
  loop.mechanism_offset_m = study.plan_options.mechanism_offset_m;
  loop.floor_z_m = study.simulation.floor_z_m;
  return loop;
}

State MakeInitialState(const Study& study, std::size_t controller_index, const Perturbation& perturbation) {
  return MakeInitialState(study, study.controllers.at(controller_index), perturbation);
}

State MakeInitialState(const Study& study, const ControllerSpec& controller, const Perturbation& perturbation) {
  return PerturbedInitialState(study.plan, controller.initial_rotors_radps, perturbation);
}

}  // namespace perch
