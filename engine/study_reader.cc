#include "engine/study_reader.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "controllers/registry.h"
#include "engine/core/config_reader.h"
#include "engine/core/format.h"
#include "engine/core/text_file.h"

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
  map.ReadEnum("pitch_profile", &p->pitch_profile);
  map.ReadEnum("speed_specification", &p->speed_specification);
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
  map.ReadEnum("initial_rotors", &s->initial_rotors);
  map.Read("trace_interval_s", &s->trace_interval_s);
  map.Read("max_wall_seconds", &s->solver.max_elapsed_seconds);
  map.Require("max_wall_seconds", s->solver.max_elapsed_seconds >= 0.0 && s->solver.max_elapsed_seconds <= 86400.0,
              s->solver.max_elapsed_seconds, "0 <= max_wall_seconds <= 86400 (0: no wall-clock limit)");
  {
    ConfigMap solver = map.Child("solver");
    solver.ReadEnum("method", &s->solver.method);
    solver.Read("relative_tolerance", &s->solver.relative_tolerance);
    solver.Read("absolute_tolerance", &s->solver.absolute_tolerance);
    solver.Read("max_steps", &s->solver.max_steps);
    solver.Read("max_order", &s->solver.max_order);
    solver.Read("nonlinear_convergence_coefficient", &s->solver.nonlinear_convergence_coefficient);
    solver.Read("restart_at_plan_end", &s->solver.restart_at_plan_end);
    solver.ReadEnum("linear_solver", &s->solver.linear_solver);
    solver.ReadEnum("jacobian", &s->solver.jacobian);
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

// Keys absent from `map` keep *computer's values (and are recorded as used).
void ReadFlightComputer(ConfigMap map, FlightComputer* computer) {
  map.Read("rate_hz", &computer->rate_hz);
  map.Read("pose_delay_s", &computer->pose_delay_s);
  ConfigMap noise = map.Child("noise");
  for (std::size_t i = 0; i < kSensorNoiseKeys.size(); ++i) noise.Read(kSensorNoiseKeys[i], &computer->noise_stddev[i]);
  noise.RejectUnknownKeys();
  map.RejectUnknownKeys();
  std::string error;
  if (!computer->IsValid(&error, map.path())) {
    const std::string path = error.substr(0, error.find(" = "));
    const std::string key = path.substr(path.rfind('.') + 1);
    (path.find(".noise.") != std::string::npos ? noise : map).Fail(key, error);
  }
}

std::vector<ControllerSpec> ReadControllers(ConfigMap& root, const VehicleParams& nominal, const Plan& plan,
                                            const FlightComputer& default_computer) {
  std::vector<ControllerSpec> specs;
  const bool given = root.Has("controllers");
  std::vector<ConfigMap> entries = root.ChildList("controllers");
  if (given && entries.empty()) root.Fail("controllers", "controllers is empty. Expected at least one controller");
  const ControllerContext context{nominal, &plan};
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
    // Names go into records.csv rows and file names: no separators, quotes or line breaks.
    if (spec.name.find_first_of(",\"\n\r/\\") != std::string::npos) {
      entry.Fail("name", entry.KeyPath("name") + " = " + spec.name +
                             ". Violated constraint: no comma, quote, slash or line break");
    }
    for (const ControllerSpec& other : specs) {
      if (other.name == spec.name) entry.Fail("name", "controller name " + spec.name + " is used twice");
    }
    // An entry's own flight_computer replaces the study's whole; either way the entry's resolved
    // form records the one it runs on (so the gate's per-controller hash sees it).
    spec.flight_computer = entry.Has("flight_computer") ? FlightComputer{} : default_computer;
    ReadFlightComputer(entry.Child("flight_computer"), &spec.flight_computer);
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

// A distribution, written as a tagged map (`!Uniform {min: -0.2, max: 0.2}`, `!Gaussian {mean, stddev}`,
// `!TruncatedGaussian {mean, stddev, min, max}`, `!Fixed {value}`), the same as a plain map with a
// `distribution:` key (uniform, normal, truncated_normal, fixed), or a bare number (fixed).
Distribution ReadDistribution(ConfigMap& parent, const std::string& key) {
  const YAML::Node node = parent.Raw(key);
  if (node.IsScalar() && (node.Tag().empty() || node.Tag() == "?" || node.Tag() == "!")) {
    double value = 0.0;
    parent.Read(key, &value);
    return Distribution::Fixed(value);
  }
  if (!node.IsMap()) parent.Fail(key, parent.KeyPath(key) + " is not a distribution. Expected a number or a map "
                                      "such as !Uniform {min: -0.2, max: 0.2}");
  YAML::Node resolved(YAML::NodeType::Map);
  ConfigMap map(node, parent.KeyPath(key), std::make_shared<const std::string>(parent.file()), resolved);
  std::string kind;
  const std::string tag = node.Tag();
  if (tag == "!Uniform") kind = "uniform";
  else if (tag == "!Gaussian" || tag == "!Normal") kind = "normal";
  else if (tag == "!TruncatedGaussian" || tag == "!TruncatedNormal") kind = "truncated_normal";
  else if (tag == "!Fixed") kind = "fixed";
  else if (!tag.empty() && tag != "?") {
    parent.Fail(key, parent.KeyPath(key) + " has tag " + tag +
                         ". Violated constraint: one of !Uniform, !Gaussian, !TruncatedGaussian, !Fixed");
  }
  if (kind.empty()) {
    map.Read("distribution", &kind);
    if (kind.empty()) parent.Fail(key, parent.KeyPath(key) + " names no distribution. Expected a tag such as "
                                       "!Uniform or a `distribution:` key");
  }
  DistributionKind dk;
  if (!FromString(kind, &dk)) {
    map.Fail("distribution", map.KeyPath("distribution") + " = " + kind +
                                 ". Violated constraint: one of fixed, uniform, normal, truncated_normal");
  }
  Distribution d;
  d.kind = dk;
  resolved["distribution"] = ToString(dk);
  switch (dk) {
    case DistributionKind::kFixed: map.Read("value", &d.value); break;
    case DistributionKind::kUniform: map.Read("min", &d.min); map.Read("max", &d.max); break;
    case DistributionKind::kNormal: map.Read("mean", &d.mean); map.Read("stddev", &d.stddev); break;
    case DistributionKind::kTruncatedNormal:
      map.Read("mean", &d.mean); map.Read("stddev", &d.stddev); map.Read("min", &d.min); map.Read("max", &d.max);
      break;
  }
  for (const char* required : {"value", "min", "max", "mean", "stddev"}) {
    if (map.resolved()[required] && !map.Has(required)) {
      map.Fail(required, map.KeyPath(required) + " is missing. Expected a number for a " + kind + " distribution");
    }
  }
  map.RejectUnknownKeys();
  std::string error;
  if (!d.IsValid(&error)) parent.Fail(key, parent.KeyPath(key) + ": " + error);
  parent.RecordResolved(key, resolved);
  return d;
}

MonteCarloSpec ReadMonteCarlo(ConfigMap map) {
  MonteCarloSpec mc;
  map.Read("samples", &mc.samples);
  map.Require("samples", mc.samples >= 1 && mc.samples <= (std::int64_t{1} << 40), static_cast<double>(mc.samples),
              "1 <= samples <= 2^40");
  std::int64_t seed = static_cast<std::int64_t>(mc.seed);
  map.Read("seed", &seed);
  map.Require("seed", seed >= 0, static_cast<double>(seed), "seed >= 0");
  mc.seed = static_cast<std::uint64_t>(seed);
  map.ReadEnum("sampler", &mc.sampler);
  ConfigMap perturbations = map.Child("perturbations");
  for (std::size_t i = 0; i < kPerturbationCount; ++i) {
    const auto target = static_cast<PerturbationTarget>(i);
    const std::string key = ToString(target);
    if (!perturbations.Has(key)) {
      perturbations.Raw(key);  // known, so an unknown key's message lists every target
      continue;
    }
    mc.perturbations.push_back({target, ReadDistribution(perturbations, key)});
  }
  perturbations.RejectUnknownKeys();
  map.RejectUnknownKeys();
  return mc;
}

// `sweep:` (engine/sweep_spec.h). Checked against the monte_carlo section it draws inner samples from.
SweepSpec ReadSweep(ConfigMap map, const MonteCarloSpec& mc) {
  SweepSpec sweep;
  if (!map.Has("axes")) map.Fail("axes", map.KeyPath("axes") + " is missing. Expected 1 or 2 axes such as "
                                        "[{target: u0_mps, min: -0.2, max: 0.2, points: 17}]");
  std::vector<ConfigMap> axes = map.ChildList("axes");
  if (axes.empty() || axes.size() > 2) {
    map.Fail("axes", map.KeyPath("axes") + " has " + std::to_string(axes.size()) +
                         " entries. Violated constraint: 1 or 2 axes");
  }
  for (ConfigMap& entry : axes) {
    SweepAxis axis;
    std::string target;
    entry.Read("target", &target);
    if (!FromString(target, &axis.target)) {
      entry.Fail("target", entry.KeyPath("target") + " = " + target +
                               ". Violated constraint: a perturbation target such as u0_mps or z0_m");
    }
    for (const SweepAxis& other : sweep.axes) {
      if (other.target == axis.target) entry.Fail("target", "sweep target " + target + " is used twice");
    }
    entry.Read("min", &axis.min);
    entry.Read("max", &axis.max);
    entry.Read("points", &axis.points);
    entry.Require("min", std::isfinite(axis.min), axis.min, "min is finite");
    entry.Require("max", std::isfinite(axis.max) && axis.max > axis.min, axis.max, "max > min");
    entry.Require("points", axis.points >= 2 && axis.points <= 4097, axis.points, "2 <= points <= 4097");
    entry.RejectUnknownKeys();
    sweep.axes.push_back(axis);
  }
  map.Read("inner_samples", &sweep.inner_samples);
  map.Require("inner_samples", sweep.inner_samples >= 0 && sweep.inner_samples <= (std::int64_t{1} << 24),
              static_cast<double>(sweep.inner_samples), "0 <= inner_samples <= 2^24");
  if (sweep.inner_samples > 0) {
    bool remaining = false;
    for (const PerturbationSpec& p : mc.perturbations) {
      bool swept = false;
      for (const SweepAxis& a : sweep.axes) swept = swept || a.target == p.target;
      remaining = remaining || (!swept && !p.distribution.IsFixed());
    }
    if (!remaining) {
      map.Fail("inner_samples", map.KeyPath("inner_samples") + " = " + std::to_string(sweep.inner_samples) +
                                    ". Violated constraint: inner_samples > 0 needs a random monte_carlo "
                                    "perturbation besides the swept targets");
    }
  }
  map.Read("refinement_levels", &sweep.refinement_levels);
  map.Require("refinement_levels", sweep.refinement_levels >= 0 && sweep.refinement_levels <= 10,
              sweep.refinement_levels, "0 <= refinement_levels <= 10");
  for (const SweepAxis& a : sweep.axes) {
    map.Require("refinement_levels", (a.points - 1) % (1 << sweep.refinement_levels) == 0, sweep.refinement_levels,
                "(points - 1) of every axis divisible by 2^refinement_levels (" + ToString(a.target) +
                    " has points = " + std::to_string(a.points) + ")");
  }
  map.Read("refine_halfwidth", &sweep.refine_halfwidth);
  map.Require("refine_halfwidth", sweep.refine_halfwidth > 0.0 && sweep.refine_halfwidth <= 0.5,
              sweep.refine_halfwidth, "0 < refine_halfwidth <= 0.5");
  map.Read("seed_with_sensitivities", &sweep.seed_with_sensitivities);
  map.RejectUnknownKeys();
  return sweep;
}

// Case rows from CSV: a header `name,<target>,<target>...` (targets as in perturbation.h), then one
// case per line. Lines starting with # are comments.
std::vector<Case> ReadCasesCsv(const std::string& path, const std::string& shown_path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(shown_path + ": cannot open the cases file for reading");
  std::vector<Case> cases;
  std::vector<PerturbationTarget> columns;
  std::string line;
  int line_number = 0;
  bool header = true;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> fields;
    std::stringstream row(line);
    std::string field;
    while (std::getline(row, field, ',')) fields.push_back(field);
    if (!line.empty() && line.back() == ',') fields.push_back("");
    const std::string where = shown_path + ":" + std::to_string(line_number) + ": ";
    if (header) {
      if (fields.empty() || fields[0] != "name") throw ConfigError(where + "the first column must be `name`");
      for (std::size_t i = 1; i < fields.size(); ++i) {
        PerturbationTarget t;
        if (!FromString(fields[i], &t)) throw ConfigError(where + "unknown perturbation column " + fields[i]);
        columns.push_back(t);
      }
      header = false;
      continue;
    }
    if (fields.size() != columns.size() + 1) {
      throw ConfigError(where + "expected " + std::to_string(columns.size() + 1) + " fields, found " +
                        std::to_string(fields.size()));
    }
    Case c;
    c.name = fields[0];
    c.perturbation.fill(0.0);
    for (std::size_t i = 0; i < columns.size(); ++i) {
      const std::string& text = fields[i + 1];
      std::size_t used = 0;
      double value = 0.0;
      try { value = std::stod(text, &used); } catch (const std::exception&) { used = 0; }
      if (used != text.size() || text.empty() || !std::isfinite(value)) {
        throw ConfigError(where + ToString(columns[i]) + " = " + text + ". Expected a finite number");
      }
      c.perturbation[static_cast<std::size_t>(columns[i])] = value;
    }
    cases.push_back(c);
  }
  if (header) throw ConfigError(shown_path + ": the cases file is empty. Expected a header `name,...`");
  return cases;
}

// Wind acts on the plant only through its drag, which is zero unless drag_coefficient_Nspm is
// dispersed: a wind without it would be silently ignored.
void RequireDragForWind(ConfigMap& root, const Study& study) {
  auto is_zero = [](const Distribution& d) { return d.IsFixed() && d.value == 0.0; };
  const PerturbationSpec* drag = nullptr;
  std::string wind;
  for (const PerturbationSpec& p : study.monte_carlo.perturbations) {
    if (p.target == PerturbationTarget::kDrag) drag = &p;
    if (IsWindParameter(p.target) && p.target != PerturbationTarget::kGustStart &&
        p.target != PerturbationTarget::kGustDuration && !is_zero(p.distribution)) {
      wind = "monte_carlo.perturbations." + ToString(p.target);
    }
  }
  for (const SweepAxis& a : study.sweep.axes) {
    if (IsWindParameter(a.target) && wind.empty()) wind = "sweep axis " + ToString(a.target);
  }
  if (!wind.empty() && (drag == nullptr || is_zero(drag->distribution))) {
    root.Fail("monte_carlo", wind + " sets a wind, but the plant has no drag for it to act through. Expected "
                             "monte_carlo.perturbations.drag_coefficient_Nspm > 0 (e.g. 0.047 N s/m, docs/model.md)");
  }
  for (const Case& c : study.cases) {
    const Wind w = PerturbedWind(c.perturbation);
    if (!w.IsCalm() && c.perturbation[static_cast<std::size_t>(PerturbationTarget::kDrag)] == 0.0) {
      root.Fail("cases", "case " + c.name + " sets a wind, but drag_coefficient_Nspm is 0: the wind would have no "
                         "effect. Expected drag_coefficient_Nspm > 0 in the case");
    }
  }
}

// `gate:` (engine/gate_spec.h), checked against the names of the study's controller variants for
// reference/candidate.
void ReadGate(ConfigMap map, const std::vector<std::string>& controller_names, GateSpec* gate) {
  map.Read("significance", &gate->significance);
  map.Require("significance", gate->significance > 0.0 && gate->significance <= 0.5, gate->significance,
              "0 < significance <= 0.5");
  map.Read("max_success_rate_drop", &gate->max_success_rate_drop);
  map.Require("max_success_rate_drop", gate->max_success_rate_drop >= 0.0 && gate->max_success_rate_drop < 1.0,
              gate->max_success_rate_drop, "0 <= max_success_rate_drop < 1");
  map.Read("max_solver_failure_increase", &gate->max_solver_failure_increase);
  map.Require("max_solver_failure_increase", gate->max_solver_failure_increase >= 0,
              static_cast<double>(gate->max_solver_failure_increase), "max_solver_failure_increase >= 0");

  // envelope_tolerances: {u_mps: {q05: 0.03, q95: 0.03}, ...}: quantities in the order of
  // GateEnvelopeQuantities(), quantiles in file order.
  ConfigMap envelope = map.Child("envelope_tolerances");
  for (const std::string& quantity : GateEnvelopeQuantities()) {
    if (!envelope.Has(quantity)) continue;
    const YAML::Node node = envelope.Raw(quantity);
    if (!node.IsMap() || node.size() == 0) {
      envelope.Fail(quantity, envelope.KeyPath(quantity) +
                                  " is not a map of quantiles to tolerances. Expected e.g. {q05: 0.03, q95: 0.03}");
    }
    YAML::Node resolved(YAML::NodeType::Map);
    ConfigMap quantiles(node, envelope.KeyPath(quantity), std::make_shared<const std::string>(envelope.file()),
                        resolved);
    for (const auto& entry : node) {
      const std::string key = entry.first.Scalar();
      EnvelopeTolerance t;
      t.quantity = quantity;
      t.quantile = key;
      if (!ParseQuantileKey(key, &t.probability)) {
        quantiles.Fail(key, "unknown key " + quantiles.KeyPath(key) +
                                ". Expected a quantile q01 .. q99 (two digits: q05 is the 5 % quantile)");
      }
      quantiles.Read(key, &t.tolerance);
      quantiles.Require(key, t.tolerance >= 0.0, t.tolerance, key + " >= 0");
      gate->envelope.push_back(t);
    }
    envelope.RecordResolved(quantity, resolved);
  }
  envelope.RejectUnknownKeys();

  map.Read("reference", &gate->reference);
  map.Read("candidate", &gate->candidate);
  if (gate->reference.empty() != gate->candidate.empty()) {
    const std::string given = gate->reference.empty() ? "candidate" : "reference";
    const std::string missing = gate->reference.empty() ? "reference" : "candidate";
    map.Fail(given, map.KeyPath(given) + " is given without " + map.KeyPath(missing) +
                        ". Expected both (A/B gating) or neither");
  }
  for (const char* key : {"reference", "candidate"}) {
    const std::string& name = std::string(key) == "reference" ? gate->reference : gate->candidate;
    if (name.empty()) continue;
    if (std::find(controller_names.begin(), controller_names.end(), name) == controller_names.end()) {
      std::string known;
      for (const std::string& n : controller_names) known += (known.empty() ? "" : ", ") + n;
      map.Fail(key, map.KeyPath(key) + " = " + name + ". Violated constraint: one of the study's controllers (" +
                        known + ")");
    }
  }
  if (gate->has_ab() && gate->reference == gate->candidate) {
    map.Fail("candidate", map.KeyPath("candidate") + " = " + gate->candidate +
                              ". Violated constraint: candidate != reference");
  }
  map.RejectUnknownKeys();
}

Study ReadStudy(const YAML::Node& document, const std::string& source, const StudyOverrides& overrides) {
  auto file = std::make_shared<const std::string>(source);
  YAML::Node resolved(YAML::NodeType::Map);
  ConfigMap root(document, "", file, resolved);
  Study study;
  study.source = source;
  root.Read("name", &study.name);
  // The name is a folder name under perch-out/: one plain path component.
  if (study.name.empty() || study.name == "." || study.name == ".." ||
      study.name.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_.-") !=
          std::string::npos) {
    root.Fail("name", "name = " + study.name + ". Violated constraint: letters, digits, '_', '.', '-' only "
                                               "(it names the output folder), not . or ..");
  }
  ReadVehicle(root.Child("vehicle"), &study.vehicle);
  ReadPlan(root.Child("plan"), &study.plan_options);
  ReadSimulation(root.Child("simulation"), &study.simulation);
  ReadSuccess(root.Child("success"), &study.success);
  {
    std::string error;
    if (!Plan::Build(study.vehicle, study.plan_options, &study.plan, &error)) root.Fail("plan", error);
  }
  ReadFlightComputer(root.Child("flight_computer"), &study.flight_computer);
  study.controllers = ReadControllers(root, study.vehicle, study.plan, study.flight_computer);
  study.cases = ReadCases(root);
  std::string cases_file;
  root.Read("cases_file", &cases_file);
  if (!cases_file.empty()) {
    // Relative to the study file, so a study and its cases travel together.
    std::filesystem::path path(cases_file);
    if (path.is_relative()) path = std::filesystem::path(source).parent_path() / path;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
      root.Fail("cases_file", "cases_file = " + cases_file + ": " +
                                  (std::filesystem::exists(path, ec) ? "is not a regular file" : "no such file") +
                                  " (" + path.string() + "; a relative path is relative to the study file's folder)");
    }
    for (Case& c : ReadCasesCsv(path.string(), cases_file)) {
      for (const Case& other : study.cases) {
        if (other.name == c.name) root.Fail("cases_file", "case name " + c.name + " in " + cases_file + " is used twice");
      }
      study.cases.push_back(c);
    }
  }
  study.monte_carlo = ReadMonteCarlo(root.Child("monte_carlo"));
  if (root.Has("sweep")) study.sweep = ReadSweep(root.Child("sweep"), study.monte_carlo);
  RequireDragForWind(root, study);
  if (root.Has("gate")) {
    std::vector<std::string> controller_names;
    for (const ControllerSpec& c : study.controllers) controller_names.push_back(c.name);
    ReadGate(root.Child("gate"), controller_names, &study.gate);
  }
  root.RejectUnknownKeys();
  if (overrides.samples >= 0) {
    if (overrides.samples < 1) throw ConfigError("--samples = 0. Violated constraint: samples >= 1");
    study.monte_carlo.samples = overrides.samples;
    resolved["monte_carlo"]["samples"] = overrides.samples;
  }
  if (overrides.seed >= 0) {
    study.monte_carlo.seed = static_cast<std::uint64_t>(overrides.seed);
    resolved["monte_carlo"]["seed"] = overrides.seed;
  }
  // Latin hypercube keeps one permutation of all samples per dimension, indexed in 32 bits
  // (engine/sampling/sampler.h): checked here, after --samples, so it fails at load time, not mid-run.
  if (study.monte_carlo.sampler == SamplerKind::kLatinHypercube && study.has_monte_carlo_perturbations() &&
      study.monte_carlo.samples >= (std::int64_t{1} << 32)) {
    root.Fail("monte_carlo", "monte_carlo.samples = " + std::to_string(study.monte_carlo.samples) +
                                 ". Violated constraint: samples < 2^32 with sampler latin_hypercube");
  }

  study.initial_rotors_radps = InitialRotorSpeeds(study.vehicle, study.plan, study.simulation.initial_rotors);
  YAML::Emitter out;
  out << resolved;
  study.resolved_yaml = std::string(out.c_str()) + "\n";
  return study;
}

}  // namespace

bool LoadStudyFromText(const std::string& yaml_text, const std::string& source_name, Study* study,
                       std::string* error, const StudyOverrides& overrides) {
  try {
    *study = ReadStudy(ParseYaml(yaml_text, source_name), source_name, overrides);
    return true;
  } catch (const ConfigError& e) {
    *error = e.what();
    return false;
  }
}

bool LoadStudyFromFile(const std::string& path, Study* study, std::string* error, const StudyOverrides& overrides) {
  std::string text;
  const FileRead read = ReadFile(path, &text);
  if (read != FileRead::kOk) {
    *error = path + (read == FileRead::kCannotOpen ? ": cannot open the study file for reading" : ": read error");
    return false;
  }
  return LoadStudyFromText(text, path, study, error, overrides);
}

}  // namespace perch
