#include "sweeps/grid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "engine/batch.h"
#include "engine/core/format.h"
#include "engine/study/derived_study.h"

namespace perch {

Grid::Grid(const Study& study, const SweepSpec& spec) : axes_(spec.axes), study_(&study) {
  if (axes_.empty() || axes_.size() > 2) throw std::invalid_argument("Grid: 1 or 2 axes expected");
  BuildControllerSets(study);
  if (spec.inner_samples > 0) {
    MonteCarloSpec inner = study.monte_carlo;
    inner.perturbations.clear();
    for (const PerturbationSpec& p : study.monte_carlo.perturbations) {
      bool swept = false;
      for (const SweepAxis& a : axes_) swept = swept || (!a.sets_controller_option() && a.target == p.target);
      if (!swept) {
        inner.perturbations.push_back(p);
        inner_targets_.push_back(p.target);
      }
    }
    samples_per_node_ = static_cast<std::uint64_t>(spec.inner_samples);
    inner_ = std::make_shared<const PerturbationDesign>(inner, samples_per_node_, study.monte_carlo.seed);
  }
}

// Axis a's index at `node` counts in the set only when the axis sets a controller option.
std::size_t Grid::ControllerSet(std::size_t node) const {
  std::size_t set = 0;
  for (int a = 0; a < dimensions(); ++a) {
    if (!axes_[a].sets_controller_option()) continue;
    set = set * axes_[a].points + static_cast<std::size_t>(a == 0 ? I(node) : J(node));
  }
  return set;
}

void Grid::BuildControllerSets(const Study& study) {
  if (std::none_of(axes_.begin(), axes_.end(), [](const SweepAxis& a) { return a.sets_controller_option(); })) return;
  std::size_t sets = 1;
  for (const SweepAxis& a : axes_) sets *= a.sets_controller_option() ? static_cast<std::size_t>(a.points) : 1;
  controller_sets_.assign(sets, study.controllers);
  // Set s's index along each controller-option axis, as ControllerSet numbers them.
  auto index_along = [&](std::size_t s, std::size_t axis) {
    std::size_t below = 1;
    for (std::size_t b = axis + 1; b < axes_.size(); ++b) below *= axes_[b].sets_controller_option() ? axes_[b].points : 1;
    return static_cast<int>((s / below) % static_cast<std::size_t>(axes_[axis].points));
  };
  for (std::size_t k = 0; k < study.controllers.size(); ++k) {
    std::vector<std::vector<std::pair<std::string, std::string>>> options(sets);
    bool touched = false;
    for (std::size_t a = 0; a < axes_.size(); ++a) {
      if (!axes_[a].sets_controller_option() || axes_[a].controller != study.controllers[k].name) continue;
      touched = true;
      for (std::size_t s = 0; s < sets; ++s) {
        options[s].emplace_back(axes_[a].option, FormatDouble(axes_[a].Value(index_along(s, a))));
      }
    }
    if (!touched) continue;
    std::vector<ControllerSpec> built;
    if (const Status rebuilt = RebuildController(study, k, options, &built); !rebuilt.ok()) {
      throw std::invalid_argument("Grid: " + rebuilt.message);
    }
    for (std::size_t s = 0; s < sets; ++s) controller_sets_[s][k] = std::move(built[s]);
  }
}

const std::vector<ControllerSpec>& Grid::ControllersAt(std::size_t node) const {
  return controller_sets_.empty() ? study_->controllers : controller_sets_[ControllerSet(node)];
}

Perturbation Grid::Draw(std::size_t node, std::uint64_t sample) const {
  Perturbation p = inner_ ? inner_->Draw(sample) : Perturbation{};
  for (int a = 0; a < dimensions(); ++a) {
    if (!axes_[a].sets_controller_option()) {
      p[static_cast<std::size_t>(axes_[a].target)] = axes_[a].Value(a == 0 ? I(node) : J(node));
    }
  }
  return p;
}

std::vector<PerturbationTarget> Grid::RecordColumns() const {
  std::vector<PerturbationTarget> columns;
  for (const SweepAxis& a : axes_) {
    if (!a.sets_controller_option()) columns.push_back(a.target);
  }
  for (PerturbationTarget t : inner_targets_) columns.push_back(t);
  std::sort(columns.begin(), columns.end());
  return columns;
}

bool Grid::PointOf(std::uint64_t run, std::size_t* node, std::uint64_t* sample) const {
  if (run / samples_per_node_ >= node_count()) return false;
  *node = static_cast<std::size_t>(run / samples_per_node_);
  *sample = run % samples_per_node_;
  return true;
}

namespace {

class CellSink : public BatchSink {
 public:
  CellSink(const Study& study, const Grid& grid, const std::vector<std::size_t>& nodes,
           const GridEvaluationOptions& options, std::vector<CellStats>* cells)
      : variants_(study.controllers.size()), grid_(grid), nodes_(nodes), options_(options), cells_(cells),
        current_(options.on_node ? variants_ : 0) {}

  SinkVerdict ConsumeBlock(std::uint64_t first_index, std::span<const Perturbation> perturbations,
                           std::span<const RunResult> results) override {
    if (options_.on_block && !HandOver(first_index, perturbations, results)) return SinkVerdict::kFailed;
    const std::uint64_t per_node = grid_.samples_per_node();
    for (std::size_t j = 0; j < perturbations.size(); ++j) {
      const std::size_t node = nodes_[(first_index + j) / per_node];
      for (std::size_t k = 0; k < variants_; ++k) {
        const RunResult& r = results[j * variants_ + k];
        CellStats& c = options_.on_node ? current_[k] : (*cells_)[node * variants_ + k];
        if (r.outcome.kind == OutcomeKind::kInvalidSample) {
          ++c.invalid;
          continue;
        }
        ++c.samples;
        if (r.verdict.success) ++c.successes;
        if (!r.verdict.contact) {
          ++c.no_contact;
          continue;
        }
        for (std::size_t q = 0; q < kCriterionCount; ++q) {
          if (!r.verdict.Passes(Criterion(q))) ++c.criterion_failures[q];
        }
        c.contact_u_mps.push_back(r.outcome.state[kU]);
        c.contact_abs_w_mps.push_back(std::fabs(r.outcome.state[kW]));
      }
      if (options_.on_node && (first_index + j) % per_node == per_node - 1) {
        options_.on_node(node, current_);
        for (CellStats& c : current_) c = CellStats{};
      }
    }
    return SinkVerdict::kContinue;  // the batch runner updates the progress
  }

 private:
  // The block to on_block in stretches of consecutive run numbers (a stretch ends where the next
  // node is not the following grid point).
  bool HandOver(std::uint64_t first_index, std::span<const Perturbation> perturbations,
                std::span<const RunResult> results) {
    const std::uint64_t per_node = grid_.samples_per_node();
    const auto run_of = [&](std::size_t j) {
      const std::uint64_t i = first_index + j;
      return grid_.RunIndex(nodes_[i / per_node], i % per_node);
    };
    for (std::size_t begin = 0, end = 0; begin < perturbations.size(); begin = end) {
      for (end = begin + 1; end < perturbations.size() && run_of(end) == run_of(end - 1) + 1;) ++end;
      if (!options_.on_block(run_of(begin), perturbations.subspan(begin, end - begin),
                             results.subspan(begin * variants_, (end - begin) * variants_))) {
        return false;
      }
    }
    return true;
  }

  std::size_t variants_;
  const Grid& grid_;
  const std::vector<std::size_t>& nodes_;
  const GridEvaluationOptions& options_;
  std::vector<CellStats>* cells_;
  std::vector<CellStats> current_;  // with on_node: the node in flight, per variant
};

}  // namespace

GridEvaluationReport EvaluateNodes(const Study& study, const Grid& grid, const std::vector<std::size_t>& nodes,
                                   const GridEvaluationOptions& options, std::vector<CellStats>* cells) {
  const std::size_t variants = study.controllers.size();
  if (!options.on_node) {
    if (cells->size() != grid.node_count() * variants) cells->assign(grid.node_count() * variants, CellStats{});
    for (std::size_t node : nodes) {
      for (std::size_t k = 0; k < variants; ++k) (*cells)[node * variants + k] = CellStats{};
    }
  }
  GridEvaluationReport report;
  if (nodes.empty()) return report;
  const std::uint64_t per_node = grid.samples_per_node();
  const std::uint64_t count = nodes.size() * per_node;
  ProgressReporter* progress = options.control.progress;
  if (progress != nullptr) progress->Start(options.progress_label, count);
  CellSink sink(study, grid, nodes, options, cells);
  BatchOptions batch;
  batch.sample_count = count;
  batch.control = options.control;
  batch.run_index = [&grid, &nodes, per_node](std::uint64_t i) { return grid.RunIndex(nodes[i / per_node], i % per_node); };
  if (grid.sets_controller_options()) {
    batch.controllers = [&grid, &nodes, per_node](std::uint64_t i) -> const std::vector<ControllerSpec>& {
      return grid.ControllersAt(nodes[i / per_node]);
    };
  }
  const BatchReport b = RunBatch(
      study, [&grid, &nodes, per_node](std::uint64_t i) { return grid.Draw(nodes[i / per_node], i % per_node); },
      batch, &sink);
  if (progress != nullptr) progress->Finish(b.samples_done);
  report.runs = b.samples_done;
  report.interrupted = b.interrupted;
  report.failed = b.sink_failed;
  report.wall_seconds = b.wall_seconds;
  report.threads = b.threads;
  return report;
}

}  // namespace perch
