#include "sweeps/tuner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include <nlopt.hpp>

#include "engine/batch.h"
#include "engine/core/format.h"
#include "engine/monte_carlo.h"
#include "engine/study/derived_study.h"
#include "engine/study/study_format.h"

namespace perch {
namespace {

// Whether controller type `type` reads option `key` (the registered factories' options).
bool TypeHasOption(const std::string& type, const std::string& key) {
  for (const ControllerTypeSpec& t : StudyFormat().controller_types) {
    if (t.type != type) continue;
    return std::any_of(t.options.begin(), t.options.end(), [&](const FieldSpec& f) { return f.key == key; });
  }
  return false;
}

struct Pipeline {
  bool has_global = true;
  nlopt::algorithm global = nlopt::GN_CRS2_LM;
  const char* global_name = "GN_CRS2_LM";
  nlopt::algorithm local = nlopt::LN_BOBYQA;
  const char* local_name = "LN_BOBYQA";
};

Pipeline PipelineOf(TuneAlgorithm algorithm) {
  switch (algorithm) {
    case TuneAlgorithm::kCrs2Bobyqa: return {true, nlopt::GN_CRS2_LM, "GN_CRS2_LM", nlopt::LN_BOBYQA, "LN_BOBYQA"};
    case TuneAlgorithm::kDirectBobyqa: return {true, nlopt::GN_DIRECT_L, "GN_DIRECT_L", nlopt::LN_BOBYQA, "LN_BOBYQA"};
    case TuneAlgorithm::kIsresSbplx: return {true, nlopt::GN_ISRES, "GN_ISRES", nlopt::LN_SBPLX, "LN_SBPLX"};
    case TuneAlgorithm::kCrs2Sbplx: return {true, nlopt::GN_CRS2_LM, "GN_CRS2_LM", nlopt::LN_SBPLX, "LN_SBPLX"};
    case TuneAlgorithm::kBobyqa: return {false, nlopt::GN_CRS2_LM, "", nlopt::LN_BOBYQA, "LN_BOBYQA"};
  }
  return {};
}

// The study's monte_carlo design with another seed and sample count: the draws `perch mc --seed S
// --samples N` makes. The copy must outlive the source it gives.
// Bad input when the study has nothing to sample.
Status SamplesOf(const Study& study, std::uint64_t seed, std::int64_t samples, Study* copy, SampleSource* draw) {
  *copy = study;
  copy->monte_carlo.seed = seed;
  copy->monte_carlo.samples = samples;
  std::vector<PerturbationTarget> columns;
  return MakeSampleSource(*copy, static_cast<std::uint64_t>(samples), draw, &columns);
}

// Collects each sample's success and surrogate term by sample index; sums run in index order.
class TermSink : public BatchSink {
 public:
  TermSink(std::uint64_t samples, const std::array<double, kCriterionCount>& scales, const TuneSpec& tune,
           std::function<void(std::uint64_t)> on_block)
      : valid_(samples, 0), success_(samples, 0), terms_(samples, 0.0), scales_(scales), tune_(tune), on_block_(std::move(on_block)) {}
  SinkVerdict ConsumeBlock(std::uint64_t first, std::span<const Perturbation> perturbations,
                           std::span<const RunResult> results) override {
    for (std::size_t j = 0; j < perturbations.size(); ++j) {
      // An invalid sample (a dispersed plant that is not physical) is in no rate, as in perch mc.
      const bool valid = results[j].outcome.kind != OutcomeKind::kInvalidSample;
      valid_[first + j] = valid ? 1 : 0;
      success_[first + j] = results[j].verdict.success ? 1 : 0;
      terms_[first + j] = valid ? SurrogateTerm(results[j].verdict, scales_, tune_) : 0.0;
    }
    if (on_block_) on_block_(first + perturbations.size());
    return SinkVerdict::kContinue;
  }
  std::vector<char> valid_;
  std::vector<char> success_;
  std::vector<double> terms_;

 private:
  std::array<double, kCriterionCount> scales_;
  const TuneSpec& tune_;
  std::function<void(std::uint64_t)> on_block_;
};

// Runs the single-controller study on samples [0, n); false when interrupted.
bool RunSamples(const Study& single, const SampleSource& draw, std::uint64_t n, const TunerOptions& options,
                TermSink* sink, int* threads) {
  BatchOptions batch;
  batch.sample_count = n;
  batch.control.threads = options.control.threads;
  batch.control.block_size = std::min<std::uint64_t>(n, 4096);
  batch.control.stop = options.control.stop;  // the progress counts evaluations, not these samples
  const BatchReport report = RunBatch(single, draw, batch, sink);
  *threads = report.threads;
  return !report.interrupted && report.samples_done == n;
}

// The study with only controller `name`, its options set to `values`.
bool SingleVariant(const Study& study, const std::string& name, const std::vector<TunedParameter>& parameters,
                   const std::vector<double>& values, Study* single, std::string* error) {
  StudyDerivation derivation;
  derivation.drop_sections = {"sweep", "gate"};
  derivation.keep_controllers = {name};
  for (std::size_t i = 0; i < parameters.size(); ++i) derivation.options.push_back({name, parameters[i].key, values[i]});
  derivation.source_suffix = " (tuning " + name + ")";
  const Status loaded = LoadDerivedStudy(study, derivation, single);
  if (!loaded.ok()) *error = loaded.message;
  return loaded.ok();
}

double FromUnit(const TunedParameter& p, double u) {
  u = std::clamp(u, 0.0, 1.0);
  if (p.scale == TuneScale::kLog) return std::exp(std::log(p.min) + u * (std::log(p.max) - std::log(p.min)));
  return p.min + u * (p.max - p.min);
}

double ToUnit(const TunedParameter& p, double value) {
  const double u = p.scale == TuneScale::kLog ? (std::log(value) - std::log(p.min)) / (std::log(p.max) - std::log(p.min))
                                              : (value - p.min) / (p.max - p.min);
  return std::clamp(u, 0.0, 1.0);
}

std::string ResultName(nlopt::result r) { return nlopt_result_to_string(static_cast<nlopt_result>(r)); }

// One tuning run: the objective NLopt calls, and the stages.
class Tuning {
 public:
  Tuning(const Study& study, const TunerOptions& options, TuneResult* result, std::uint64_t samples)
      : study_(study), options_(options), result_(result), samples_(samples),
        scales_(MarginScales(study.success, study.tune.margin_scale)) {}

  Status Prepare() { return SamplesOf(study_, study_.tune.seed, samples_, &training_, &draw_); }

  // The surrogate at unit point u (recorded as an evaluation); throws nlopt::forced_stop when stopped.
  double Evaluate(const std::vector<double>& u, const std::string& stage) {
    if (Stopped() || result_->evaluations.size() >= budget_) throw nlopt::forced_stop();
    TuneEvaluation e;
    e.stage = stage;
    for (std::size_t i = 0; i < u.size(); ++i) e.values.push_back(FromUnit(result_->parameters[i], u[i]));
    Study single;
    if (!SingleVariant(study_, result_->controller, result_->parameters, e.values, &single, &e.error)) {
      Record(std::move(e));
      return 0.0;
    }
    TermSink sink(samples_, scales_, study_.tune, nullptr);
    if (!RunSamples(single, draw_, samples_, options_, &sink, &result_->threads)) throw nlopt::forced_stop();
    double sum = 0.0;
    std::int64_t valid = 0;
    for (std::uint64_t i = 0; i < samples_; ++i) {
      sum += sink.terms_[i];
      e.successes += sink.success_[i];
      valid += sink.valid_[i];
    }
    result_->training_valid = valid;  // the sample's, the same for every candidate
    e.surrogate = valid > 0 ? sum / static_cast<double>(valid) : 0.0;
    const double value = e.surrogate;
    Record(std::move(e));
    return value;
  }

  void RunStage(nlopt::algorithm algorithm, const char* name, std::int64_t evaluations, bool local) {
    const std::size_t n = result_->parameters.size();
    TuneStage stage{name, evaluations, 0, ""};
    const std::size_t before = result_->evaluations.size();
    budget_ = std::min<std::size_t>(before + static_cast<std::size_t>(evaluations), total_budget_);
    nlopt::srand(study_.tune.seed);  // NLopt's global generator: the same draws on every run
    nlopt::opt opt(algorithm, static_cast<unsigned>(n));
    opt.set_lower_bounds(std::vector<double>(n, 0.0));
    opt.set_upper_bounds(std::vector<double>(n, 1.0));
    opt.set_maxeval(static_cast<int>(evaluations));
    if (local) {
      opt.set_initial_step(std::vector<double>(n, 0.1));
      opt.set_xtol_abs(1e-4);
    }
    struct Context {
      Tuning* tuning;
      const char* stage;
    } context{this, name};
    opt.set_max_objective(
        [](const std::vector<double>& u, std::vector<double>&, void* data) {
          auto* c = static_cast<Context*>(data);
          return c->tuning->Evaluate(u, c->stage);
        },
        &context);
    std::vector<double> u = BestUnit();
    double value = 0.0;
    try {
      stage.stop_reason = ResultName(opt.optimize(u, value));
    } catch (const nlopt::forced_stop&) {
      stage.stop_reason = Stopped() ? "FORCED_STOP" : "MAXEVAL_REACHED";
    } catch (const nlopt::roundoff_limited&) {
      stage.stop_reason = "ROUNDOFF_LIMITED";
    } catch (const std::exception& e) {
      stage.stop_reason = std::string("FAILURE: ") + e.what();
    }
    stage.evaluations = static_cast<std::int64_t>(result_->evaluations.size() - before);
    result_->stages.push_back(stage);
  }

  void Run() {
    const TuneSpec& tune = study_.tune;
    total_budget_ = static_cast<std::size_t>(tune.max_evaluations);
    budget_ = 1;
    std::vector<double> u0;
    for (const TunedParameter& p : result_->parameters) u0.push_back(ToUnit(p, p.initial));
    try {
      Evaluate(u0, "initial");
    } catch (const nlopt::forced_stop&) {
      return;
    }
    const Pipeline pipeline = PipelineOf(tune.algorithm);
    const auto remaining = static_cast<std::int64_t>(total_budget_) - 1;
    const std::int64_t global =
        pipeline.has_global ? static_cast<std::int64_t>(std::floor(tune.global_fraction * remaining)) : 0;
    if (global > 0 && !Stopped()) RunStage(pipeline.global, pipeline.global_name, global, false);
    const auto left = static_cast<std::int64_t>(total_budget_ - result_->evaluations.size());
    if (left > 0 && !Stopped()) RunStage(pipeline.local, pipeline.local_name, left, true);
    result_->complete = !Stopped();
  }

 private:
  bool Stopped() const { return options_.control.stopped(); }

  std::vector<double> BestUnit() const {
    std::vector<double> u;
    const TuneEvaluation& best = result_->evaluations[result_->best];
    for (std::size_t i = 0; i < best.values.size(); ++i) u.push_back(ToUnit(result_->parameters[i], best.values[i]));
    return u;
  }

  void Record(TuneEvaluation e) {
    result_->evaluations.push_back(std::move(e));
    const std::size_t last = result_->evaluations.size() - 1;
    if (result_->evaluations[last].surrogate > result_->evaluations[result_->best].surrogate) result_->best = last;
    if (ProgressReporter* progress = options_.control.progress; progress != nullptr) {
      progress->SetDetail(BestSoFarText(*result_));
      progress->Update(result_->evaluations.size());
    }
  }

  const Study& study_;
  const TunerOptions& options_;
  TuneResult* result_;
  std::uint64_t samples_;
  std::array<double, kCriterionCount> scales_;
  Study training_;
  SampleSource draw_;
  std::size_t budget_ = 0;
  std::size_t total_budget_ = 0;
};

std::string ParameterPath(const std::string& key) { return "tune.parameters." + key; }

}  // namespace

double TuneResult::TrainingRate(std::size_t evaluation) const {
  return static_cast<double>(evaluations[evaluation].successes) / static_cast<double>(std::max<std::int64_t>(1, training_valid));
}

Status ResolveTuneParameters(const Study& study, std::size_t controller_index,
                             std::vector<TunedParameter>* parameters) {
  const ControllerSpec& spec = study.controllers[controller_index];
  const std::string where = study.source + ": ";
  if (!study.has_monte_carlo_perturbations()) {
    return Status::BadInput(
        where +
        "the study has no monte_carlo.perturbations. Expected perturbations to draw the training and "
        "validation samples from");
  }
  const auto options = study.controllers.at(controller_index).NumericOptions();
  std::vector<TuneParameter> wanted = study.tune.parameters;
  if (wanted.empty()) {
    for (const std::string& key : DefaultTuneKeys(spec.type)) wanted.push_back({key, 0.0, 0.0, TuneScale::kLog});
  }
  if (wanted.empty()) {
    return Status::BadInput(where + "tune.parameters is empty and controller " + spec.name + " (type " + spec.type +
                            ") has no default parameters. Expected tune.parameters naming its numeric options");
  }
  parameters->clear();
  for (const TuneParameter& w : wanted) {
    const auto found = std::find_if(options.begin(), options.end(), [&](const auto& o) { return o.first == w.key; });
    if (found == options.end() && TypeHasOption(spec.type, w.key)) {
      // An option that switches a feature off at 0 (controllers/option_table.h, OffAtZero) is not
      // among the entry's resolved options then, and a log scale cannot start from 0 anyway.
      return Status::BadInput(where + ParameterPath(w.key) + ": controller " + spec.name + " (type " + spec.type +
                              ") has " + w.key + " off (0), which cannot be tuned from. Expected a starting value > 0 in "
                              "the entry (" + w.key + ": 10, for instance)");
    }
    if (found == options.end()) {
      std::string known;
      for (const auto& o : options) known += (known.empty() ? "" : ", ") + o.first;
      return Status::BadInput(where + ParameterPath(w.key) + ": controller " + spec.name + " (type " + spec.type +
                              ") has no numeric option " + w.key + ". Expected one of: " + known);
    }
    TunedParameter p{w.key, found->second, w.min, w.max, w.scale};
    if (p.min == 0.0) p.min = study.tune.relative_min * p.initial;
    if (p.max == 0.0) p.max = study.tune.relative_max * p.initial;
    if (!(p.max > p.min) || (p.scale == TuneScale::kLog && !(p.min > 0.0))) {
      return Status::BadInput(where + ParameterPath(w.key) + ": bounds [" + FormatDouble(p.min) + ", " +
                              FormatDouble(p.max) + "] (the variant's value is " + FormatDouble(p.initial) +
                              "). Violated constraint: min < max" +
                              (p.scale == TuneScale::kLog ? ", min > 0 (scale log)" : ""));
    }
    parameters->push_back(p);
  }
  // Both corners must build (an integer option, a tolerance the controller refuses).
  for (const bool upper : {false, true}) {
    std::vector<double> corner;
    for (const TunedParameter& p : *parameters) corner.push_back(upper ? p.max : p.min);
    Study single;
    std::string why;
    if (!SingleVariant(study, spec.name, *parameters, corner, &single, &why)) {
      return Status::BadInput(where + "tune.parameters: controller " + spec.name + " cannot be built at the " +
                              (upper ? "upper" : "lower") + " bounds: " + why);
    }
  }
  return Status::Ok();
}

std::string BestSoFarText(const TuneResult& r) {
  char text[160];
  std::snprintf(text, sizeof(text), "best surrogate %.4f, training rate %.4f", r.evaluations[r.best].surrogate,
                r.TrainingRate(r.best));
  return text;
}

Status TuneController(const Study& study, std::size_t controller_index, const TunerOptions& options,
                      TuneResult* result) {
  const auto started = std::chrono::steady_clock::now();
  *result = TuneResult{};
  result->controller = study.controllers[controller_index].name;
  result->type = study.controllers[controller_index].type;
  result->training_samples = study.tune.training_samples;
  if (Status s = ResolveTuneParameters(study, controller_index, &result->parameters); !s.ok()) return s;
  Tuning tuning(study, options, result, static_cast<std::uint64_t>(study.tune.training_samples));
  if (Status s = tuning.Prepare(); !s.ok()) return s;
  tuning.Run();
  if (result->evaluations.empty()) result->complete = false;
  result->wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return Status::Ok();
}

Status ValidateTuned(const Study& study, const TunerOptions& options, TuneResult* result) {
  const TuneSpec& tune = study.tune;
  Study design;
  SampleSource draw;
  if (Status s = SamplesOf(study, tune.validation_seed, tune.validation_samples, &design, &draw); !s.ok()) return s;
  const auto n = static_cast<std::uint64_t>(tune.validation_samples);
  std::vector<double> initial;
  for (const TunedParameter& p : result->parameters) initial.push_back(p.initial);
  const std::vector<double>* values[2] = {&result->evaluations[result->best].values, &initial};
  std::vector<char> success[2];
  std::vector<char> valid;
  for (int arm = 0; arm < 2; ++arm) {
    Study single;
    // The bounds were checked to build (ResolveTuneParameters): a value inside them that does not is the study's.
    if (std::string error;
        !SingleVariant(study, result->controller, result->parameters, *values[arm], &single, &error)) {
      return Status::BadInput(error);
    }
    TermSink sink(n, MarginScales(study.success, tune.margin_scale), tune, [&](std::uint64_t done) {
      if (options.control.progress != nullptr) options.control.progress->Update(arm * n + done);
    });
    int threads = 0;
    if (!RunSamples(single, draw, n, options, &sink, &threads)) {
      return Status::Stopped("interrupted during the held-out runs");
    }
    success[arm] = std::move(sink.success_);
    valid = std::move(sink.valid_);
  }
  HeldOutCheck& check = result->validation;
  check.seed = tune.validation_seed;
  check.samples = 0;
  std::int64_t only_tuned = 0, only_untuned = 0;
  check.tuned_successes = check.untuned_successes = 0;
  for (std::uint64_t i = 0; i < n; ++i) {
    check.samples += valid[i];
    check.tuned_successes += success[0][i];
    check.untuned_successes += success[1][i];
    only_tuned += success[0][i] && !success[1][i];
    only_untuned += !success[0][i] && success[1][i];
  }
  check.mcnemar = McNemarExact(only_tuned, only_untuned);
  result->validated = true;
  return Status::Ok();
}

Status MakeTunedStudy(const Study& study, const std::vector<TuneResult>& results, Study* tuned) {
  StudyDerivation derivation;
  for (const TuneResult& r : results) {
    for (std::size_t i = 0; i < r.parameters.size(); ++i) {
      derivation.options.push_back({r.controller, r.parameters[i].key, r.evaluations[r.best].values[i]});
    }
  }
  derivation.source_suffix = " (tuned)";
  // Its own name, so that `perch mc tuned.yaml` does not write over the untuned study's results, and
  // its tune section, so that the settings the values came from travel with them.
  derivation.name = study.name.size() + 6 <= 100 ? study.name + "_tuned" : study.name;
  derivation.record_tune = true;
  // The values are inside bounds the study was checked to build at: a tuned study that does not
  // load is a defect.
  if (Status loaded = LoadDerivedStudy(study, derivation, tuned); !loaded.ok()) {
    return Status::Internal("the tuned study does not load: " + loaded.message);
  }
  return Status::Ok();
}

namespace {

nlohmann::json RateJson(std::int64_t successes, std::int64_t trials) {
  const Interval ci = WilsonInterval(successes, trials);
  return {{"successes", successes}, {"samples", trials},
          {"rate", static_cast<double>(successes) / static_cast<double>(trials)},
          {"wilson95", {ci.lower, ci.upper}}};
}

nlohmann::json ResultJson(const TuneResult& r) {
  nlohmann::json j;
  j["controller"] = r.controller;
  j["type"] = r.type;
  j["complete"] = r.complete;
  j["wall_seconds"] = r.wall_seconds;
  j["threads"] = r.threads;
  nlohmann::json parameters = nlohmann::json::array();
  for (std::size_t i = 0; i < r.parameters.size(); ++i) {
    const TunedParameter& p = r.parameters[i];
    parameters.push_back({{"key", p.key}, {"initial", p.initial}, {"min", p.min}, {"max", p.max},
                          {"scale", ToString(p.scale)}, {"tuned", r.evaluations[r.best].values[i]}});
  }
  j["parameters"] = parameters;
  nlohmann::json stages = nlohmann::json::array();
  for (const TuneStage& s : r.stages) {
    stages.push_back({{"algorithm", s.algorithm}, {"max_evaluations", s.max_evaluations},
                      {"evaluations", s.evaluations}, {"stop_reason", s.stop_reason}});
  }
  j["stages"] = stages;
  j["best_evaluation"] = r.best;
  const TuneEvaluation& best = r.evaluations[r.best];
  const TuneEvaluation& initial = r.evaluations.front();
  j["training"] = {{"untuned", RateJson(initial.successes, r.training_valid)},
                   {"tuned", RateJson(best.successes, r.training_valid)},
                   {"untuned_surrogate", initial.surrogate}, {"tuned_surrogate", best.surrogate}};
  if (r.validated) {
    const HeldOutCheck& v = r.validation;
    const double train = r.TrainingRate(r.best);
    const double held = static_cast<double>(v.tuned_successes) / static_cast<double>(v.samples);
    j["validation"] = {{"seed", v.seed}, {"samples", v.samples},
                       {"tuned", RateJson(v.tuned_successes, v.samples)},
                       {"untuned", RateJson(v.untuned_successes, v.samples)},
                       {"mcnemar", {{"only_tuned", v.mcnemar.only_a}, {"only_untuned", v.mcnemar.only_b},
                                    {"p_tuned_better", v.mcnemar.p_a_better},
                                    {"p_two_sided", v.mcnemar.p_two_sided}}},
                       {"significantly_better", v.mcnemar.p_a_better < 0.01},
                       {"train_minus_validation", train - held}};
  }
  nlohmann::json evaluations = nlohmann::json::array();
  for (const TuneEvaluation& e : r.evaluations) {
    nlohmann::json row = {{"values", e.values}, {"surrogate", e.surrogate}, {"successes", e.successes},
                          {"rate", static_cast<double>(e.successes) / static_cast<double>(std::max<std::int64_t>(1, r.training_valid))},
                          {"stage", e.stage}};
    if (!e.error.empty()) row["error"] = e.error;
    evaluations.push_back(row);
  }
  j["evaluations"] = evaluations;
  return j;
}

}  // namespace

nlohmann::json TuneJson(const Study& study, const std::vector<TuneResult>& results) {
  const TuneSpec& t = study.tune;
  nlohmann::json j;
  j["study"] = study.name;
  bool complete = !results.empty();
  for (const TuneResult& r : results) complete = complete && r.complete && r.validated;
  j["complete"] = complete;
  j["algorithm"] = ToString(t.algorithm);
  j["max_evaluations"] = t.max_evaluations;
  j["global_fraction"] = t.global_fraction;
  j["training_samples"] = t.training_samples;
  j["validation_samples"] = t.validation_samples;
  j["seed"] = t.seed;
  j["validation_seed"] = t.validation_seed;
  j["surrogate"] = {{"temperature", t.temperature}, {"no_contact_margin", t.no_contact_margin},
                    {"margin_scale", ToString(t.margin_scale)}};
  j["significance"] = 0.01;
  nlohmann::json controllers = nlohmann::json::array();
  for (const TuneResult& r : results) controllers.push_back(ResultJson(r));
  j["controllers"] = controllers;
  return j;
}

std::string TuneSummaryText(const Study& study, const std::vector<TuneResult>& results) {
  std::string text;
  char line[512];
  for (const TuneResult& r : results) {
    const TuneEvaluation& best = r.evaluations[r.best];
    std::snprintf(line, sizeof(line), "%s: %zu evaluations (%s) in %.1f s; training success %.4f -> %.4f%s\n",
                  r.controller.c_str(), r.evaluations.size(), ToString(study.tune.algorithm).c_str(), r.wall_seconds,
                  r.TrainingRate(0), r.TrainingRate(r.best), r.complete ? "" : " (interrupted: best so far)");
    text += line;
    for (std::size_t i = 0; i < r.parameters.size(); ++i) {
      std::snprintf(line, sizeof(line), "  %-24s %12s -> %s\n", r.parameters[i].key.c_str(),
                    FormatDouble(r.parameters[i].initial).c_str(), FormatDouble(best.values[i]).c_str());
      text += line;
    }
    if (!r.validated) continue;
    const HeldOutCheck& v = r.validation;
    const Interval tuned = WilsonInterval(v.tuned_successes, v.samples);
    const Interval untuned = WilsonInterval(v.untuned_successes, v.samples);
    const double held = static_cast<double>(v.tuned_successes) / static_cast<double>(v.samples);
    std::snprintf(line, sizeof(line),
                  "  held out (%lld samples, seed %llu): tuned %.4f [%.4f, %.4f], untuned %.4f [%.4f, %.4f]; "
                  "McNemar one-sided %s (%s); train - held-out = %+.4f\n",
                  static_cast<long long>(v.samples), static_cast<unsigned long long>(v.seed), held, tuned.lower,
                  tuned.upper, static_cast<double>(v.untuned_successes) / static_cast<double>(v.samples),
                  untuned.lower, untuned.upper, PValueText(v.mcnemar.p_a_better, v.mcnemar.log10_p_a_better).c_str(),
                  v.mcnemar.p_a_better < 0.01 ? "significantly better" : "not significantly better",
                  r.TrainingRate(r.best) - held);
    text += line;
  }
  return text;
}

}  // namespace perch
