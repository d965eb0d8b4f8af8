#include "engine/study/section_readers.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <utility>

#include <yaml-cpp/yaml.h>

#include "controllers/registry.h"
#include "engine/core/format.h"
#include "engine/sampling/plant_validity.h"
#include "engine/sampling/sampler.h"
#include "engine/study/field_binding.h"
#include "engine/study/plausibility.h"
#include "engine/study/section_tables.h"
#include "engine/study/study_format.h"
#include "engine/study/study_names.h"

namespace perch {

namespace {

// IsValid() messages start with the key path ("vehicle.mass_kg = ..."): point at that key's line.
void RequireValid(const ConfigMap& map, const Status& status) {
  if (status.ok()) return;
  const std::string& error = status.message;
  const std::string path = error.substr(0, error.find(" = "));
  const std::string key = path.substr(path.rfind('.') + 1);
  map.Fail(key, error);
}

}  // namespace

void ReadVehicle(ConfigMap map, VehicleParams* v) {
  ReadFields(map, VehicleFields(), v);
  map.RejectUnknownKeys();
  RequireValid(map, v->IsValid());
}

void ReadPlan(ConfigMap map, PlanOptions* p) {
  ReadFields(map, PlanFields(), p);
  map.RejectUnknownKeys();
  RequireValid(map, p->IsValid());
}

namespace {

void ReadSolver(ConfigMap solver, SolverOptions* s) {
  ReadFields(solver, SolverFields(), s);
  solver.RejectUnknownKeys();
  RequireValid(solver, s->IsValid());
}

}  // namespace

void ReadSimulation(ConfigMap map, SimulationOptions* s) {
  ReadFields(map, SimulationFields(), s, {{"solver", [&] { ReadSolver(map.Child("solver"), &s->solver); }}});
  map.RejectUnknownKeys();
  RequireValid(map, s->IsValid());
}

void ReadSuccess(ConfigMap map, SuccessCriteria* c) {
  ReadFields(map, SuccessFields(), c);
  map.RejectUnknownKeys();
  RequireValid(map, c->IsValid());
}

// Keys absent from `map` keep *computer's values (and are recorded as used).
void ReadFlightComputer(ConfigMap map, FlightComputer* computer) {
  std::optional<ConfigMap> noise;
  ReadFields(map, FlightComputerFields(), computer, {{"noise", [&] {
                                                        noise.emplace(map.Child("noise"));
                                                        ReadFields(*noise, NoiseFields(), computer);
                                                        noise->RejectUnknownKeys();
                                                      }}});
  map.RejectUnknownKeys();
  if (Status valid = computer->IsValid(map.path()); !valid.ok()) {
    const std::string& error = valid.message;
    const std::string path = error.substr(0, error.find(" = "));
    const std::string key = path.substr(path.rfind('.') + 1);
    (path.find(".noise.") != std::string::npos ? *noise : map).Fail(key, error);
  }
}

namespace {

// A law's discrete states advance at ticks (controllers/controller.h): the continuous flight
// computer has none.
void RequireTicksForDiscreteStates(const ConfigMap& entry, const ControllerSpec& spec) {
  const ControllerStates& states = spec.controller->States();
  if (states.discrete.empty() || spec.flight_computer.IsDiscrete()) return;
  entry.Fail("type", entry.KeyPath("type") + " = " + spec.type + " keeps " + std::to_string(states.discrete.size()) +
                         " discrete state(s) (" + states.discrete.front() +
                         (states.discrete.size() > 1 ? ", ..." : "") +
                         "), which advance at a flight computer's ticks. Violated constraint: "
                         "flight_computer.rate_hz > 0 for this entry");
}

// One entry of `controllers:` (`names`: the entries' names so far). Its initial rotor speeds are set
// by the caller (SetInitialRotors), once the simulation section is known.
ControllerSpec ReadControllerEntry(ConfigMap& entry, const ControllerContext& context,
                                   const FlightComputer& default_computer, std::set<std::string>* names) {
  ControllerSpec spec;
  ReadFields(entry, ControllerEntryFields(), &spec,
             {{"type",
               [&] {
                 if (spec.name.empty()) entry.Fail("name", entry.KeyPath("name") + " is missing or empty. Expected a name");
                 if (spec.type.empty()) {
                   entry.Fail("type", entry.KeyPath("type") + " is missing or empty. Expected a controller type");
                 }
                 RequireName(entry, "name", entry.KeyPath("name"), spec.name);
                 RequireNewName(entry, "name", "controller", spec.name, names);
               }},
              // An entry's own flight_computer replaces the study's whole; either way the entry's
              // resolved form records the one it runs on (so the gate's per-controller hash sees it).
              {"flight_computer", [&] {
                 spec.flight_computer = entry.Has("flight_computer") ? FlightComputer{} : default_computer;
                 ReadFlightComputer(entry.Child("flight_computer"), &spec.flight_computer);
               }}});
  entry.LiftKeyLimit();  // the type's options: its factory reads them from its own table
  ControllerContext own = context;
  own.flight_computer = spec.flight_computer;
  spec.controller = MakeController(spec.type, own, entry);
  RequireTicksForDiscreteStates(entry, spec);
  // What the entry resolved to, kept with it: a rebuild, a sweep's axis and the tuner start from
  // these rather than from the resolved YAML read again.
  for (const auto& item : entry.resolved()) {
    if (item.second.IsScalar()) spec.resolved_options.emplace_back(item.first.Scalar(), item.second.Scalar());
  }
  return spec;
}

}  // namespace

void SetInitialRotors(const Study& study, ControllerSpec* spec) {
  spec->initial_rotors_radps = InitialRotorSpeeds(spec->mixer, study.vehicle, study.plan,
                                                  spec->initial_rotors.value_or(study.simulation.initial_rotors));
}

std::vector<ControllerSpec> ReadControllers(ConfigMap& root, const VehicleParams& nominal, const Plan& plan,
                                            const FlightComputer& default_computer) {
  std::vector<ControllerSpec> specs;
  const bool given = root.Has("controllers");
  std::vector<ConfigMap> entries = root.ChildList("controllers");
  if (given && entries.empty()) root.Fail("controllers", "controllers is empty. Expected at least one controller");
  const ControllerContext context{nominal, &plan, {}};
  std::set<std::string> names;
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
  for (ConfigMap& entry : entries) specs.push_back(ReadControllerEntry(entry, context, default_computer, &names));
  return specs;
}

namespace {

Perturbation ReadPerturbationValues(ConfigMap& map) {
  Perturbation p{};
  for (std::size_t i = 0; i < kPerturbationCount; ++i) {
    map.Read(ToString(static_cast<PerturbationTarget>(i)), &p[i]);
  }
  return p;
}

}  // namespace

// `names` collects the case names (the cases_file's rows are checked against them).
std::vector<Case> ReadCases(ConfigMap& root, const VehicleParams& vehicle, std::set<std::string>* names) {
  std::vector<Case> cases;
  for (ConfigMap& entry : root.ChildList("cases")) {
    Case c;
    entry.Read("name", &c.name);
    if (c.name.empty()) entry.Fail("name", entry.KeyPath("name") + " is missing or empty. Expected a case name");
    RequireName(entry, "name", entry.KeyPath("name"), c.name);
    RequireNewName(entry, "name", "case", c.name, names);
    c.perturbation = ReadPerturbationValues(entry);
    if (Status physical = CheckPerturbationIsPhysical(vehicle, c.perturbation); !physical.ok()) {
      entry.Fail("name", "case " + c.name + ": " + physical.message);
    }
    if (Status pitch = CheckCaseInitialPitch(c); !pitch.ok()) entry.Fail("pitch0_rad", pitch.message);
    entry.RejectUnknownKeys();
    cases.push_back(c);
  }
  return cases;
}

namespace {

// A distribution, written as a tagged map (`!Uniform {min: -0.2, max: 0.2}`, `!Gaussian {mean, stddev}`,
// `!TruncatedGaussian {mean, stddev, min, max}`, `!Fixed {value}`), the same as a plain map with a
// `distribution:` key (uniform, normal, truncated_normal, fixed), or a bare number (fixed). A map may
// say `scale: relative` (*scale; additive when absent, and then not written to the resolved study, so
// that it stays as it was before relative dispersions).
Distribution ReadDistribution(ConfigMap& parent, const std::string& key, DispersionScale* scale) {
  *scale = DispersionScale::kAdditive;
  const YAML::Node node = parent.Raw(key);
  if (node.IsScalar() && (node.Tag().empty() || node.Tag() == "?" || node.Tag() == "!")) {
    double value = 0.0;
    parent.Read(key, &value);
    return Distribution::Fixed(value);
  }
  if (node.IsScalar()) RequireUntagged(parent, key, node);  // `!Uniform 0.3`: a tag on a number
  if (!node.IsMap()) parent.Fail(key, parent.KeyPath(key) + " is not a distribution. Expected a number or a map "
                                      "such as !Uniform {min: -0.2, max: 0.2}");
  YAML::Node resolved(YAML::NodeType::Map);
  ConfigMap map(node, parent.KeyPath(key), std::make_shared<const std::string>(parent.file()), resolved);
  std::string kind;
  const std::string tag = node.Tag();
  if (!tag.empty() && tag != "?") {
    for (const DistributionTag& known : kDistributionTags) {
      if (known.tag == tag) kind = ToString(known.kind);
    }
    if (kind.empty()) {
      std::string tags;
      for (const DistributionTag& known : kDistributionTags) tags += (tags.empty() ? "" : ", ") + std::string(known.tag);
      parent.Fail(key, parent.KeyPath(key) + " has tag " + tag + ". Violated constraint: one of " + tags);
    }
  }
  if (kind.empty()) {
    map.Read("distribution", &kind);
    if (kind.empty()) parent.Fail(key, parent.KeyPath(key) + " names no distribution. Expected a tag such as "
                                       "!Uniform or a `distribution:` key");
  }
  DistributionKind dk;
  if (!FromString(kind, &dk)) {
    map.Fail("distribution", map.KeyPath("distribution") + " = " + kind +
                                 ". Violated constraint: one of " + EnumNameList<DistributionKind>());
  }
  Distribution d;
  d.kind = dk;
  resolved["distribution"] = ToString(dk);
  for (const std::string_view name : ParameterNames(dk)) {
    const std::string parameter(name);
    if (!map.Has(parameter)) {
      map.Fail(parameter, map.KeyPath(parameter) + " is missing. Expected a number for a " + kind + " distribution");
    }
    map.Read(parameter, ParameterOf(&d, name));
  }
  if (map.Has("scale")) {
    map.ReadEnum("scale", scale);
  } else {
    map.Raw("scale");  // known, so an unknown key's message lists it
  }
  map.RejectUnknownKeys();
  if (Status valid = d.IsValid(); !valid.ok()) parent.Fail(key, parent.KeyPath(key) + ": " + valid.message);
  parent.RecordResolved(key, resolved);
  return d;
}

// `scale: relative` multiplies the written numbers by the nominal value: only a plant parameter
// with one, and a positive one (a fraction of 0 would be no dispersion, of a negative one a flipped one).
Distribution ResolveRelative(ConfigMap& perturbations, PerturbationTarget target, const VehicleParams& vehicle,
                             const Distribution& written) {
  const std::string key = ToString(target);
  const std::optional<double> nominal = NominalValue(vehicle, target);
  if (!nominal) {
    perturbations.Fail(key, perturbations.KeyPath(key) + ".scale = relative. Violated constraint: a plant "
                            "parameter (mass_kg ... drag_coefficient_Nspm); the initial-state errors and the air have "
                            "no nominal value to be a fraction of (use an additive dispersion)");
  }
  if (!(*nominal > 0.0)) {
    perturbations.Fail(key, perturbations.KeyPath(key) + ".scale = relative with the nominal " + key + " = " +
                                FormatDouble(*nominal) + ". Violated constraint: nominal value > 0 (use an additive "
                                "dispersion)");
  }
  const Distribution absolute = written.Scaled(*nominal);
  if (Status valid = absolute.IsValid(); !valid.ok()) {
    perturbations.Fail(key, perturbations.KeyPath(key) + " (relative, times the nominal " + FormatDouble(*nominal) +
                                "): " + valid.message);
  }
  return absolute;
}

// A dispersion none of whose values leaves a physical plant is refused (engine/plant_validity.h);
// one that only may is `perch validate`'s warning. A relative one is checked as the additive one it
// resolves to.
void ReadPerturbations(ConfigMap perturbations, const VehicleParams& vehicle, MonteCarloSpec* mc) {
  for (std::size_t i = 0; i < kPerturbationCount; ++i) {
    const auto target = static_cast<PerturbationTarget>(i);
    const std::string key = ToString(target);
    if (!perturbations.Has(key)) {
      perturbations.Raw(key);  // known, so an unknown key's message lists every target
      continue;
    }
    PerturbationSpec spec;
    spec.target = target;
    spec.written = ReadDistribution(perturbations, key, &spec.scale);
    spec.distribution = spec.written;
    if (spec.scale == DispersionScale::kRelative) {
      spec.distribution = ResolveRelative(perturbations, target, vehicle, spec.written);
      spec.nominal = *NominalValue(vehicle, target);
    }
    const std::string shown = spec.scale == DispersionScale::kRelative
                                  ? perturbations.KeyPath(key) + " (scale: relative, times the nominal " +
                                        FormatDouble(spec.nominal) + ")"
                                  : perturbations.KeyPath(key);
    if (Status somewhere = CheckDispersionIsPhysicalSomewhere(vehicle, target, spec.distribution, shown);
        !somewhere.ok()) {
      perturbations.Fail(key, somewhere.message);
    }
    if (Status mostly = CheckDispersionIsMostlyPhysical(vehicle, target, spec.distribution, shown); !mostly.ok()) {
      perturbations.Fail(key, mostly.message);
    }
    if (target == PerturbationTarget::kPitch0) {
      if (Status pitch = CheckInitialPitchError(spec.distribution, shown); !pitch.ok()) perturbations.Fail(key, pitch.message);
    }
    mc->perturbations.push_back(spec);
  }
  perturbations.RejectUnknownKeys();
}

}  // namespace

MonteCarloSpec ReadMonteCarlo(ConfigMap map, const VehicleParams& vehicle) {
  MonteCarloSpec mc;
  ReadFields(map, MonteCarloFields(), &mc,
             {{"perturbations", [&] { ReadPerturbations(map.Child("perturbations"), vehicle, &mc); }}});
  map.RejectUnknownKeys();
  return mc;
}

ControllerSpec RebuildEntry(const Study& study, const ControllerSpec& base,
                            const std::vector<ControllerOption>& options, const std::string& path) {
  std::vector<ControllerOption> entry = base.resolved_options;
  for (const ControllerOption& option : options) {
    // A named option, not a structured binding: clang 14 (the fuzz build) cannot capture those.
    auto same = std::find_if(entry.begin(), entry.end(),
                             [&option](const ControllerOption& o) { return o.first == option.first; });
    if (same != entry.end()) {
      same->second = option.second;
    } else {
      entry.push_back(option);
    }
  }
  YAML::Node node(YAML::NodeType::Map);
  for (const auto& [key, value] : entry) node[key] = value;
  YAML::Node resolved(YAML::NodeType::Map);
  ConfigMap map(node, path, std::make_shared<const std::string>(study.source), resolved);
  std::set<std::string> names;
  // The entry's resolved flight computer, whether its own or the study's, is the one it keeps.
  ControllerSpec spec = ReadControllerEntry(map, ControllerContext{study.vehicle, &study.plan, {}}, base.flight_computer, &names);
  SetInitialRotors(study, &spec);
  return spec;
}

namespace {

// The numeric options of a controller entry (name and type aside), as a message lists them.
std::string NumericOptionList(const ControllerSpec& controller) {
  std::string list;
  for (const auto& [key, value] : controller.NumericOptions()) {
    if (key != "name" && key != "type") list += (list.empty() ? "" : ", ") + key;
  }
  return list;
}

// `target: controllers.<name>.<option>`: the variant must exist and the option be one of its numeric
// options (its value as configured is kept, the point a gain map marks).
void ReadControllerAxisTarget(ConfigMap& entry, const std::string& target, const Study& study, SweepAxis* axis) {
  const std::string rest = target.substr(std::string("controllers.").size());
  const std::size_t dot = rest.rfind('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == rest.size()) {
    entry.Fail("target", entry.KeyPath("target") + " = " + target +
                             ". Violated constraint: controllers.<controller name>.<option>, e.g. "
                             "controllers.Mod.position_gain_Npm");
  }
  axis->controller = rest.substr(0, dot);
  axis->option = rest.substr(dot + 1);
  const int k = study.FindController(axis->controller);
  if (k < 0) {
    std::string known;
    for (const ControllerSpec& c : study.controllers) known += (known.empty() ? "" : ", ") + c.name;
    entry.Fail("target", entry.KeyPath("target") + " = " + target + ". Violated constraint: " + axis->controller +
                             " is one of the study's controllers (" + known + ")");
  }
  const ControllerSpec& controller = study.controllers[static_cast<std::size_t>(k)];
  const std::string* value = controller.FindOption(axis->option);
  std::string why;
  if (axis->option == "name" || axis->option == "type" || value == nullptr ||
      !ParseNumber(*value, &axis->configured_value, &why)) {
    entry.Fail("target", entry.KeyPath("target") + " = " + target + ". Violated constraint: " + axis->option +
                             " is a numeric option of " + axis->controller + " (" + NumericOptionList(controller) + ")");
  }
}

// Every grid value of a controller-option axis must build the controller (a gain >= 0, an integer
// where the option is one): refused here, at load time, rather than mid-sweep.
void RequireBuildableAxisValues(ConfigMap& entry, const SweepAxis& axis, const Study& study) {
  const ControllerSpec& controller = study.controllers[static_cast<std::size_t>(study.FindController(axis.controller))];
  for (int i = 0; i < axis.points; ++i) {
    const std::string value = FormatDouble(axis.Value(i));
    try {
      RebuildEntry(study, controller, {{axis.option, value}}, "controllers." + axis.controller);
    } catch (const ConfigError& e) {
      entry.Fail("target", entry.KeyPath("target") + " = " + axis.TargetName() + " at grid value " + value +
                               " (point " + std::to_string(i) + "): the controller refuses it: " + e.what());
    }
  }
}

// One entry of `sweep.axes`; `earlier` are the entries before it.
SweepAxis ReadSweepAxis(ConfigMap& entry, const std::vector<SweepAxis>& earlier, const Study& study) {
  SweepAxis axis;
  auto read_target = [&] {
    std::string target;
    entry.Read("target", &target);
    if (target.starts_with("controllers.")) {
      ReadControllerAxisTarget(entry, target, study, &axis);
    } else if (!FromString(target, &axis.target)) {
      entry.Fail("target", entry.KeyPath("target") + " = " + target +
                               ". Violated constraint: a perturbation target such as u0_mps or z0_m, or a controller "
                               "option such as controllers.Mod.position_gain_Npm");
    }
    for (const SweepAxis& other : earlier) {
      if (other.TargetName() == axis.TargetName()) entry.Fail("target", "sweep target " + target + " is used twice");
    }
  };
  auto check_grid = [&] {
    entry.Require("min", std::isfinite(axis.min), axis.min, "min is finite");
    entry.Require("max", std::isfinite(axis.max) && axis.max > axis.min, axis.max, "max > min");
    CheckRange(entry, SpecOf(SweepAxisFields(), "points"), axis.points);
    if (axis.sets_controller_option()) RequireBuildableAxisValues(entry, axis, study);
  };
  ReadFields(entry, SweepAxisFields(), &axis, {{"target", read_target}, {"points", check_grid}});
  entry.RejectUnknownKeys();
  return axis;
}

void ReadSweepAxes(ConfigMap& map, const Study& study, SweepSpec* sweep) {
  if (!map.Has("axes")) map.Fail("axes", map.KeyPath("axes") + " is missing. Expected 1 or 2 axes such as "
                                        "[{target: u0_mps, min: -0.2, max: 0.2, points: 17}]");
  std::vector<ConfigMap> axes = map.ChildList("axes");
  if (axes.empty() || axes.size() > 2) {
    map.Fail("axes", map.KeyPath("axes") + " has " + std::to_string(axes.size()) +
                         " entries. Violated constraint: 1 or 2 axes");
  }
  for (ConfigMap& entry : axes) sweep->axes.push_back(ReadSweepAxis(entry, sweep->axes, study));
}

// inner_samples > 0 draws the monte_carlo perturbations that are not swept: there must be one.
void RequireInnerDesign(const ConfigMap& map, const SweepSpec& sweep, const MonteCarloSpec& mc) {
  if (sweep.inner_samples == 0) return;
  bool remaining = false;
  for (const PerturbationSpec& p : mc.perturbations) {
    bool swept = false;
    for (const SweepAxis& a : sweep.axes) swept = swept || (!a.sets_controller_option() && a.target == p.target);
    remaining = remaining || (!swept && !p.distribution.IsFixed());
  }
  if (!remaining) {
    map.Fail("inner_samples", map.KeyPath("inner_samples") + " = " + std::to_string(sweep.inner_samples) +
                                  ". Violated constraint: inner_samples > 0 needs a random monte_carlo "
                                  "perturbation besides the swept targets");
  }
}

void RequireRefinableAxes(const ConfigMap& map, const SweepSpec& sweep) {
  for (const SweepAxis& a : sweep.axes) {
    map.Require("refinement_levels", (a.points - 1) % (1 << sweep.refinement_levels) == 0, sweep.refinement_levels,
                "(points - 1) of every axis divisible by 2^refinement_levels (" + a.TargetName() +
                    " has points = " + std::to_string(a.points) + ")");
  }
}

// `sweep:` (engine/study/sweep_spec.h). Checked against the monte_carlo section it draws inner samples from.
// A grid axis none of whose points leaves a physical plant is refused, as such a dispersion is.
void RequirePhysicalAxes(ConfigMap& map, const SweepSpec& sweep, const VehicleParams& vehicle) {
  for (std::size_t i = 0; i < sweep.axes.size(); ++i) {
    const SweepAxis& a = sweep.axes[i];
    if (a.sets_controller_option()) continue;  // not a perturbation: the plant stays nominal
    if (Status somewhere = CheckDispersionIsPhysicalSomewhere(
            vehicle, a.target, Distribution::Uniform(a.min, a.max),
            map.KeyPath("axes") + "[" + std::to_string(i) + "] (" + ToString(a.target) + " over [min, max])");
        !somewhere.ok()) {
      map.Fail("axes", somewhere.message);
    }
    if (a.target == PerturbationTarget::kPitch0) {
      if (Status pitch = CheckInitialPitchError(Distribution::Uniform(a.min, a.max),
                                                map.KeyPath("axes") + "[" + std::to_string(i) + "] (pitch0_rad over [min, max])");
          !pitch.ok()) {
        map.Fail("axes", pitch.message);
      }
    }
  }
}

}  // namespace

SweepSpec ReadSweep(ConfigMap map, const MonteCarloSpec& mc, const VehicleParams& vehicle, const Study& study) {
  SweepSpec sweep;
  ReadFields(map, SweepFields(), &sweep,
             {{"axes", [&] { ReadSweepAxes(map, study, &sweep); RequirePhysicalAxes(map, sweep, vehicle); }},
              {"inner_samples", [&] { RequireInnerDesign(map, sweep, mc); }},
              {"refinement_levels", [&] { RequireRefinableAxes(map, sweep); }}});
  map.RejectUnknownKeys();
  return sweep;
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
    if (!a.sets_controller_option() && IsWindParameter(a.target) && wind.empty()) wind = "sweep axis " + ToString(a.target);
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

namespace {

// `gate:` (engine/study/gate_spec.h), checked against the names of the study's controller variants for
// reference/candidate.
// envelope_tolerances: {u_mps: {q05: 0.03, q95: 0.03, two_sided: false}, ...}: quantities in the
// order of GateEnvelopeQuantities(), quantiles in file order; two_sided (default false) for all of
// a quantity's quantiles.
void ReadEnvelopeTolerances(ConfigMap envelope, GateSpec* gate) {
  for (const std::string& quantity : GateEnvelopeQuantities()) {
    const YAML::Node node = envelope.Raw(quantity);  // known either way: an unknown key's message lists them all
    if (!envelope.Has(quantity)) continue;
    RequireUntagged(envelope, quantity, node);
    if (!node.IsMap() || node.size() == 0) {
      envelope.Fail(quantity, envelope.KeyPath(quantity) +
                                  " is not a map of quantiles to tolerances. Expected e.g. {q05: 0.03, q95: 0.03}");
    }
    YAML::Node resolved(YAML::NodeType::Map);
    ConfigMap quantiles(node, envelope.KeyPath(quantity), std::make_shared<const std::string>(envelope.file()),
                        resolved);
    const std::size_t first = gate->envelope.size();
    for (const auto& entry : node) {
      const std::string key = entry.first.Scalar();
      if (key == "two_sided") continue;  // read below, for every quantile of the quantity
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
    // Directional by default (an improvement never fails); recorded either way.
    bool two_sided = false;
    quantiles.Read("two_sided", &two_sided);
    if (gate->envelope.size() == first) {
      envelope.Fail(quantity, envelope.KeyPath(quantity) + " names no quantile. Expected e.g. {q05: 0.03, q95: 0.03}");
    }
    for (std::size_t i = first; i < gate->envelope.size(); ++i) gate->envelope[i].two_sided = two_sided;
    envelope.RecordResolved(quantity, resolved);
  }
  envelope.RejectUnknownKeys();
}

// reference and candidate: both or neither, each a controller of the study, not the same one.
void RequireAbPair(const ConfigMap& map, const std::vector<std::string>& controller_names, const GateSpec& gate) {
  if (gate.reference.empty() != gate.candidate.empty()) {
    const std::string given = gate.reference.empty() ? "candidate" : "reference";
    const std::string missing = gate.reference.empty() ? "reference" : "candidate";
    map.Fail(given, map.KeyPath(given) + " is given without " + map.KeyPath(missing) +
                        ". Expected both (A/B gating) or neither");
  }
  for (const char* key : {"reference", "candidate"}) {
    const std::string& name = std::string(key) == "reference" ? gate.reference : gate.candidate;
    if (name.empty()) continue;
    if (std::find(controller_names.begin(), controller_names.end(), name) == controller_names.end()) {
      std::string known;
      for (const std::string& n : controller_names) known += (known.empty() ? "" : ", ") + n;
      map.Fail(key, map.KeyPath(key) + " = " + name + ". Violated constraint: one of the study's controllers (" +
                        known + ")");
    }
  }
  if (gate.has_ab() && gate.reference == gate.candidate) {
    map.Fail("candidate", map.KeyPath("candidate") + " = " + gate.candidate +
                              ". Violated constraint: candidate != reference");
  }
}

}  // namespace

// `gate:` (engine/study/gate_spec.h), checked against the names of the study's controller variants.
void ReadGate(ConfigMap map, const std::vector<std::string>& controller_names, GateSpec* gate) {
  ReadFields(map, GateFields(), gate,
             {{"envelope_tolerances", [&] { ReadEnvelopeTolerances(map.Child("envelope_tolerances"), gate); }}});
  RequireAbPair(map, controller_names, *gate);
  map.RejectUnknownKeys();
}

// `ablation:` (engine/study/ablation_spec.h); its controller must be one of the study's.
void ReadAblation(ConfigMap map, const Study& study, AblationSpec* ablation) {
  ReadFields(map, AblationFields(), ablation, {{"controller", [&] {
                                                 if (ablation->controller.empty() ||
                                                     study.FindController(ablation->controller) >= 0) {
                                                   return;
                                                 }
                                                 std::string known;
                                                 for (const ControllerSpec& c : study.controllers) {
                                                   known += (known.empty() ? "" : ", ") + c.name;
                                                 }
                                                 map.Fail("controller", map.KeyPath("controller") + " = " +
                                                                            ablation->controller +
                                                                            ". Violated constraint: one of the "
                                                                            "study's controllers (" + known + ")");
                                               }}});
  map.RejectUnknownKeys();
}

namespace {

// `tune.parameters`: a map of option names to {min, max, scale}, in file order.
void ReadTuneParameters(ConfigMap& map, TuneSpec* tune) {
  ConfigMap parameters = map.Child("parameters");  // refuses a non-map; absent: {} in the resolved form
  const YAML::Node node = map.Raw("parameters");
  if (!node || node.IsNull()) return;
  for (const auto& entry : node) {
    TuneParameter p;
    p.key = entry.first.Scalar();
    for (const TuneParameter& other : tune->parameters) {
      if (other.key == p.key) parameters.Fail(p.key, "tune parameter " + p.key + " is given twice");
    }
    ConfigMap fields = parameters.Child(p.key);
    ReadFields(fields, TuneParameterFields(), &p);
    fields.RejectUnknownKeys();
    if (p.min > 0.0 && p.max > 0.0) fields.Require("max", p.max > p.min, p.max, "max > min");
    tune->parameters.push_back(p);
  }
}

}  // namespace

// `tune:` (engine/study/tune_spec.h). Which controller is tuned is perch tune's --controller; whether each
// parameter is a numeric option of it is checked there (sweeps/tuner.h).
TuneSpec ReadTune(ConfigMap map) {
  TuneSpec tune;
  ReadFields(map, TuneFields(), &tune,
             {{"parameters", [&] { ReadTuneParameters(map, &tune); }},
              {"relative_max",
               [&] {
                 map.Require("relative_max", tune.relative_max > tune.relative_min, tune.relative_max,
                             "relative_max > relative_min");
               }},
              {"validation_seed", [&] {
                 map.Require("validation_seed", tune.validation_seed != tune.seed, std::to_string(tune.validation_seed),
                             "validation_seed != seed (the held-out samples must be others than the training ones)");
               }}});
  map.RejectUnknownKeys();
  return tune;
}

// A nominal plan starting below the floor: every run would end at t = 0 as a ground strike.
void RequireStartAboveFloor(const ConfigMap& root, const Study& study) {
  if (study.plan.start().z_m >= study.simulation.floor_z_m) return;
  root.Fail("simulation", "the plan starts at z = " + FormatDouble(study.plan.start().z_m) +
                              " m, below simulation.floor_z_m = " + FormatDouble(study.simulation.floor_z_m) +
                              " m. Violated constraint: floor_z_m <= the plan's start z (raise plan.target_z_m or "
                              "lower simulation.floor_z_m)");
}

// The permutations are allocated up front (UnitSampler): refused here rather than as a bad_alloc.
void RequireLatinHypercubeMemory(const ConfigMap& root, const MonteCarloSpec& mc) {
  if (mc.sampler != SamplerKind::kLatinHypercube) return;
  std::uint64_t dimensions = 0;
  for (const PerturbationSpec& p : mc.perturbations) dimensions += p.distribution.IsFixed() ? 0 : 1;
  const double bytes = 4.0 * static_cast<double>(dimensions) * static_cast<double>(mc.samples);
  if (bytes <= static_cast<double>(kMaxLatinHypercubeBytes)) return;
  char gib[32];
  std::snprintf(gib, sizeof(gib), "%.1f GiB", bytes / static_cast<double>(std::uint64_t{1} << 30));
  root.Fail("monte_carlo", "monte_carlo.samples = " + std::to_string(mc.samples) + " with sampler latin_hypercube "
                           "would need " + gib + " for its permutations (" + std::to_string(dimensions) +
                           " random dimensions x samples x 4 bytes). Violated constraint: at most 4 GiB (sobol and "
                           "pseudo_random need no memory per sample)");
}

}  // namespace perch
