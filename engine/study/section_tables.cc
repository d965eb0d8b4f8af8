#include "engine/study/section_tables.h"

#include <cstdint>

#include "controllers/registry.h"
#include "engine/sampling/sampler.h"

namespace perch {

const std::vector<Field<VehicleParams>>& VehicleFields() {
  using V = VehicleParams;
  static const std::vector<Field<V>> fields = {
      // The plausibility warnings (engine/study/plausibility.h) are named in the descriptions.
      Bind<V>(&V::mass_kg, Spec("mass_kg").Unit("kg").About("total mass m (validate warns on sqrt(I/m), see "
                                                             "inertia_kgm2)").Above(0)),
      Bind<V>(&V::inertia_kgm2, Spec("inertia_kgm2")
                                    .Unit("kg m^2")
                                    .About("pitch moment of inertia I; perch validate warns when the radius of "
                                           "gyration sqrt(I/m) is outside 0.25 to 2.5 arm_length_m (rotors at "
                                           "the arm's end give 0.71: a unit slip such as grams for kg)")
                                    .Above(0)),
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
      // Checked on read, so the upper bound's message is the table's: from pi/2 on, a level vehicle
      // (pitch 0) passes, and the criterion constrains nothing (6: degrees typed as radians).
      Bind<C>(&C::pitch_tolerance_rad,
              Spec("pitch_tolerance_rad")
                  .Unit("rad")
                  .About("greatest |pitch - pi/2| at contact")
                  .Above(0)
                  .Below(kMaxPitchToleranceRad, "pi/2")
                  .Note("(from pi/2 on, a level vehicle passes: no constraint; degrees typed as radians?)"),
              true),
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

const std::vector<Field<ControllerSpec>>& ControllerEntryFields() {
  using C = ControllerSpec;
  static const std::vector<Field<C>> fields = [] {
    Field<C> type = Bind<C>(&C::type, Spec("type").About("the controller type (its options follow from it)"));
    type.spec.type = FieldType::kEnum;  // read as text: MakeController names the registered types
    type.spec.allowed = ShippedControllerTypes();  // documented; a plugin's type is read too
    // Read only when given, so an entry without it resolves as before (the study's value is
    // recorded under simulation:); no default of its own.
    FieldSpec rotors = Spec("initial_rotors")
                           .About("this entry's own initial rotor speeds, replacing simulation.initial_rotors "
                                  "(perch ablate's variants carry one)");
    rotors.type = FieldType::kEnum;
    rotors.allowed = EnumNames<InitialRotors>();
    Field<C> initial_rotors{rotors, [](ConfigMap& map, C* c) {
                              if (!map.Has("initial_rotors")) return;
                              InitialRotors value = InitialRotors::kPlan;
                              map.ReadEnum("initial_rotors", &value);
                              c->initial_rotors = value;
                            }};
    return std::vector<Field<C>>{
        Bind<C>(&C::name, Spec("name").About("the name reported (GTC); unique, a plain file name")),
        type,
        Nested<C>(Spec("flight_computer").About("this entry's own flight computer, replacing the study's whole")),
        // Every type has a mixer (controllers/mixer.h): read here, so no factory can forget it.
        Bind<C>(&C::mixer,
                Spec("mixer").About("how a thrust and moment command becomes four rotor speeds (controllers/mixer.h)")),
        initial_rotors,
    };
  }();
  return fields;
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
      Describe("sweep", "a grid over one or two perturbation targets (engine/study/sweep_spec.h)", SweepFields()),
      Describe("sweep.axes[]", "one swept target", SweepAxisFields()),
      Describe("gate", "how perch gate judges a controller change (engine/study/gate_spec.h)", GateFields()),
      Describe("ablation", "which modelling choices perch ablate changes (engine/study/ablation_spec.h)", AblationFields()),
      Describe("tune", "what perch tune tunes, on which samples, how (engine/study/tune_spec.h)", TuneFields()),
      Describe("tune.parameters.*", "one tuned option of the controller entry", TuneParameterFields()),
  };
  return sections;
}

}  // namespace perch
