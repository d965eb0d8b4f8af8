#include "engine/study.h"

#include <fstream>
#include <sstream>

#include "controllers/registry.h"
#include "engine/config_reader.h"

namespace perch {
namespace {

// IsValid() messages start with the key path ("vehicle.mass_kg = ..."): point at that key's line.
void RequireValid(const ConfigMap& map, bool ok, const std::string& error) {
  if (ok) return;
  const std::string path = error.substr(0, error.find(" = "));
  const std::string key = path.substr(path.rfind('.') + 1);
  map.Fail(key, error);
}

void ReadVehicle(ConfigMap map, VehicleParams* v) {
  map.Read("mass_kg", &v->mass_kg);
  map.Read("inertia_kgm2", &v->inertia_kgm2);
  map.Read("arm_length_m", &v->arm_length_m);
  map.Read("gravity_mps2", &v->gravity_mps2);
  map.Read("thrust_coefficient_Ns2", &v->thrust_coefficient_Ns2);
  map.Read("moment_coefficient_Nms2", &v->moment_coefficient_Nms2);
  map.Read("motor_gain_per_s", &v->motor_gain_per_s);
  map.Read("max_thrust_ratio", &v->max_thrust_ratio);
  map.Read("min_thrust_ratio", &v->min_thrust_ratio);
  map.RejectUnknownKeys();
  std::string error;
  RequireValid(map, v->IsValid(&error), error);
}

void ReadPlan(ConfigMap map, PlanOptions* p) {
  map.Read("time_scale", &p->time_scale);
  map.ReadEnum("pitch_profile", &p->pitch_profile, FromString, ToString,
               {PitchProfile::kCubic, PitchProfile::kQuintic});
  map.ReadEnum("speed_specification", &p->speed_specification, FromString, ToString,
               {SpeedSpecification::kInitialSpeed, SpeedSpecification::kContactSpeed});
  map.Read("initial_speed_mps", &p->initial_speed_mps);
  map.Read("contact_speed_mps", &p->contact_speed_mps);
  map.Read("wall_x_m", &p->wall_x_m);
  map.Read("target_z_m", &p->target_z_m);
  map.Read("mechanism_offset_m", &p->mechanism_offset_m);
  map.Read("table_intervals", &p->table_intervals);
  map.RejectUnknownKeys();
  std::string error;
  RequireValid(map, p->IsValid(&error), error);
}

void ReadSimulation(ConfigMap map, SimulationOptions* s) {
  map.Read("max_time_s", &s->max_time_s);
  map.Read("floor_z_m", &s->floor_z_m);
  map.ReadEnum("initial_rotors", &s->initial_rotors, FromString, ToString,
               {InitialRotors::kHover, InitialRotors::kPlan});
  map.Read("trace_interval_s", &s->trace_interval_s);
  {
    ConfigMap solver = map.Child("solver");
    solver.ReadEnum("method", &s->solver.method, FromString, ToString,
                    {IntegrationMethod::kAdams, IntegrationMethod::kBdf});
    solver.Read("relative_tolerance", &s->solver.relative_tolerance);
    solver.Read("absolute_tolerance", &s->solver.absolute_tolerance);
    solver.Read("max_steps", &s->solver.max_steps);
    solver.Read("max_order", &s->solver.max_order);
    solver.RejectUnknownKeys();
    std::string error;
    RequireValid(solver, s->solver.IsValid(&error), error);
  }
  map.RejectUnknownKeys();
  std::string error;
  RequireValid(map, s->IsValid(&error), error);
}

void ReadSuccess(ConfigMap map, SuccessCriteria* c) {
  map.Read("min_normal_speed_mps", &c->min_normal_speed_mps);
  map.Read("max_normal_speed_mps", &c->max_normal_speed_mps);
  map.Read("max_tangential_speed_mps", &c->max_tangential_speed_mps);
  map.Read("pitch_tolerance_rad", &c->pitch_tolerance_rad);
  map.Read("max_pitch_rate_radps", &c->max_pitch_rate_radps);
  map.Read("height_tolerance_m", &c->height_tolerance_m);
  map.Read("max_contact_time_s", &c->max_contact_time_s);
  map.RejectUnknownKeys();
  std::string error;
  RequireValid(map, c->IsValid(&error), error);
}

std::vector<ControllerSpec> ReadControllers(ConfigMap& root, const VehicleParams& nominal) {
  std::vector<ControllerSpec> specs;
  const bool given = root.Has("controllers");
  std::vector<ConfigMap> entries = root.ChildList("controllers");
  if (given && entries.empty()) root.Fail("controllers", "controllers is empty. Expected at least one controller");
  const ControllerContext context{nominal};
  if (!given) {
    // Default: the paper's two variants with the default gains.
    YAML::Node defaults = YAML::Load("[{name: GTC, type: gtc}, {name: Mod, type: mod}]");
    YAML::Node resolved = root.resolved()["controllers"];
    auto file = std::make_shared<const std::string>("<default controllers>");
    for (std::size_t i = 0; i < defaults.size(); ++i) {
      YAML::Node item_resolved(YAML::NodeType::Map);
      resolved.push_back(item_resolved);
      entries.emplace_back(defaults[i], "controllers[" + std::to_string(i) + "]", file, resolved[i]);
    }
  }
  for (ConfigMap& entry : entries) {
    ControllerSpec spec;
    entry.Read("name", &spec.name);
    entry.Read("type", &spec.type);
    if (spec.name.empty()) entry.Fail("name", entry.KeyPath("name") + " is missing or empty. Expected a name");
    if (spec.type.empty()) entry.Fail("type", entry.KeyPath("type") + " is missing or empty. Expected a controller type");
    for (const ControllerSpec& other : specs) {
      if (other.name == spec.name) entry.Fail("name", "controller name " + spec.name + " is used twice");
    }
    spec.controller = MakeController(spec.type, context, entry);
    specs.push_back(std::move(spec));
  }
  return specs;
}

Perturbation ReadPerturbationValues(ConfigMap& map) {
  Perturbation p{};
  for (std::size_t i = 0; i < kPerturbationCount; ++i) {
    map.Read(ToString(static_cast<PerturbationTarget>(i)), &p[i]);
  }
  return p;
}

std::vector<Case> ReadCases(ConfigMap& root) {
  std::vector<Case> cases;
  for (ConfigMap& entry : root.ChildList("cases")) {
    Case c;
    entry.Read("name", &c.name);
    if (c.name.empty()) entry.Fail("name", entry.KeyPath("name") + " is missing or empty. Expected a case name");
    for (const Case& other : cases) {
      if (other.name == c.name) entry.Fail("name", "case name " + c.name + " is used twice");
    }
    c.perturbation = ReadPerturbationValues(entry);
    entry.RejectUnknownKeys();
    cases.push_back(c);
  }
  return cases;
}

Study ReadStudy(const YAML::Node& document, const std::string& source) {
  auto file = std::make_shared<const std::string>(source);
  YAML::Node resolved(YAML::NodeType::Map);
  ConfigMap root(document, "", file, resolved);
  Study study;
  study.source = source;
  root.Read("name", &study.name);
  ReadVehicle(root.Child("vehicle"), &study.vehicle);
  ReadPlan(root.Child("plan"), &study.plan_options);
  ReadSimulation(root.Child("simulation"), &study.simulation);
  ReadSuccess(root.Child("success"), &study.success);
  study.controllers = ReadControllers(root, study.vehicle);
  study.cases = ReadCases(root);
  root.RejectUnknownKeys();

  std::string error;
  if (!Plan::Build(study.vehicle, study.plan_options, &study.plan, &error)) {
    root.Fail("plan", error);
  }
  study.initial_rotors_radps = InitialRotorSpeeds(study.vehicle, study.plan, study.simulation.initial_rotors);
  YAML::Emitter out;
  out << resolved;
  study.resolved_yaml = std::string(out.c_str()) + "\n";
  return study;
}

}  // namespace

int Study::FindController(const std::string& controller_name) const {
  for (std::size_t i = 0; i < controllers.size(); ++i) {
    if (controllers[i].name == controller_name) return static_cast<int>(i);
  }
  return -1;
}

bool LoadStudyFromText(const std::string& yaml_text, const std::string& source_name, Study* study,
                       std::string* error) {
  try {
    *study = ReadStudy(ParseYaml(yaml_text, source_name), source_name);
    return true;
  } catch (const ConfigError& e) {
    *error = e.what();
    return false;
  }
}

bool LoadStudyFromFile(const std::string& path, Study* study, std::string* error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *error = path + ": cannot open the study file for reading";
    return false;
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) {
    *error = path + ": read error";
    return false;
  }
  return LoadStudyFromText(text.str(), path, study, error);
}

ClosedLoop MakeClosedLoop(const Study& study, std::size_t controller_index, const Perturbation& perturbation) {
  ClosedLoop loop;
  loop.plan = &study.plan;
  loop.controller = study.controllers.at(controller_index).controller.get();
  loop.nominal = study.vehicle;
  loop.plant = PerturbedPlant(study.vehicle, perturbation);
  loop.wall_x_m = study.plan_options.wall_x_m;
  loop.mechanism_offset_m = study.plan_options.mechanism_offset_m;
  loop.floor_z_m = study.simulation.floor_z_m;
  return loop;
}

State MakeInitialState(const Study& study, const Perturbation& perturbation) {
  return PerturbedInitialState(study.plan, study.initial_rotors_radps, perturbation);
}

}  // namespace perch
