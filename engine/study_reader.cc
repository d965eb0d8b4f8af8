#include "engine/study_reader.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include <yaml-cpp/yaml.h>

#include "controllers/registry.h"
#include "engine/core/config_reader.h"
#include "engine/core/format.h"
#include "engine/core/hash.h"
#include "engine/core/text_file.h"
#include "engine/sampling/plant_validity.h"
#include "engine/sampling/sampler.h"

namespace perch {
namespace {


// IsValid() messages start with the key path ("vehicle.mass_kg = ..."): point at that key's line.
void RequireValid(const ConfigMap& map, bool ok, const std::string& error) {
  if (ok) return;
  const std::string path = error.substr(0, error.find(" = "));
  const std::string key = path.substr(path.rfind('.') + 1);
  map.Fail(key, error);
}

// Study, controller and case names become folder and file names (perch-out/<study>, simulate's
// trace files) and unquoted fields of records.csv and cases.csv. A file name holds 255 bytes, and
// perch adds its own suffixes: 100 is the limit.
constexpr std::size_t kMaxNameBytes = 100;

// A name as a message shows it: control bytes (a NUL, a line break) as \xNN.
std::string ShowName(const std::string& name) {
  std::string shown;
  for (const unsigned char c : name) {
    if (c >= 0x20 && c != 0x7f) {
      shown += static_cast<char>(c);
    } else {
      char hex[8];
      std::snprintf(hex, sizeof(hex), "\\x%02x", c);
      shown += hex;
    }
  }
  return shown;
}

// Empty when `name` is one plain path component that a CSV field holds unquoted; else the rule it breaks.
std::string NameViolation(const std::string& name) {
  if (name.empty()) return "a non-empty name";
  if (name.size() > kMaxNameBytes) {
    return "at most " + std::to_string(kMaxNameBytes) + " bytes (it names files and folders), not " +
           std::to_string(name.size());
  }
  if (name == "." || name == "..") return "not . or .. (it names files and folders)";
  for (const unsigned char c : name) {
    if (c < 0x20 || c == 0x7f || std::string_view("/\\,\"'").find(static_cast<char>(c)) != std::string_view::npos) {
      return "no slash, backslash, comma, quote or control character (it names files and CSV fields)";
    }
  }
  return "";
}

// `what` (e.g. "controllers[1].name") names the value in the message; the throw points at `key` of `map`.
void RequireName(const ConfigMap& map, const std::string& key, const std::string& what, const std::string& name) {
  const std::string violation = NameViolation(name);
  if (!violation.empty()) map.Fail(key, what + " = " + ShowName(name) + ". Violated constraint: " + violation);
}

// Names must differ within one list (controllers, cases); `seen` holds the list's names so far.
void RequireNewName(const ConfigMap& map, const std::string& key, const std::string& kind, const std::string& name,
                    std::set<std::string>* seen) {
  if (!seen->insert(name).second) map.Fail(key, kind + " name " + name + " is used twice");
}

// ---- Section tables: the one place a key's type, unit, default, range and meaning are written ----

// Builds a FieldSpec: Spec("mass_kg").Unit("kg").About("total mass").Above(0).
class Spec {
 public:
  explicit Spec(std::string key) { spec_.key = std::move(key); }
  Spec& Unit(std::string unit) {
    spec_.unit = std::move(unit);
    return *this;
  }
  Spec& About(std::string description) {
    spec_.description = std::move(description);
    return *this;
  }
  Spec& Above(double value, std::string text = "") {
    spec_.lower = {true, value, false, std::move(text)};
    return *this;
  }
  Spec& AtLeast(double value, std::string text = "") {
    spec_.lower = {true, value, true, std::move(text)};
    return *this;
  }
  Spec& Below(double value, std::string text = "") {
    spec_.upper = {true, value, false, std::move(text)};
    return *this;
  }
  Spec& AtMost(double value, std::string text = "") {
    spec_.upper = {true, value, true, std::move(text)};
    return *this;
  }
  Spec& Note(std::string note) {
    spec_.note = std::move(note);
    return *this;
  }
  Spec& Words(std::string words) {
    spec_.constraint_words = std::move(words);
    return *this;
  }
  // The names a text key read in code accepts (a Bind'ed enum gets its table's names by itself).
  Spec& OneOf(std::vector<std::string> names) {
    spec_.allowed = std::move(names);
    return *this;
  }
  operator FieldSpec() const { return spec_; }

 private:
  FieldSpec spec_;
};

// A field of section struct S: its spec and how to reach its member.
template <typename S>
struct Field {
  FieldSpec spec;
  std::function<void(ConfigMap&, S*)> read;  // empty for kSection: the caller reads it
};

template <typename T>
constexpr FieldType TypeOf() {
  if constexpr (std::is_same_v<T, double>)
    return FieldType::kNumber;
  else if constexpr (std::is_same_v<T, bool>)
    return FieldType::kBoolean;
  else if constexpr (std::is_integral_v<T>)
    return FieldType::kInteger;
  else if constexpr (std::is_same_v<T, std::string>)
    return FieldType::kText;
  else
    return FieldType::kEnum;
}

template <typename T>
std::string DefaultText(const T& value) {
  if constexpr (std::is_same_v<T, double>)
    return FormatDouble(value);
  else if constexpr (std::is_same_v<T, bool>)
    return value ? "true" : "false";
  else if constexpr (std::is_integral_v<T>)
    return std::to_string(value);
  else if constexpr (std::is_same_v<T, std::string>)
    return value;
  else
    return ToString(value);
}

bool InRange(const FieldSpec& spec, double value) {
  const FieldBound& lo = spec.lower;
  const FieldBound& hi = spec.upper;
  const bool lower_ok = !lo.present || (lo.inclusive ? value >= lo.value : value > lo.value);
  const bool upper_ok = !hi.present || (hi.inclusive ? value <= hi.value : value < hi.value);
  return lower_ok && upper_ok;
}

// An integer is echoed as written (9223372036854775807, not its nearest double).
template <typename T>
void CheckRange(const ConfigMap& map, const FieldSpec& spec, T value) {
  if (!spec.has_range()) return;
  const std::string text = std::is_integral_v<T> ? std::to_string(value) : FormatDouble(static_cast<double>(value));
  map.Require(spec.key, InRange(spec, static_cast<double>(value)), text, spec.Constraint());
}

// Reads the member behind `access` (a member pointer or a function returning a reference); with
// `checked_on_read`, checks the table's range right away (else the struct's IsValid() does, after
// the section's unknown keys, in its own order).
template <typename S, typename Access>
Field<S> Bind(Access access, FieldSpec spec, bool checked_on_read = false) {
  using T = std::remove_cvref_t<std::invoke_result_t<Access, S&>>;
  spec.type = TypeOf<T>();
  S defaults{};
  spec.default_value = DefaultText(std::invoke(access, defaults));
  if constexpr (NamedEnum<T>) spec.allowed = EnumNames<T>();
  Field<S> field{spec, nullptr};
  field.read = [access, spec, checked_on_read](ConfigMap& map, S* s) {
    T& member = std::invoke(access, *s);
    if constexpr (NamedEnum<T>) {
      map.ReadEnum(spec.key, &member);
    } else {
      map.Read(spec.key, &member);  // a std::uint64_t (a seed) takes 0 ... 2^64 - 1, a negative value refused
      if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
        if (checked_on_read) CheckRange(map, spec, member);
      }
    }
  };
  return field;
}

// A nested map or list that the section's reader handles in code.
template <typename S>
Field<S> Nested(FieldSpec spec) {
  spec.type = FieldType::kSection;
  return Field<S>{spec, nullptr};
}

// Code that runs right after one key is read: nested sections and constraints between fields.
using AfterKey = std::vector<std::pair<std::string, std::function<void()>>>;

template <typename S>
const FieldSpec& SpecOf(const std::vector<Field<S>>& fields, const std::string& key) {
  for (const Field<S>& field : fields) {
    if (field.spec.key == key) return field.spec;
  }
  throw std::logic_error("no field " + key + " in the table");
}

template <typename S>
void ReadFields(ConfigMap& map, const std::vector<Field<S>>& fields, S* s, const AfterKey& after = {}) {
  for (const Field<S>& field : fields) {
    if (field.read) field.read(map, s);
    bool handled = static_cast<bool>(field.read);
    for (const auto& [key, code] : after) {
      if (key != field.spec.key) continue;
      code();
      handled = true;
    }
    if (!handled) throw std::logic_error("the reader of " + map.path() + " does not read " + field.spec.key);
  }
}

const std::vector<Field<VehicleParams>>& VehicleFields() {
  using V = VehicleParams;
  static const std::vector<Field<V>> fields = {
      Bind<V>(&V::mass_kg, Spec("mass_kg").Unit("kg").About("total mass m").Above(0)),
      Bind<V>(&V::inertia_kgm2, Spec("inertia_kgm2").Unit("kg m^2").About("pitch moment of inertia I").Above(0)),
      Bind<V>(&V::arm_length_m, Spec("arm_length_m").Unit("m").About("rotor arm length L").Above(0)),
      Bind<V>(&V::gravity_mps2, Spec("gravity_mps2").Unit("m/s^2").About("gravity g").Above(0)),
      Bind<V>(&V::thrust_coefficient_Ns2, Spec("thrust_coefficient_Ns2")
                                              .Unit("N s^2")
                                              .About("rotor thrust coefficient C_F (thrust = C_F omega^2)")
                                              .Above(0)),
      Bind<V>(&V::moment_coefficient_Nms2,
              Spec("moment_coefficient_Nms2").Unit("N m s^2").About("rotor drag-moment coefficient C_M").AtLeast(0)),
      Bind<V>(&V::motor_gain_per_s, Spec("motor_gain_per_s").Unit("1/s").About("first-order motor lag gain").Above(0)),
      Bind<V>(&V::max_thrust_ratio, Spec("max_thrust_ratio")
                                        .About("rotor thrust limit over hover thrust")
                                        .Above(1)
                                        .Note("(the rotors must be able to hover)")),
      Bind<V>(&V::min_thrust_ratio,
              Spec("min_thrust_ratio").About("rotor thrust floor over hover thrust").AtLeast(0).Below(1)),
  };
  return fields;
}

const std::vector<Field<PlanOptions>>& PlanFields() {
  using P = PlanOptions;
  static const std::vector<Field<P>> fields = {
      Bind<P>(&P::time_scale, Spec("time_scale")
                                  .About("S in T_est = S sqrt(pi / beta_max)")
                                  .AtLeast(1)
                                  .AtMost(kMaxTimeScale)
                                  .Note("(T_est cannot be shorter than the bang-bang minimum)")),
      Bind<P>(&P::pitch_profile, Spec("pitch_profile").About("shape of the planned pitch")),
      Bind<P>(&P::speed_specification,
              Spec("speed_specification").About("which speed is given: the initial or the contact speed")),
      Bind<P>(&P::initial_speed_mps, Spec("initial_speed_mps")
                                         .Unit("m/s")
                                         .About("initial horizontal speed U0 (speed_specification = "
                                                "initial_speed); > 0 then")
                                         .AtMost(kMaxSpeedMps)),
      Bind<P>(&P::contact_speed_mps, Spec("contact_speed_mps")
                                         .Unit("m/s")
                                         .About("desired contact speed (speed_specification = contact_speed); "
                                                "> 0 then")
                                         .AtMost(kMaxSpeedMps)),
      Bind<P>(&P::wall_x_m,
              Spec("wall_x_m").Unit("m").About("the wall plane").AtLeast(-kMaxDistanceM).AtMost(kMaxDistanceM)),
      Bind<P>(&P::target_z_m, Spec("target_z_m")
                                  .Unit("m")
                                  .About("height of the perching point")
                                  .AtLeast(-kMaxDistanceM)
                                  .AtMost(kMaxDistanceM)),
      Bind<P>(&P::mechanism_offset_m, Spec("mechanism_offset_m")
                                          .Unit("m")
                                          .About("pad distance ahead of the centre of mass at pitch pi/2")
                                          .AtLeast(0)
                                          .AtMost(kMaxOffsetM)),
      Bind<P>(&P::table_intervals, Spec("table_intervals")
                                       .About("tabulation resolution of the reference")
                                       .AtLeast(16)
                                       .AtMost(1000000, "1000000")),
  };
  return fields;
}

const std::vector<Field<SimulationOptions>>& SimulationFields() {
  using S = SimulationOptions;
  auto wall = [](S& s) -> double& { return s.solver.max_elapsed_seconds; };
  static const std::vector<Field<S>> fields = {
      Bind<S>(&S::max_time_s, Spec("max_time_s")
                                  .Unit("s")
                                  .About("simulated time limit: no contact by then is a timeout")
                                  .Above(0)
                                  .AtMost(1000)),
      Bind<S>(&S::floor_z_m, Spec("floor_z_m").Unit("m").About("a ground strike is z below this")),
      Bind<S>(&S::initial_rotors, Spec("initial_rotors").About("how the rotors spin at t = 0")),
      Bind<S>(&S::trace_interval_s, Spec("trace_interval_s")
                                        .Unit("s")
                                        .About("sampling of time series (perch simulate); <= max_time_s")
                                        .Above(0)
                                        .Words(kTraceIntervalConstraint)),
      Bind<S>(wall,
              Spec("max_wall_seconds")
                  .Unit("s")
                  .About("wall-clock limit of one run")
                  .AtLeast(0)
                  .AtMost(86400)
                  .Note("(0: no wall-clock limit)"),
              true),
      Nested<S>(Spec("solver").About("the CVODES settings (section simulation.solver)")),
  };
  return fields;
}

const std::vector<Field<SolverOptions>>& SolverFields() {
  using O = SolverOptions;
  static const std::vector<Field<O>> fields = {
      Bind<O>(&O::method, Spec("method").About("CVODES linear multistep method")),
      Bind<O>(&O::relative_tolerance, Spec("relative_tolerance").About("CVODES relative tolerance").Above(0).Below(1)),
      Bind<O>(&O::absolute_tolerance, Spec("absolute_tolerance").About("CVODES absolute tolerance").Above(0)),
      Bind<O>(&O::max_steps,
              Spec("max_steps").About("steps per run; exceeding it is an outcome").AtLeast(1).AtMost(1e8, "1e8")),
      Bind<O>(&O::max_order, Spec("max_order")
                                 .About("method order cap, 0 <= max_order <= 12 (adams) or 5 (bdf); 0: "
                                        "CVODE's default")),
      Bind<O>(&O::nonlinear_convergence_coefficient, Spec("nonlinear_convergence_coefficient")
                                                         .About("CVodeSetNonlinConvCoef")
                                                         .AtLeast(0)
                                                         .Below(1)
                                                         .Note("(0: CVODE's default 0.1)")),
      Bind<O>(&O::restart_at_plan_end, Spec("restart_at_plan_end").About("restart the integrator where the plan ends")),
      Bind<O>(&O::linear_solver, Spec("linear_solver").About("BDF only")),
      Bind<O>(&O::jacobian, Spec("jacobian").About("BDF only; analytic with linear_solver = klu")),
  };
  return fields;
}

const std::vector<Field<SuccessCriteria>>& SuccessFields() {
  using C = SuccessCriteria;
  static const std::vector<Field<C>> fields = {
      Bind<C>(
          &C::min_normal_speed_mps,
          Spec("min_normal_speed_mps").Unit("m/s").About("least speed into the wall; 0 <= it < max_normal_speed_mps")),
      Bind<C>(&C::max_normal_speed_mps,
              Spec("max_normal_speed_mps").Unit("m/s").About("greatest speed into the wall").Above(0)),
      Bind<C>(&C::max_tangential_speed_mps,
              Spec("max_tangential_speed_mps").Unit("m/s").About("greatest |W| at contact").Above(0)),
      Bind<C>(&C::pitch_tolerance_rad,
              Spec("pitch_tolerance_rad").Unit("rad").About("greatest |pitch - pi/2| at contact").Above(0)),
      Bind<C>(&C::max_pitch_rate_radps,
              Spec("max_pitch_rate_radps").Unit("rad/s").About("greatest |q| at contact").Above(0)),
      Bind<C>(&C::height_tolerance_m,
              Spec("height_tolerance_m").Unit("m").About("greatest |z - target_z_m| at contact").Above(0)),
      Bind<C>(&C::max_contact_time_s, Spec("max_contact_time_s").Unit("s").About("latest contact time").Above(0)),
  };
  return fields;
}

const std::vector<Field<FlightComputer>>& FlightComputerFields() {
  using F = FlightComputer;
  static const std::vector<Field<F>> fields = {
      Bind<F>(&F::rate_hz, Spec("rate_hz")
                               .Unit("Hz")
                               .About("controller rate; 0: continuous")
                               .AtLeast(0)
                               .AtMost(100000, "100000")
                               .Note("(0: continuous)")),
      Bind<F>(&F::pose_delay_s, Spec("pose_delay_s").Unit("s").About("age of the measured pose").AtLeast(0).AtMost(1)),
      Nested<F>(Spec("noise").About("standard deviations of the measurement noise "
                                    "(section flight_computer.noise)")),
  };
  return fields;
}

const std::vector<Field<FlightComputer>>& NoiseFields() {
  static const std::vector<Field<FlightComputer>> fields = [] {
    std::vector<Field<FlightComputer>> list;
    for (std::size_t i = 0; i < kSensorNoiseKeys.size(); ++i) {
      auto channel = [i](FlightComputer& f) -> double& { return f.noise_stddev[i]; };
      list.push_back(Bind<FlightComputer>(channel, Spec(kSensorNoiseKeys[i])
                                                       .About("standard deviation of the measured value")
                                                       .AtLeast(0)
                                                       .Words("a finite standard deviation >= 0")));
    }
    return list;
  }();
  return fields;
}

const std::vector<Field<MonteCarloSpec>>& MonteCarloFields() {
  using M = MonteCarloSpec;
  static const std::vector<Field<M>> fields = {
      Bind<M>(&M::samples,
              Spec("samples")
                  .About("number of samples")
                  .AtLeast(1)
                  .AtMost(static_cast<double>(std::int64_t{1} << 40), "2^40"),
              true),
      Bind<M>(&M::seed, Spec("seed").About("seed of every random draw").AtLeast(0), true),
      Bind<M>(&M::sampler, Spec("sampler").About("design of the unit points")),
      Nested<M>(Spec("perturbations")
                    .About("a distribution per perturbation target (a number, !Uniform {min, max}, "
                           "!Gaussian {mean, stddev}, !TruncatedGaussian {mean, stddev, min, max}, !Fixed "
                           "{value}); additive deltas unless scale: relative (fractions of the nominal value)")),
  };
  return fields;
}

const std::vector<Field<SweepSpec>>& SweepFields() {
  using W = SweepSpec;
  static const std::vector<Field<W>> fields = {
      Nested<W>(Spec("axes").About("1 or 2 swept targets (section sweep.axes[])")),
      Bind<W>(&W::inner_samples,
              Spec("inner_samples")
                  .About("samples of the other monte_carlo perturbations per grid point; "
                         "0: one run")
                  .AtLeast(0)
                  .AtMost(double{1 << 24}, "2^24"),
              true),
      Bind<W>(&W::refinement_levels,
              Spec("refinement_levels")
                  .About("adaptive levels; (points - 1) of each axis divisible by 2^it")
                  .AtLeast(0)
                  .AtMost(10),
              true),
      Bind<W>(
          &W::refine_halfwidth,
          Spec("refine_halfwidth").About("greatest Wilson 95 % half-width of a settled corner").Above(0).AtMost(0.5),
          true),
      Bind<W>(&W::seed_with_sensitivities,
              Spec("seed_with_sensitivities").About("also refine where the linearised boundary passes")),
  };
  return fields;
}

const std::vector<Field<SweepAxis>>& SweepAxisFields() {
  using A = SweepAxis;
  static const std::vector<Field<A>> fields = {
      Nested<A>(Spec("target").About("a perturbation target, e.g. u0_mps (an additive error), or a numeric option "
                                     "of one controller, e.g. controllers.Mod.position_gain_Npm (absolute values; "
                                     "only that variant changes)")),
      Bind<A>(&A::min, Spec("min").About("first grid value (in the target's unit)")),
      Bind<A>(&A::max, Spec("max").About("last grid value; > min")),
      Bind<A>(&A::points, Spec("points").About("grid points including both ends").AtLeast(2).AtMost(4097)),
  };
  return fields;
}

const std::vector<Field<GateSpec>>& GateFields() {
  using G = GateSpec;
  static const std::vector<Field<G>> fields = {
      Bind<G>(&G::significance,
              Spec("significance").About("one-sided level of the success-rate tests").Above(0).AtMost(0.5), true),
      Bind<G>(&G::max_success_rate_drop,
              Spec("max_success_rate_drop").About("a drop must also exceed this to count").AtLeast(0).Below(1), true),
      Bind<G>(&G::max_solver_failure_increase,
              Spec("max_solver_failure_increase").About("allowed rise in solver failures").AtLeast(0), true),
      Nested<G>(Spec("envelope_tolerances")
                    .About("{quantity: {qNN: tolerance, two_sided: false}}: how far a contact quantile may "
                           "get worse (toward its nearest success bound; two_sided: either way)")),
      Bind<G>(&G::reference, Spec("reference").About("A/B gating: the reference controller")),
      Bind<G>(&G::candidate, Spec("candidate").About("A/B gating: the candidate controller")),
  };
  return fields;
}

const std::vector<Field<AblationSpec>>& AblationFields() {
  using B = AblationSpec;
  static const std::vector<Field<B>> fields = {
      Bind<B>(&B::controller, Spec("controller").About("the controller variant perch ablate takes apart (its "
                                                       "--controller replaces it); empty: --controller is needed")),
      Bind<B>(&B::factorial, Spec("factorial").About("every combination of the modelling choices; false: one "
                                                     "choice changed at a time against the variant as configured")),
  };
  return fields;
}

const std::vector<Field<TuneSpec>>& TuneFields() {
  using T = TuneSpec;
  static const std::vector<Field<T>> fields = {
      Nested<T>(Spec("parameters")
                    .About("{option: {min, max, scale}}: the tuned numeric options of the controller entry "
                           "(section tune.parameters.*); empty: the type's defaults (gtc, mod: the four feedback "
                           "gains; tvlqr: the six state tolerances and thrust_deviation_N)")),
      Bind<T>(&T::relative_min,
              Spec("relative_min").About("a bound not given: this times the variant's value").Above(0), true),
      Bind<T>(&T::relative_max,
              Spec("relative_max").About("a bound not given: this times the variant's value; > relative_min").Above(0),
              true),
      Bind<T>(&T::training_samples,
              Spec("training_samples")
                  .About("samples every candidate runs (the same ones: common random numbers)")
                  .AtLeast(1)
                  .AtMost(double{1 << 24}, "2^24"),
              true),
      Bind<T>(&T::validation_samples,
              Spec("validation_samples")
                  .About("held-out samples the tuned and untuned variants run")
                  .AtLeast(1)
                  .AtMost(double{1 << 26}, "2^26"),
              true),
      Bind<T>(&T::seed, Spec("seed").About("seed of the training samples and of the optimiser's randomness")),
      Bind<T>(&T::validation_seed,
              Spec("validation_seed").About("seed of the held-out samples; != seed")),
      Bind<T>(&T::max_evaluations,
              Spec("max_evaluations")
                  .About("candidates evaluated in all, the initial point included")
                  .AtLeast(2)
                  .AtMost(1000000, "1000000"),
              true),
      Bind<T>(&T::algorithm, Spec("algorithm").About("NLopt pipeline: global stage + local polish")),
      Bind<T>(&T::global_fraction,
              Spec("global_fraction").About("share of max_evaluations given to the global stage").AtLeast(0).AtMost(1),
              true),
      Bind<T>(&T::temperature,
              Spec("temperature").About("of the surrogate's logistic, in normalised margin").Above(0).AtMost(100),
              true),
      Bind<T>(&T::no_contact_margin,
              Spec("no_contact_margin")
                  .About("the normalised margin given to a run without contact")
                  .AtLeast(-100)
                  .AtMost(0),
              true),
      Bind<T>(&T::margin_scale,
              Spec("margin_scale").About("divisor of each margin: envelope (its half-width) or none")),
  };
  return fields;
}

const std::vector<Field<TuneParameter>>& TuneParameterFields() {
  using P = TuneParameter;
  static const std::vector<Field<P>> fields = {
      Bind<P>(&P::min, Spec("min").About("lower bound; 0: tune.relative_min x the variant's value").AtLeast(0), true),
      Bind<P>(&P::max, Spec("max").About("upper bound; 0: tune.relative_max x the variant's value").AtLeast(0), true),
      Bind<P>(&P::scale, Spec("scale").About("search scale: log (bounds > 0) or linear")),
  };
  return fields;
}

template <typename S>
SectionSpec Describe(std::string path, std::string description, const std::vector<Field<S>>& fields) {
  SectionSpec section{std::move(path), std::move(description), {}};
  for (const Field<S>& field : fields) section.fields.push_back(field.spec);
  return section;
}

void ReadVehicle(ConfigMap map, VehicleParams* v) {
  ReadFields(map, VehicleFields(), v);
  map.RejectUnknownKeys();
  std::string error;
  RequireValid(map, v->IsValid(&error), error);
}

void ReadPlan(ConfigMap map, PlanOptions* p) {
  ReadFields(map, PlanFields(), p);
  map.RejectUnknownKeys();
  std::string error;
  RequireValid(map, p->IsValid(&error), error);
}

void ReadSolver(ConfigMap solver, SolverOptions* s) {
  ReadFields(solver, SolverFields(), s);
  solver.RejectUnknownKeys();
  std::string error;
  RequireValid(solver, s->IsValid(&error), error);
}

void ReadSimulation(ConfigMap map, SimulationOptions* s) {
  ReadFields(map, SimulationFields(), s, {{"solver", [&] { ReadSolver(map.Child("solver"), &s->solver); }}});
  map.RejectUnknownKeys();
  std::string error;
  RequireValid(map, s->IsValid(&error), error);
}

void ReadSuccess(ConfigMap map, SuccessCriteria* c) {
  ReadFields(map, SuccessFields(), c);
  map.RejectUnknownKeys();
  std::string error;
  RequireValid(map, c->IsValid(&error), error);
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
  std::string error;
  if (!computer->IsValid(&error, map.path())) {
    const std::string path = error.substr(0, error.find(" = "));
    const std::string key = path.substr(path.rfind('.') + 1);
    (path.find(".noise.") != std::string::npos ? *noise : map).Fail(key, error);
  }
}

// One entry of `controllers:` (`names`: the entries' names so far). Its initial rotor speeds are set
// by the caller (SetInitialRotors), once the simulation section is known.
ControllerSpec ReadControllerEntry(ConfigMap& entry, const ControllerContext& context,
                                   const FlightComputer& default_computer, std::set<std::string>* names) {
  ControllerSpec spec;
  entry.Read("name", &spec.name);
  entry.Read("type", &spec.type);
  if (spec.name.empty()) entry.Fail("name", entry.KeyPath("name") + " is missing or empty. Expected a name");
  if (spec.type.empty()) entry.Fail("type", entry.KeyPath("type") + " is missing or empty. Expected a controller type");
  RequireName(entry, "name", entry.KeyPath("name"), spec.name);
  RequireNewName(entry, "name", "controller", spec.name, names);
  // An entry's own flight_computer replaces the study's whole; either way the entry's resolved
  // form records the one it runs on (so the gate's per-controller hash sees it).
  spec.flight_computer = entry.Has("flight_computer") ? FlightComputer{} : default_computer;
  ReadFlightComputer(entry.Child("flight_computer"), &spec.flight_computer);
  // Every type has a mixer (controllers/mixer.h): read here, so no factory can forget it.
  entry.ReadEnum("mixer", &spec.mixer);
  // An entry's own initial_rotors (the ablation's variants) replaces simulation.initial_rotors; read
  // only when given, so an entry without it resolves as before (the study's value is recorded there).
  if (entry.Has("initial_rotors")) {
    InitialRotors rotors = InitialRotors::kPlan;
    entry.ReadEnum("initial_rotors", &rotors);
    spec.initial_rotors = rotors;
  }
  spec.controller = MakeController(spec.type, context, entry);
  return spec;
}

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
  const ControllerContext context{nominal, &plan};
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

Perturbation ReadPerturbationValues(ConfigMap& map) {
  Perturbation p{};
  for (std::size_t i = 0; i < kPerturbationCount; ++i) {
    map.Read(ToString(static_cast<PerturbationTarget>(i)), &p[i]);
  }
  return p;
}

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
    std::string error;
    if (!CheckPerturbationIsPhysical(vehicle, c.perturbation, &error)) entry.Fail("name", "case " + c.name + ": " + error);
    entry.RejectUnknownKeys();
    cases.push_back(c);
  }
  return cases;
}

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
  std::string error;
  if (!d.IsValid(&error)) parent.Fail(key, parent.KeyPath(key) + ": " + error);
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
  std::string error;
  if (!absolute.IsValid(&error)) {
    perturbations.Fail(key, perturbations.KeyPath(key) + " (relative, times the nominal " + FormatDouble(*nominal) +
                                "): " + error);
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
    std::string error;
    const std::string shown = spec.scale == DispersionScale::kRelative
                                  ? perturbations.KeyPath(key) + " (scale: relative, times the nominal " +
                                        FormatDouble(spec.nominal) + ")"
                                  : perturbations.KeyPath(key);
    if (!CheckDispersionIsPhysicalSomewhere(vehicle, target, spec.distribution, shown, &error)) {
      perturbations.Fail(key, error);
    }
    mc->perturbations.push_back(spec);
  }
  perturbations.RejectUnknownKeys();
}

MonteCarloSpec ReadMonteCarlo(ConfigMap map, const VehicleParams& vehicle) {
  MonteCarloSpec mc;
  ReadFields(map, MonteCarloFields(), &mc,
             {{"perturbations", [&] { ReadPerturbations(map.Child("perturbations"), vehicle, &mc); }}});
  map.RejectUnknownKeys();
  return mc;
}

// Controller entry `entry` (its resolved form) built again with `options` (key, value as YAML text)
// replacing its own, as ReadControllers builds an entry, with its initial rotor speeds. `path`
// names the entry in messages. Throws ConfigError.
ControllerSpec RebuildEntry(const Study& study, const YAML::Node& entry,
                            const std::vector<std::pair<std::string, std::string>>& options, const std::string& path) {
  YAML::Node copy = YAML::Clone(entry);
  for (const auto& [key, value] : options) copy[key] = value;
  YAML::Node resolved(YAML::NodeType::Map);
  ConfigMap map(copy, path, std::make_shared<const std::string>(study.source), resolved);
  std::set<std::string> names;
  ControllerSpec spec = ReadControllerEntry(map, ControllerContext{study.vehicle, &study.plan}, study.flight_computer, &names);
  SetInitialRotors(study, &spec);
  return spec;
}

// The numeric options of a resolved controller entry (name and type aside), as a message lists them.
std::string NumericOptions(const YAML::Node& entry) {
  std::string list;
  for (const auto& item : entry) {
    const std::string key = item.first.Scalar();
    double value = 0.0;
    std::string why;
    if (key == "name" || key == "type" || !item.second.IsScalar() || !ParseNumber(item.second.Scalar(), &value, &why)) {
      continue;
    }
    list += (list.empty() ? "" : ", ") + key;
  }
  return list;
}

// What an axis over a controller option is checked against: the controllers read so far and their
// resolved entries.
struct AxisContext {
  const Study& study;
  YAML::Node controllers;  // the resolved `controllers:` sequence
};

// `target: controllers.<name>.<option>`: the variant must exist and the option be one of its numeric
// options (its value as configured is kept, the point a gain map marks).
void ReadControllerAxisTarget(ConfigMap& entry, const std::string& target, const AxisContext& context, SweepAxis* axis) {
  const std::string rest = target.substr(std::string("controllers.").size());
  const std::size_t dot = rest.rfind('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == rest.size()) {
    entry.Fail("target", entry.KeyPath("target") + " = " + target +
                             ". Violated constraint: controllers.<controller name>.<option>, e.g. "
                             "controllers.Mod.position_gain_Npm");
  }
  axis->controller = rest.substr(0, dot);
  axis->option = rest.substr(dot + 1);
  const int k = context.study.FindController(axis->controller);
  if (k < 0) {
    std::string known;
    for (const ControllerSpec& c : context.study.controllers) known += (known.empty() ? "" : ", ") + c.name;
    entry.Fail("target", entry.KeyPath("target") + " = " + target + ". Violated constraint: " + axis->controller +
                             " is one of the study's controllers (" + known + ")");
  }
  const YAML::Node resolved = context.controllers[static_cast<std::size_t>(k)];
  const YAML::Node value = resolved[axis->option];
  std::string why;
  if (axis->option == "name" || axis->option == "type" || !value || !value.IsScalar() ||
      !ParseNumber(value.Scalar(), &axis->configured_value, &why)) {
    entry.Fail("target", entry.KeyPath("target") + " = " + target + ". Violated constraint: " + axis->option +
                             " is a numeric option of " + axis->controller + " (" + NumericOptions(resolved) + ")");
  }
}

// Every grid value of a controller-option axis must build the controller (a gain >= 0, an integer
// where the option is one): refused here, at load time, rather than mid-sweep.
void RequireBuildableAxisValues(ConfigMap& entry, const SweepAxis& axis, const AxisContext& context) {
  const int k = context.study.FindController(axis.controller);
  const YAML::Node resolved = context.controllers[static_cast<std::size_t>(k)];
  for (int i = 0; i < axis.points; ++i) {
    const std::string value = FormatDouble(axis.Value(i));
    try {
      RebuildEntry(context.study, resolved, {{axis.option, value}}, "controllers." + axis.controller);
    } catch (const ConfigError& e) {
      entry.Fail("target", entry.KeyPath("target") + " = " + axis.TargetName() + " at grid value " + value +
                               " (point " + std::to_string(i) + "): the controller refuses it: " + e.what());
    }
  }
}

// One entry of `sweep.axes`; `earlier` are the entries before it.
SweepAxis ReadSweepAxis(ConfigMap& entry, const std::vector<SweepAxis>& earlier, const AxisContext& context) {
  SweepAxis axis;
  auto read_target = [&] {
    std::string target;
    entry.Read("target", &target);
    if (target.starts_with("controllers.")) {
      ReadControllerAxisTarget(entry, target, context, &axis);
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
    if (axis.sets_controller_option()) RequireBuildableAxisValues(entry, axis, context);
  };
  ReadFields(entry, SweepAxisFields(), &axis, {{"target", read_target}, {"points", check_grid}});
  entry.RejectUnknownKeys();
  return axis;
}

void ReadSweepAxes(ConfigMap& map, const AxisContext& context, SweepSpec* sweep) {
  if (!map.Has("axes")) map.Fail("axes", map.KeyPath("axes") + " is missing. Expected 1 or 2 axes such as "
                                        "[{target: u0_mps, min: -0.2, max: 0.2, points: 17}]");
  std::vector<ConfigMap> axes = map.ChildList("axes");
  if (axes.empty() || axes.size() > 2) {
    map.Fail("axes", map.KeyPath("axes") + " has " + std::to_string(axes.size()) +
                         " entries. Violated constraint: 1 or 2 axes");
  }
  for (ConfigMap& entry : axes) sweep->axes.push_back(ReadSweepAxis(entry, sweep->axes, context));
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

// `sweep:` (engine/sweep_spec.h). Checked against the monte_carlo section it draws inner samples from.
// A grid axis none of whose points leaves a physical plant is refused, as such a dispersion is.
void RequirePhysicalAxes(ConfigMap& map, const SweepSpec& sweep, const VehicleParams& vehicle) {
  for (std::size_t i = 0; i < sweep.axes.size(); ++i) {
    const SweepAxis& a = sweep.axes[i];
    if (a.sets_controller_option()) continue;  // not a perturbation: the plant stays nominal
    std::string error;
    if (!CheckDispersionIsPhysicalSomewhere(vehicle, a.target, Distribution::Uniform(a.min, a.max),
                                            map.KeyPath("axes") + "[" + std::to_string(i) + "] (" +
                                                ToString(a.target) + " over [min, max])",
                                            &error)) {
      map.Fail("axes", error);
    }
  }
}

SweepSpec ReadSweep(ConfigMap map, const MonteCarloSpec& mc, const VehicleParams& vehicle, const AxisContext& context) {
  SweepSpec sweep;
  ReadFields(map, SweepFields(), &sweep,
             {{"axes", [&] { ReadSweepAxes(map, context, &sweep); RequirePhysicalAxes(map, sweep, vehicle); }},
              {"inner_samples", [&] { RequireInnerDesign(map, sweep, mc); }},
              {"refinement_levels", [&] { RequireRefinableAxes(map, sweep); }}});
  map.RejectUnknownKeys();
  return sweep;
}

// Case rows from CSV: a header `name,<target>,<target>...` (targets as in perturbation.h), then one
// case per line. Lines starting with # are comments. *content_hash: the file's ConfigHash, which
// a resume compares (reports/files/run_folder.h, RunIdentity).
std::vector<Case> ReadCasesCsv(const std::string& path, const std::string& shown_path, std::string* content_hash) {
  std::string bytes;
  if (const FileRead read = ReadFile(path, kDataFileLimitBytes, &bytes); read != FileRead::kOk) {
    throw ConfigError(read == FileRead::kCannotOpen ? shown_path + ": cannot open the cases file for reading"
                                                    : FileReadMessage(read, shown_path, kDataFileLimitBytes));
  }
  *content_hash = ConfigHash(bytes);
  std::istringstream in(std::move(bytes));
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
        if (!FromString(fields[i], &t)) throw ConfigError(where + "unknown perturbation column " + ShowName(fields[i]));
        if (std::find(columns.begin(), columns.end(), t) != columns.end()) {
          throw ConfigError(where + "column " + fields[i] + " is given twice. Expected each target at most once");
        }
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
    const std::string violation = NameViolation(c.name);
    if (!violation.empty()) throw ConfigError(where + "name = " + ShowName(c.name) + ". Violated constraint: " + violation);
    c.perturbation.fill(0.0);
    for (std::size_t i = 0; i < columns.size(); ++i) {
      const std::string& text = fields[i + 1];
      double value = 0.0;
      std::string why;  // the YAML values' parser (engine/core/format.h): 1e-400 underflows here too
      if (!ParseNumber(text, &value, &why)) {
        throw ConfigError(where + ToString(columns[i]) + " = " + ShowName(text) + ". " +
                          (why == "Expected a number" ? "Expected a finite number" : why));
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

// `gate:` (engine/gate_spec.h), checked against the names of the study's controller variants for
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

// `gate:` (engine/gate_spec.h), checked against the names of the study's controller variants.
void ReadGate(ConfigMap map, const std::vector<std::string>& controller_names, GateSpec* gate) {
  ReadFields(map, GateFields(), gate,
             {{"envelope_tolerances", [&] { ReadEnvelopeTolerances(map.Child("envelope_tolerances"), gate); }}});
  RequireAbPair(map, controller_names, *gate);
  map.RejectUnknownKeys();
}

// `ablation:` (engine/ablation_spec.h); its controller must be one of the study's.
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

// `tune:` (engine/tune_spec.h). Which controller is tuned is perch tune's --controller; whether each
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

Study ReadStudy(const YAML::Node& document, const std::string& source, const StudyOverrides& overrides) {
  // An empty file, one of comments only, or `~`: nothing that says it is a study.
  if (!document || document.IsNull()) {
    throw ConfigError(source + ":1: the study is empty (no YAML map, or a null document). Expected a map of keys "
                               "such as name, vehicle, plan, monte_carlo");
  }
  auto file = std::make_shared<const std::string>(source);
  YAML::Node resolved(YAML::NodeType::Map);
  ConfigMap root(document, "", file, resolved);
  Study study;
  study.source = source;
  root.Read("name", &study.name);
  // The name is a folder name under perch-out/: one plain path component, of the plainest characters.
  RequireName(root, "name", "name", study.name);
  if (study.name.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_.-") !=
      std::string::npos) {
    root.Fail("name", "name = " + ShowName(study.name) + ". Violated constraint: letters, digits, '_', '.', '-' only "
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
  RequireStartAboveFloor(root, study);
  ReadFlightComputer(root.Child("flight_computer"), &study.flight_computer);
  study.controllers = ReadControllers(root, study.vehicle, study.plan, study.flight_computer);
  std::set<std::string> case_names;
  study.cases = ReadCases(root, study.vehicle, &case_names);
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
    std::string content_hash;
    std::vector<Case> file_cases;
    try {
      file_cases = ReadCasesCsv(path.string(), cases_file, &content_hash);
    } catch (const ConfigError& e) {
      root.Fail("cases_file", e.what());  // the study's line, then the file's
    }
    study.input_files.push_back({"cases_file", cases_file, path.string(), content_hash});
    for (Case& c : file_cases) {
      if (!case_names.insert(c.name).second) {
        root.Fail("cases_file", "case name " + c.name + " in " + cases_file + " is used twice");
      }
      std::string error;
      if (!CheckPerturbationIsPhysical(study.vehicle, c.perturbation, &error)) {
        root.Fail("cases_file", "case " + c.name + " in " + cases_file + ": " + error);
      }
      study.cases.push_back(c);
      // The resolved study holds the file's cases inline: it must load beside a run's results,
      // where the file is not (perch replay RUN_DIR, perch merge, the report).
      YAML::Node entry(YAML::NodeType::Map);
      entry["name"] = c.name;
      for (std::size_t t = 0; t < kPerturbationCount; ++t) {
        entry[ToString(static_cast<PerturbationTarget>(t))] = FormatDouble(c.perturbation[t]);
      }
      resolved["cases"].push_back(entry);
    }
    resolved["cases_file"] = "";
  }
  study.monte_carlo = ReadMonteCarlo(root.Child("monte_carlo"), study.vehicle);
  if (root.Has("sweep")) {
    study.sweep = ReadSweep(root.Child("sweep"), study.monte_carlo, study.vehicle,
                            AxisContext{study, root.resolved()["controllers"]});
  }
  RequireDragForWind(root, study);
  if (root.Has("gate")) {
    std::vector<std::string> controller_names;
    for (const ControllerSpec& c : study.controllers) controller_names.push_back(c.name);
    ReadGate(root.Child("gate"), controller_names, &study.gate);
  }
  if (root.Has("ablation")) ReadAblation(root.Child("ablation"), study, &study.ablation);
  if (root.Has("tune")) study.tune = ReadTune(root.Child("tune"));
  study.gate.bounds = {study.success.min_normal_speed_mps, study.success.max_normal_speed_mps,
                       study.plan_options.target_z_m};
  root.RejectUnknownKeys();
  if (overrides.samples >= 0) {
    if (overrides.samples < 1) throw ConfigError("--samples = 0. Violated constraint: samples >= 1");
    study.monte_carlo.samples = overrides.samples;
    resolved["monte_carlo"]["samples"] = overrides.samples;
  }
  if (overrides.seed) {
    study.monte_carlo.seed = *overrides.seed;
    resolved["monte_carlo"]["seed"] = *overrides.seed;
  }
  // Latin hypercube keeps one permutation of all samples per dimension, indexed in 32 bits
  // (engine/sampling/sampler.h): checked here, after --samples, so it fails at load time, not mid-run.
  if (study.monte_carlo.sampler == SamplerKind::kLatinHypercube && study.has_monte_carlo_perturbations() &&
      study.monte_carlo.samples >= (std::int64_t{1} << 32)) {
    root.Fail("monte_carlo", "monte_carlo.samples = " + std::to_string(study.monte_carlo.samples) +
                                 ". Violated constraint: samples < 2^32 with sampler latin_hypercube");
  }
  RequireLatinHypercubeMemory(root, study.monte_carlo);

  for (ControllerSpec& spec : study.controllers) SetInitialRotors(study, &spec);
  YAML::Emitter out;
  out << resolved;
  study.resolved_yaml = std::string(out.c_str()) + "\n";
  return study;
}

}  // namespace

std::string FieldSpec::Constraint() const {
  if (!constraint_words.empty()) return constraint_words;
  auto number = [](const FieldBound& b) { return b.text.empty() ? FormatDouble(b.value) : b.text; };
  std::string text;
  if (lower.present && upper.present) {
    text = number(lower) + (lower.inclusive ? " <= " : " < ") + key + (upper.inclusive ? " <= " : " < ") +
           number(upper);
  } else if (lower.present) {
    text = key + (lower.inclusive ? " >= " : " > ") + number(lower);
  } else if (upper.present) {
    text = key + (upper.inclusive ? " <= " : " < ") + number(upper);
  }
  return note.empty() ? text : text + " " + note;
}

const std::vector<SectionSpec>& StudySections() {
  static const std::vector<SectionSpec> sections = {
      Describe("vehicle", "the nominal vehicle (engine/core/vehicle.h)", VehicleFields()),
      Describe("plan", "the open-loop perching plan (engine/core/plan.h)", PlanFields()),
      Describe("simulation", "the closed-loop simulation", SimulationFields()),
      Describe("simulation.solver", "CVODES", SolverFields()),
      Describe("success", "the success envelope at contact (engine/success.h)", SuccessFields()),
      Describe("flight_computer", "how the controllers run; a controller entry's own replaces it whole",
               FlightComputerFields()),
      Describe("flight_computer.noise", "measurement noise", NoiseFields()),
      Describe("monte_carlo", "the sample design", MonteCarloFields()),
      Describe("sweep", "a grid over one or two perturbation targets (engine/sweep_spec.h)", SweepFields()),
      Describe("sweep.axes[]", "one swept target", SweepAxisFields()),
      Describe("gate", "how perch gate judges a controller change (engine/gate_spec.h)", GateFields()),
      Describe("ablation", "which modelling choices perch ablate changes (engine/ablation_spec.h)", AblationFields()),
      Describe("tune", "what perch tune tunes, on which samples, how (engine/tune_spec.h)", TuneFields()),
      Describe("tune.parameters.*", "one tuned option of the controller entry", TuneParameterFields()),
  };
  return sections;
}

namespace {

std::vector<FieldSpec> PerturbationTargetFields() {
  std::vector<FieldSpec> fields;
  for (std::size_t i = 0; i < kPerturbationCount; ++i) {
    const auto target = static_cast<PerturbationTarget>(i);
    FieldSpec field;
    field.key = ToString(target);
    field.default_value = "0";
    field.description = IsVehicleParameter(target) ? "dispersion of the plant parameter (added to its nominal value)"
                        : IsWindParameter(target) ? "the air (acts through drag_coefficient_Nspm)"
                                                  : "error added to the planned initial state";
    fields.push_back(field);
  }
  return fields;
}

// "k >= 0", "k > 0", "10 <= k <= 100000" as bounds; anything else stays words.
void ParseConstraint(const std::string& constraint, FieldSpec* field) {
  std::istringstream in(constraint);
  std::vector<std::string> words;
  for (std::string word; in >> word;) words.push_back(word);
  auto bound = [](const std::string& op, const std::string& number, FieldBound* b) {
    double value = 0.0;
    std::string why;
    if (!ParseNumber(number, &value, &why)) return false;
    *b = {true, value, op.size() == 2, ""};
    return true;
  };
  const std::string& key = field->key;
  if (words.size() == 3 && words[0] == key && (words[1] == ">=" || words[1] == ">") &&
      bound(words[1], words[2], &field->lower)) {
    return;
  }
  if (words.size() == 3 && words[0] == key && (words[1] == "<=" || words[1] == "<") &&
      bound(words[1], words[2], &field->upper)) {
    return;
  }
  if (words.size() == 5 && words[2] == key && (words[1] == "<=" || words[1] == "<") &&
      (words[3] == "<=" || words[3] == "<") && bound(words[1], words[0], &field->lower) &&
      bound(words[3], words[4], &field->upper)) {
    return;
  }
  field->constraint_words = field->constraint_words.empty() ? constraint : field->constraint_words + "; " + constraint;
}

FieldSpec FieldOfRecord(const ReadRecord& record) {
  FieldSpec field;
  field.key = record.key;
  if (!FromString(record.type, &field.type)) throw std::logic_error("unknown read type " + record.type);
  field.default_value = record.default_text;
  field.allowed = record.allowed;
  for (const std::string& constraint : record.constraints) ParseConstraint(constraint, &field);
  return field;
}

// Each registered type's factory, run on an empty entry with the default vehicle and plan, logs the
// options it reads: the type's options are whatever its code reads, never a list kept beside it.
std::vector<ControllerTypeSpec> ControllerTypeSpecs() {
  const VehicleParams vehicle;
  Plan plan;
  std::string error;
  if (!Plan::Build(vehicle, PlanOptions{}, &plan, &error)) throw std::logic_error("default plan: " + error);
  std::vector<ControllerTypeSpec> types;
  for (const std::string& type : RegisteredControllerTypes()) {
    std::vector<ReadRecord> log;
    ConfigMap options(YAML::Node(YAML::NodeType::Map), "controllers[]",
                      std::make_shared<const std::string>("<controller " + type + ">"), YAML::Node(YAML::NodeType::Map));
    options.LogReadsTo(&log);
    try {
      MakeController(type, ControllerContext{vehicle, &plan}, options);
    } catch (const ConfigError& e) {
      throw std::logic_error("controller type " + type + " refuses its defaults: " + e.what());
    }
    ControllerTypeSpec spec{type, {}};
    for (const ReadRecord& record : log) spec.options.push_back(FieldOfRecord(record));
    types.push_back(std::move(spec));
  }
  return types;
}

std::vector<FieldSpec> ControllerEntryFields() {
  auto text = [](std::string key, std::string about) {
    FieldSpec f;
    f.key = std::move(key);
    f.type = FieldType::kText;
    f.description = std::move(about);
    return f;
  };
  FieldSpec type = text("type", "the controller type (its options follow from it)");
  type.type = FieldType::kEnum;
  type.allowed = RegisteredControllerTypes();
  FieldSpec mixer = text("mixer", "how a thrust and moment command becomes four rotor speeds (controllers/mixer.h)");
  mixer.type = FieldType::kEnum;
  mixer.allowed = EnumNames<MixerKind>();
  mixer.default_value = ToString(ControllerSpec{}.mixer);
  FieldSpec computer = text("flight_computer", "this entry's own flight computer, replacing the study's whole");
  computer.type = FieldType::kSection;
  return {text("name", "the name reported (GTC); unique, a plain file name"), type, computer, mixer};
}

std::vector<FieldSpec> RootFields() {
  FieldSpec name;
  name.key = "name";
  name.type = FieldType::kText;
  name.default_value = Study{}.name;
  name.description = "the study's name, which names its output folder perch-out/<name>";
  FieldSpec controllers;
  controllers.key = "controllers";
  controllers.type = FieldType::kSection;
  controllers.description = "the controller variants compared (default: GTC and Mod with their default gains)";
  FieldSpec cases;
  cases.key = "cases";
  cases.type = FieldType::kSection;
  cases.description = "explicit cases: a name and fixed perturbation values";
  FieldSpec cases_file;
  cases_file.key = "cases_file";
  cases_file.type = FieldType::kText;
  cases_file.description = "a CSV of more cases (header name,<target>,...), relative to the study file";
  return {name, controllers, cases, cases_file};
}

std::vector<LoaderOnlyRule> LoaderOnlyRules() {
  return {
      {"yaml", "One YAML document per file; no repeated key; a YAML tag only on a distribution; no NUL or other "
               "control character; integers within 64 bits; numbers finite and not underflowing (1e-400)."},
      {"names", "Study, controller and case names are plain file names (at most 100 bytes; no slash, backslash, "
                "comma, quote or control character; not . or ..), a study name of letters, digits, _ . - only; "
                "controller names and case names unique."},
      {"tags", "A map in a distribution position carries its tag (!Uniform {min, max}) or a distribution: key. "
               "The schema also accepts the bare parameters, because editors that drop custom tags "
               "(yaml-language-server) check only the map under the tag."},
      {"distribution", "A distribution's min < max (and max - min finite), and a truncated normal keeps a "
                       "probability mass >= 1e-12 inside [min, max]."},
      {"relative", "scale: relative only on a plant parameter (mass_kg ... drag_coefficient_Nspm) whose nominal "
                   "value is > 0."},
      {"plant", "A dispersion or sweep axis must leave a physical plant that can hover for some of its values "
                "(perch validate warns about the share that does not); a case's plant must be physical and hover; "
                "the nominal vehicle must be able to fly the plan."},
      {"wind", "A wind or gust needs drag_coefficient_Nspm > 0 (in monte_carlo.perturbations, or in the case)."},
      {"plan", "The plan starts above simulation.floor_z_m; the speed that speed_specification names is > 0; "
               "success.min_normal_speed_mps < max_normal_speed_mps; simulation.trace_interval_s <= max_time_s; "
               "solver.max_order within the method's (12 adams, 5 bdf); a flight computer's pose delay needs a "
               "rate."},
      {"sweep", "sweep.axes: 1 or 2, each target once, max > min, (points - 1) divisible by 2^refinement_levels; "
                "inner_samples > 0 needs a random perturbation besides the swept targets. A target "
                "controllers.NAME.OPTION names one of the study's controllers and a numeric option of it, and "
                "every grid value must be one that controller accepts."},
      {"ablation", "ablation.controller names one of the study's controllers."},
      {"tune", "tune.validation_seed != tune.seed; relative_max > relative_min; a parameter's max > min; "
               "which parameters the variant has is checked by perch tune."},
      {"gate", "gate.reference and gate.candidate: both or neither, two different controllers of the study; an "
               "envelope tolerance names at least one quantile."},
      {"samples", "With sampler latin_hypercube: samples < 2^32 and at most 4 GiB of permutations."},
      {"files", "cases_file names a readable CSV whose header and rows follow the case rules."},
  };
}

}  // namespace

const StudyFormatSpec& StudyFormat() {
  static const StudyFormatSpec format = [] {
    StudyFormatSpec f;
    f.root = RootFields();
    f.sections = StudySections();
    f.perturbation_targets = PerturbationTargetFields();
    f.controller_entry = ControllerEntryFields();
    f.controller_types = ControllerTypeSpecs();
    f.envelope_quantities = GateEnvelopeQuantities();
    f.loader_only_rules = LoaderOnlyRules();
    return f;
  }();
  return format;
}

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

bool LoadDerivedStudy(const Study& base, const StudyDerivation& derivation, Study* study, std::string* error) {
  YAML::Node doc = YAML::Load(base.resolved_yaml);
  for (const std::string& key : derivation.drop_sections) doc.remove(key);
  if (!derivation.controller_copies.empty()) {
    YAML::Node copies(YAML::NodeType::Sequence);
    for (const StudyDerivation::ControllerCopy& c : derivation.controller_copies) {
      YAML::Node copy;
      bool found = false;
      for (const YAML::Node& entry : doc["controllers"]) {
        if (found || entry["name"].Scalar() != c.from) continue;
        copy = YAML::Clone(entry);  // a fresh node: assigning into `entry` would write into the tree
        found = true;
      }
      if (!found) {
        *error = base.source + ": no controller " + c.from + " to copy";
        return false;
      }
      copy["name"] = c.name;
      for (const auto& [key, value] : c.options) copy[key] = value;
      copies.push_back(copy);
    }
    doc["controllers"] = copies;
  }
  if (!derivation.name.empty()) doc["name"] = derivation.name;
  if (derivation.record_tune && !doc["tune"]) doc["tune"] = YAML::Node(YAML::NodeType::Map);
  for (const StudyDerivation::Option& option : derivation.options) {
    for (YAML::Node entry : doc["controllers"]) {
      if (entry["name"].Scalar() == option.controller) entry[option.key] = FormatDouble(option.value);
    }
  }
  if (!derivation.keep_controllers.empty()) {
    YAML::Node kept(YAML::NodeType::Sequence);
    for (const YAML::Node& entry : doc["controllers"]) {
      const auto& keep = derivation.keep_controllers;
      if (std::find(keep.begin(), keep.end(), entry["name"].Scalar()) != keep.end()) kept.push_back(entry);
    }
    doc["controllers"] = kept;
  }
  for (const StudyDerivation::Controller& c : derivation.extra_controllers) {
    YAML::Node entry(YAML::NodeType::Map);
    entry["name"] = c.name;
    entry["type"] = c.type;
    for (const auto& [key, value] : c.options) entry[key] = value;
    doc["controllers"].push_back(entry);
  }
  if (!derivation.cases.empty()) {
    YAML::Node cases(YAML::NodeType::Sequence);
    for (const StudyDerivation::CaseEntry& c : derivation.cases) {
      YAML::Node entry(YAML::NodeType::Map);
      entry["name"] = c.name;
      for (const auto& [key, value] : c.perturbation) {
        if (value != 0.0) entry[key] = FormatDouble(value);
      }
      cases.push_back(entry);
    }
    doc["cases"] = cases;
  }
  YAML::Emitter out;
  out << doc;
  return LoadStudyFromText(out.c_str(), base.source + derivation.source_suffix, study, error);
}

std::vector<std::pair<std::string, std::string>> ResolvedControllerOptions(const Study& study, std::size_t index) {
  std::vector<std::pair<std::string, std::string>> options;
  const YAML::Node doc = YAML::Load(study.resolved_yaml);
  for (const auto& item : doc["controllers"][index]) {
    if (item.second.IsScalar()) options.emplace_back(item.first.Scalar(), item.second.Scalar());
  }
  return options;
}

std::vector<std::pair<std::string, double>> ControllerNumericOptions(const Study& study, std::size_t controller_index) {
  std::vector<std::pair<std::string, double>> options;
  const YAML::Node controllers = YAML::Load(study.resolved_yaml)["controllers"];
  if (!controllers.IsSequence() || controller_index >= controllers.size()) return options;
  for (const auto& entry : controllers[controller_index]) {
    double value = 0.0;
    std::string why;
    if (entry.second.IsScalar() && ParseNumber(entry.second.Scalar(), &value, &why)) {
      options.emplace_back(entry.first.Scalar(), value);
    }
  }
  return options;
}

bool RebuildController(const Study& study, std::size_t index,
                       const std::vector<std::vector<std::pair<std::string, std::string>>>& option_sets,
                       std::vector<ControllerSpec>* specs, std::string* error) {
  try {
    const YAML::Node doc = YAML::Load(study.resolved_yaml);
    const YAML::Node entry = doc["controllers"][index];
    if (!entry || !entry.IsMap()) {
      *error = study.source + ": the resolved study has no controller entry " + std::to_string(index);
      return false;
    }
    specs->clear();
    for (const auto& options : option_sets) {
      specs->push_back(RebuildEntry(study, entry, options, "controllers." + study.controllers.at(index).name));
    }
    return true;
  } catch (const ConfigError& e) {
    *error = e.what();
    return false;
  } catch (const YAML::Exception& e) {
    *error = study.source + ": the resolved study does not parse: " + e.what();
    return false;
  }
}

bool LoadStudyFromFile(const std::string& path, Study* study, std::string* error, const StudyOverrides& overrides) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {  // it opens, and reads as an empty study
    *error = path + ": is a directory. Expected a study YAML file";
    return false;
  }
  std::string text;
  const FileRead read = ReadFile(path, kStudyFileLimitBytes, &text);
  if (read != FileRead::kOk) {
    *error = read == FileRead::kCannotOpen ? path + ": cannot open the study file for reading"
                                           : FileReadMessage(read, path, kStudyFileLimitBytes);
    return false;
  }
  return LoadStudyFromText(text, path, study, error, overrides);
}

}  // namespace perch
