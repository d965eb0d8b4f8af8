#include "sweeps/sweep.h"

#include <algorithm>
#include <cmath>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "reports/files/records_csv.h"
#include "reports/forms/sensitivity_report.h"
#include "sweeps/sweep_memory.h"

namespace perch {
namespace {

struct Square {
  int i0, j0, step;  // lower corner and side (in fine-grid points)
};

// The four corners (i, j) of a square; in 1-D the j side has length 0.
std::array<std::size_t, 4> Corners(const Grid& grid, const Square& s) {
  const int sj = grid.dimensions() == 2 ? s.step : 0;
  return {grid.Node(s.i0, s.j0), grid.Node(s.i0 + s.step, s.j0), grid.Node(s.i0 + s.step, s.j0 + sj),
          grid.Node(s.i0, s.j0 + sj)};
}

bool Settled(const Grid& grid, const Square& s, const std::vector<MapCell>& cells, double halfwidth) {
  const auto corners = Corners(grid, s);
  const double first = cells[corners[0]].success_rate;
  for (std::size_t node : corners) {
    const MapCell& c = cells[node];
    if (c.success_rate != first || (c.success_rate != 0.0 && c.success_rate != 1.0)) return false;
    // A single deterministic run is exact; only an inner Monte Carlo has an interval to narrow.
    if (grid.inner_monte_carlo() && (c.wilson_upper - c.wilson_lower) / 2.0 > halfwidth) return false;
  }
  return true;
}

// The sensitivity seed's verdict on a square: some variant's linearised success boundary passes
// through it (1-D: between its ends).
bool SeedUnsettled(const Study& study, const Grid& grid, const Square& s, const SensitivitySeed& seed) {
  std::vector<std::array<double, 2>> points;
  auto corners = Corners(grid, s);
  const std::size_t count = grid.dimensions() == 2 ? 4 : 2;  // 1-D: Corners repeats the two ends
  for (std::size_t c = 0; c < count; ++c) {
    const std::size_t node = corners[c];
    points.push_back({grid.axes()[0].Value(grid.I(node)),
                      grid.dimensions() == 2 ? grid.axes()[1].Value(grid.J(node)) : 0.0});
  }
  for (const auto& model : seed.models) {
    if (model && LinearBoundaryCrosses(*model, study.success, study.plan_options.target_z_m, points)) return true;
  }
  return false;
}

// records.csv as the sweep streams it: the preamble, then every block's rows as it finishes.
class RecordsStream {
 public:
  ~RecordsStream() {
    if (file_ != nullptr) std::fclose(file_);
  }

  bool Open(const std::string& path, const Study& study, const Grid& grid, std::string* error) {
    path_ = path;
    const std::vector<PerturbationTarget> columns = grid.RecordColumns();
    layout_ = MakeRecordsLayout(study, columns);
    file_ = std::fopen(path.c_str(), "wb");
    const std::string preamble = RecordsCsvPreamble(layout_);
    if (file_ == nullptr || std::fwrite(preamble.data(), 1, preamble.size(), file_) != preamble.size()) {
      *error = path + ": cannot write: " + std::strerror(errno);
      return false;
    }
    return true;
  }

  bool Append(std::uint64_t first, std::span<const Perturbation> p, std::span<const RunResult> r, std::string* error) {
    std::string rows;
    FormatRecordRows(layout_, first, p, r, &rows);
    if (std::fwrite(rows.data(), 1, rows.size(), file_) == rows.size()) return true;
    *error = path_ + ": write failed: " + std::strerror(errno);
    return false;
  }

  bool Close(std::string* error) {
    std::FILE* file = file_;
    file_ = nullptr;
    if (std::fclose(file) == 0) return true;
    *error = path_ + ": write failed: " + std::strerror(errno);
    return false;
  }

 private:
  std::string path_;
  RecordsLayout layout_;
  std::FILE* file_ = nullptr;
};

// What the sweep's steps share: the grid, every node's statistics and cells, and the result.
struct SweepRun {
  const Study& study;
  const Grid& grid;
  GridEvaluationOptions eval;
  SweepResult* result;
  std::size_t variants;
  std::vector<std::vector<MapCell>> cells;  // [variant][node]; MapCell{} until evaluated: not run
  std::vector<bool> scheduled;              // per node: handed to an evaluation (run or cut short)

  SweepRun(const Study& s, const Grid& g, SweepResult* r)
      : study(s), grid(g), result(r), variants(s.controllers.size()), cells(variants),
        scheduled(g.node_count(), false) {}

  // Every variant's not-run cells, 2^18 points at a time: a 4097 x 4097 grid's 7.5 GB take
  // seconds to touch. On a grid above kInterruptedMapPointLimit points (where no map needs them)
  // a stop before a stretch leaves the cells empty, as no point ran, and returns false.
  bool LayOutCells(const RunControl& control) {
    constexpr std::size_t kStretch = std::size_t{1} << 18;
    const bool stoppable = grid.node_count() > kInterruptedMapPointLimit;
    for (std::vector<MapCell>& c : cells) c.reserve(grid.node_count());
    for (std::size_t done = 0; done < grid.node_count(); done += kStretch) {
      if (stoppable && control.stopped()) {
        for (std::vector<MapCell>& c : cells) std::vector<MapCell>().swap(c);
        result->interrupted = true;
        return false;
      }
      const std::size_t end = std::min(grid.node_count(), done + kStretch);
      for (std::vector<MapCell>& c : cells) c.resize(end);
    }
    return true;
  }

  // Evaluates the nodes not yet scheduled; false when stopped or when a block could not be stored.
  // A node counts as evaluated only when all its samples ran: one an interruption cut short (or
  // never reached) keeps the not-run cell, and its partial runs stay in records.csv only.
  bool Evaluate(const std::vector<std::size_t>& nodes, const std::string& label) {
    if (eval.control.stopped()) {  // before the node lists of a large grid are sorted
      for (std::size_t n : nodes) scheduled[n] = true;  // cut short: not run, never filled
      result->nodes_per_level.push_back(0);
      result->interrupted = true;
      return false;
    }
    std::vector<std::size_t> todo;
    todo.reserve(nodes.size());
    for (std::size_t n : nodes) {
      if (!scheduled[n]) {
        scheduled[n] = true;
        todo.push_back(n);
      }
    }
    if (!std::is_sorted(todo.begin(), todo.end())) std::sort(todo.begin(), todo.end());
    todo.erase(std::unique(todo.begin(), todo.end()), todo.end());
    eval.progress_label = "perch sweep " + study.name + " " + label;
    // Each point is summarised as its last sample comes in: no run's statistics outlive its point.
    std::uint64_t completed = 0;
    eval.on_node = [&](std::size_t n, std::span<const CellStats> per_variant) {
      result->evaluated[n] = true;
      ++completed;
      for (std::size_t k = 0; k < variants; ++k) cells[k][n] = SummarizeCell(per_variant[k]);
    };
    const GridEvaluationReport report = EvaluateNodes(study, grid, todo, eval, nullptr);
    eval.on_node = nullptr;
    result->samples += report.runs;
    result->wall_seconds += report.wall_seconds;
    result->threads = std::max(result->threads, report.threads);
    result->nodes_evaluated += completed;
    result->nodes_per_level.push_back(completed);
    if (report.interrupted) result->interrupted = true;
    return !report.interrupted && !report.failed;
  }
};

void RunUniform(SweepRun* run) {
  if (run->eval.control.stopped()) {
    run->result->nodes_per_level.push_back(0);
    run->result->interrupted = true;
    return;
  }
  std::vector<std::size_t> all(run->grid.node_count());
  for (std::size_t n = 0; n < all.size(); ++n) all[n] = n;
  run->Evaluate(all, "uniform");
}

// One refinement level: each active square of side `step` that is unsettled (for some variant, or
// by the seed alone) is split in four (1-D: two) squares of half the side, whose nodes are added to
// *nodes; the settled ones go to *settled. Returns the squares of the next level.
std::vector<Square> RefineLevel(SweepRun* run, const std::vector<Square>& active, int step,
                                std::vector<Square>* settled, std::vector<std::size_t>* nodes) {
  const Grid& grid = run->grid;
  SweepResult* result = run->result;
  const int half = step / 2;
  std::vector<Square> next;
  std::uint64_t seed_only = 0;
  for (const Square& s : active) {
    bool unsettled = false;
    for (std::size_t k = 0; k < run->variants && !unsettled; ++k) {
      unsettled = !Settled(grid, s, run->cells[k], run->study.sweep.refine_halfwidth);
    }
    if (!unsettled && result->seeded && SeedUnsettled(run->study, grid, s, result->seed)) {
      unsettled = true;
      ++seed_only;
    }
    if (!unsettled) {
      settled->push_back(s);
      continue;
    }
    const int bmax = grid.dimensions() == 2 ? 2 : 0;
    for (int a = 0; a <= 2; ++a) {
      for (int b = 0; b <= bmax; ++b) nodes->push_back(grid.Node(s.i0 + a * half, s.j0 + b * half));
    }
    for (int a = 0; a < 2; ++a) {
      for (int b = 0; b <= bmax / 2; ++b) next.push_back({s.i0 + a * half, s.j0 + b * half, half});
    }
  }
  if (result->seeded) {
    result->seed_only_squares_per_level.push_back(seed_only);
    result->seed_only_squares += seed_only;
  }
  return next;
}

// Every point still unevaluated lies in a settled square: blend its corners.
void FillSettled(SweepRun* run, const std::vector<Square>& settled) {
  const Grid& grid = run->grid;
  std::vector<std::vector<MapCell>>& cells = run->cells;
  for (const Square& s : settled) {
    const auto corners = Corners(grid, s);
    const int jmax = grid.dimensions() == 2 ? s.step : 0;
    for (int a = 0; a <= s.step; ++a) {
      for (int b = 0; b <= jmax; ++b) {
        const std::size_t node = grid.Node(s.i0 + a, s.j0 + b);
        // A node scheduled for evaluation is the evaluation's (not run if it was cut short).
        if (run->scheduled[node] || cells[0][node].samples < 0) continue;
        const double u = static_cast<double>(a) / s.step, v = jmax > 0 ? static_cast<double>(b) / s.step : 0.0;
        const std::array<double, 4> w = {(1 - u) * (1 - v), u * (1 - v), u * v, (1 - u) * v};
        for (std::size_t k = 0; k < run->variants; ++k) {
          const std::array<const MapCell*, 4> c = {&cells[k][corners[0]], &cells[k][corners[1]],
                                                   &cells[k][corners[2]], &cells[k][corners[3]]};
          cells[k][node] = BlendCells(c, w);
          cells[k][node].samples = -1;  // marks "filled" until the loop ends
        }
      }
    }
  }
  for (std::size_t k = 0; k < run->variants; ++k) {
    for (MapCell& c : cells[k]) c.samples = std::max<std::int64_t>(c.samples, 0);
  }
}

// Adaptive refinement: the coarse grid (spacing 2^refinement_levels), then level by level the
// unsettled squares, then the settled squares filled in.
void RunAdaptive(SweepRun* run) {
  const Grid& grid = run->grid;
  const SweepSpec& spec = run->study.sweep;
  SweepResult* result = run->result;
  const int coarse = 1 << spec.refinement_levels;
  const int sj = grid.dimensions() == 2 ? coarse : 1;
  std::vector<std::size_t> nodes;
  std::vector<Square> active;
  for (int i = 0; i < grid.points(0); i += coarse) {
    for (int j = 0; j < grid.points(1); j += sj) {
      nodes.push_back(grid.Node(i, j));
      const bool inside_j = grid.dimensions() == 1 || j + coarse < grid.points(1);
      if (i + coarse < grid.points(0) && inside_j) active.push_back({i, j, coarse});
    }
  }
  if (spec.seed_with_sensitivities && coarse > 1 && grid.sets_controller_options()) {
    std::vector<std::string> options;
    for (const SweepAxis& a : grid.axes()) {
      if (a.sets_controller_option()) options.push_back(a.TargetName());
    }
    result->seed_notice = "no sensitivity seed: the sensitivities are with respect to perturbation targets, and " +
                          (options.size() == 1 ? options[0] + " is a controller option"
                                               : options[0] + " and " + options[1] + " are controller options") +
                          "; the refinement uses the plain rule";
  } else if (spec.seed_with_sensitivities && coarse > 1) {
    result->seeded = true;
    result->seed = BuildSensitivitySeed(run->study, grid);
    result->wall_seconds += result->seed.wall_seconds;
  }
  std::vector<Square> settled;
  bool going = run->Evaluate(nodes, "coarse");
  for (int step = coarse; going && step > 1; step /= 2) {
    nodes.clear();
    std::vector<Square> next = RefineLevel(run, active, step, &settled, &nodes);
    going = run->Evaluate(nodes, "level " + std::to_string(spec.refinement_levels - __builtin_ctz(step / 2)));
    active = std::move(next);
  }
  FillSettled(run, settled);
}

}  // namespace

Status RequireSweep(const Study& study) {
  if (study.sweep.enabled()) return Status::Ok();
  return Status::BadInput("invalid study: " + study.source +
                          ": the study has no sweep. Expected a `sweep:` section with `axes:`");
}

Status RunSweep(const Study& study, const SweepOptions& options, SweepResult* result) {
  if (Status s = RequireSweep(study); !s.ok()) return s;
  if (Status s = CheckSweepMemory(study, options.memory_budget_bytes); !s.ok()) return s;
  const Grid grid(study, study.sweep);
  *result = SweepResult{};
  result->evaluated.assign(grid.node_count(), false);
  result->uniform_samples = grid.node_count() * grid.samples_per_node();
  SweepRun run(study, grid, result);
  run.eval.control = options.control;

  RecordsStream records;
  const bool recording = !options.records_path.empty();
  bool write_failed = false;
  std::string error;
  if (recording) {
    if (!records.Open(options.records_path, study, grid, &error)) return Status::Failure(error);
    run.eval.on_block = [&](std::uint64_t first, std::span<const Perturbation> p, std::span<const RunResult> r) {
      if (records.Append(first, p, r, &error)) return true;
      write_failed = true;
      return false;
    };
  }
  if (!run.LayOutCells(options.control)) {
    // Stopped before a point ran.
  } else if (options.adaptive) {
    RunAdaptive(&run);
  } else {
    RunUniform(&run);
  }
  if (recording) {
    std::string close_error;
    if (!records.Close(&close_error) && !write_failed) return Status::Failure(close_error);
  }
  if (write_failed) return Status::Failure(error);
  for (std::size_t k = 0; k < run.variants; ++k) {
    SuccessMap map;
    map.variant = study.controllers[k].name;
    map.cells = std::move(run.cells[k]);
    // Without an evaluated point (stopped before the first) every rate is NaN: no boundary to seek.
    if (result->nodes_evaluated > 0) ComputeBoundary(grid, &map);
    result->maps.push_back(std::move(map));
  }
  return Status::Ok();
}

namespace {

// Points with nothing at them: neither evaluated nor filled from a settled square.
std::uint64_t NodesNotRun(const SweepResult& result) {
  if (result.maps.empty()) return 0;
  const std::vector<MapCell>& cells = result.maps.front().cells;
  if (cells.empty()) return result.evaluated.size();  // stopped before the cells were laid out
  return static_cast<std::uint64_t>(std::count_if(cells.begin(), cells.end(), [](const MapCell& c) { return c.not_run(); }));
}

}  // namespace

bool MapsLeftOut(const Grid& grid, const SweepResult& result) {
  return result.interrupted && grid.node_count() > kInterruptedMapPointLimit;
}

nlohmann::json SweepJsonHead(const Study& study, const Grid& grid, const SweepOptions& options,
                             const SweepResult& result) {
  nlohmann::json j;
  if (MapsLeftOut(grid, result)) {
    j["maps_left_out"] = "interrupted on a grid of more than " + std::to_string(kInterruptedMapPointLimit) +
                         " points: no per-point maps here; sweep_cells.csv holds the points that ran";
  }
  j["schema_version"] = 1;
  j["study"] = study.name;
  j["mode"] = options.adaptive ? "adaptive" : "uniform";
  j["complete"] = !result.interrupted;
  nlohmann::json axes = nlohmann::json::array();
  for (const SweepAxis& a : grid.axes()) {
    nlohmann::json values = nlohmann::json::array();
    for (int i = 0; i < a.points; ++i) values.push_back(a.Value(i));
    nlohmann::json axis = {{"target", a.TargetName()}, {"min", a.min}, {"max", a.max}, {"points", a.points},
                           {"values", values}};
    if (a.sets_controller_option()) {
      // The variant's own value of the option (the point a gain map marks) and what the axis is.
      axis["controller"] = a.controller;
      axis["option"] = a.option;
      axis["configured_value"] = a.configured_value;
    }
    axes.push_back(axis);
  }
  j["axes"] = axes;
  j["inner_samples"] = study.sweep.inner_samples;
  nlohmann::json inner = nlohmann::json::array();
  for (PerturbationTarget t : grid.inner_targets()) inner.push_back(ToString(t));
  j["inner_targets"] = inner;
  j["refinement_levels"] = study.sweep.refinement_levels;
  j["refine_halfwidth"] = study.sweep.refine_halfwidth;
  j["seed_with_sensitivities"] = study.sweep.seed_with_sensitivities;
  if (!result.seed_notice.empty()) j["sensitivity_seed_notice"] = result.seed_notice;
  if (result.seeded) {
    nlohmann::json seed;
    seed["squares_refined_by_seed_only"] = result.seed_only_squares;
    seed["squares_refined_by_seed_only_per_level"] = result.seed_only_squares_per_level;
    nlohmann::json models = nlohmann::json::array();
    for (std::size_t k = 0; k < result.seed.models.size(); ++k) {
      nlohmann::json m = {{"name", study.controllers[k].name}, {"seeded", result.seed.models[k].has_value()}};
      if (const auto& model = result.seed.models[k]) {
        nlohmann::json jacobian;
        for (std::size_t a = 0; a < model->columns.size(); ++a) {
          jacobian[grid.axes()[a].TargetName()] = ContactValuesJson(model->columns[a]);
        }
        m["nominal_contact"] = ContactValuesJson(model->nominal);
        m["jacobian"] = jacobian;
      } else {
        m["note"] = result.seed.notes[k];
      }
      models.push_back(m);
    }
    seed["variants"] = models;
    j["sensitivity_seed"] = seed;
  }
  j["nodes"] = grid.node_count();
  j["nodes_evaluated"] = result.nodes_evaluated;
  j["nodes_not_run"] = NodesNotRun(result);
  j["nodes_per_level"] = result.nodes_per_level;
  j["samples"] = result.samples;
  j["uniform_samples"] = result.uniform_samples;
  j["runs"] = result.samples * study.controllers.size();
  j["uniform_runs"] = result.uniform_samples * study.controllers.size();
  j["run_fraction_of_uniform"] =
      result.uniform_samples > 0 ? static_cast<double>(result.samples) / result.uniform_samples : 0.0;
  nlohmann::json criteria = {{"min_normal_speed_mps", study.success.min_normal_speed_mps},
                             {"max_normal_speed_mps", study.success.max_normal_speed_mps},
                             {"max_tangential_speed_mps", study.success.max_tangential_speed_mps}};
  j["success"] = criteria;
  return j;
}

nlohmann::json SweepJson(const Study& study, const Grid& grid, const SweepOptions& options,
                         const SweepResult& result) {
  nlohmann::json j = SweepJsonHead(study, grid, options, result);
  nlohmann::json variants = nlohmann::json::array();
  for (const SuccessMap& m : result.maps) {
    variants.push_back(MapsLeftOut(grid, result) ? SuccessMapBoundaryOnlyJson(grid, m) : SuccessMapJson(grid, m));
  }
  j["variants"] = variants;
  return j;
}

std::string SweepSummaryText(const Study& study, const Grid& grid, const SweepOptions& options,
                             const SweepResult& result) {
  std::ostringstream out;
  out << "sweep " << study.name << " (" << (options.adaptive ? "adaptive" : "uniform") << "): ";
  for (int a = 0; a < grid.dimensions(); ++a) {
    out << (a ? " x " : "") << grid.axes()[a].TargetName() << " [" << grid.axes()[a].min << ", "
        << grid.axes()[a].max << "] in " << grid.axes()[a].points << " points";
  }
  out << ", " << (grid.inner_monte_carlo() ? std::to_string(grid.samples_per_node()) + " inner samples per point"
                                           : std::string("one deterministic run per point"))
      << "\n";
  const std::uint64_t not_run = NodesNotRun(result);
  if (not_run > 0) {
    out << "  " << not_run << " of " << grid.node_count()
        << " points not run (interrupted): they are left out of every number below and empty in the maps\n";
  }
  for (const SuccessMap& m : result.maps) {
    double sum = 0.0;
    std::size_t points = 0;
    for (const MapCell& c : m.cells) {
      if (c.not_run() || !std::isfinite(c.success_rate)) continue;  // not run, or no valid sample
      sum += c.success_rate;
      ++points;
    }
    char line[256];
    std::snprintf(line, sizeof(line), "  %s: grid average of the success rate (unweighted over the points) %.4f; 50%% boundary: %zu %s\n",
                  m.variant.c_str(), points > 0 ? sum / points : std::nan(""),
                  grid.dimensions() == 2 ? m.contour.size() : m.crossings.size(),
                  grid.dimensions() == 2 ? "segments" : "crossings");
    out << line;
  }
  char line[256];
  // Samples, the unit of the progress line; each runs through every controller.
  std::snprintf(line, sizeof(line),
                "  samples: %llu (%llu of %zu points; each through %zu controllers: %llu runs) vs %llu for the "
                "uniform grid: %.1f %%\n",
                static_cast<unsigned long long>(result.samples), static_cast<unsigned long long>(result.nodes_evaluated),
                grid.node_count(), study.controllers.size(),
                static_cast<unsigned long long>(result.samples * study.controllers.size()),
                static_cast<unsigned long long>(result.uniform_samples),
                result.uniform_samples ? 100.0 * result.samples / result.uniform_samples : 0.0);
  out << line;
  if (result.seeded) {
    std::size_t seeded = 0;
    for (const auto& m : result.seed.models) seeded += m.has_value() ? 1 : 0;
    std::snprintf(line, sizeof(line),
                  "  sensitivity seed: %llu squares refined by the seed alone (%zu of %zu controllers seeded)\n",
                  static_cast<unsigned long long>(result.seed_only_squares), seeded, result.seed.models.size());
    out << line;
  } else if (options.adaptive && !study.sweep.seed_with_sensitivities) {
    out << "  sensitivity seed: off (sweep.seed_with_sensitivities: false)\n";
  }
  return out.str();
}

}  // namespace perch
