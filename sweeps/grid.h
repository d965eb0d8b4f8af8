// A 1-D or 2-D grid over one or two perturbation targets or controller options and the evaluation
// of any set of its points through the batch runner: each point is one deterministic run or an
// inner Monte Carlo over the study's remaining perturbations, every controller variant with the
// same draws. An axis over a controller option (`controllers.Mod.position_gain_Npm`) rebuilds that
// variant with the point's value; the other variants run as the study configures them.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "engine/batch.h"
#include "engine/run.h"
#include "engine/study/study.h"
#include "engine/sampling/perturbation_design.h"
#include "engine/study/sweep_spec.h"

namespace perch {

// What the runs at one grid point gave for one controller variant.
// A grid point's runs of one variant. An invalid_sample (a dispersed plant that is not physical) is
// counted apart and in no other count, so the rate is over the valid samples, as in perch mc.
struct CellStats {
  std::int64_t samples = 0;  // valid ones
  std::int64_t invalid = 0;  // outcome invalid_sample
  std::int64_t successes = 0;
  std::int64_t no_contact = 0;
  std::array<std::int64_t, kCriterionCount> criterion_failures{};  // among contacts
  std::vector<double> contact_u_mps;      // one per contact, in sample order
  std::vector<double> contact_abs_w_mps;  // |W| at contact
  // NaN when no sample was valid: there is no rate to give.
  double SuccessRate() const {
    return samples > 0 ? static_cast<double>(successes) / samples : std::numeric_limits<double>::quiet_NaN();
  }
};

class Grid {
 public:
  // `spec` must be enabled (1 or 2 axes); the study is validated (engine/study/study_reader.cc).
  Grid(const Study& study, const SweepSpec& spec);

  int dimensions() const { return static_cast<int>(axes_.size()); }
  const std::vector<SweepAxis>& axes() const { return axes_; }
  int points(int axis) const { return axis < dimensions() ? axes_[axis].points : 1; }
  std::size_t node_count() const { return static_cast<std::size_t>(points(0)) * points(1); }
  // Node (i, j) is i along axis 0 and j along axis 1 (j = 0 for a 1-D grid); row-major in j.
  std::size_t Node(int i, int j) const { return static_cast<std::size_t>(i) * points(1) + j; }
  int I(std::size_t node) const { return static_cast<int>(node / points(1)); }
  int J(std::size_t node) const { return static_cast<int>(node % points(1)); }
  // Samples per node: 1 for deterministic points, else inner_samples.
  std::uint64_t samples_per_node() const { return samples_per_node_; }
  bool inner_monte_carlo() const { return inner_ != nullptr; }
  // The inner design's targets (the study's monte_carlo perturbations minus the swept ones).
  const std::vector<PerturbationTarget>& inner_targets() const { return inner_targets_; }

  // The perturbation of inner sample `sample` at `node`; a pure function of its arguments. An axis
  // over a controller option leaves the perturbation alone.
  Perturbation Draw(std::size_t node, std::uint64_t sample) const;
  // Whether some axis sets a controller option, and the controller entries `node` runs through: the
  // study's, with each such axis's variant rebuilt at the node's value (built once per distinct set
  // of values, at construction).
  bool sets_controller_options() const { return !controller_sets_.empty(); }
  const std::vector<ControllerSpec>& ControllersAt(std::size_t node) const;

  // The run number of inner sample `sample` at `node`: node * samples_per_node() + sample. It is the
  // `sample` column of the sweep's records.csv and the run index that selects a discrete flight
  // computer's sensor noise, so a run has one number and one set of bits whichever points ran
  // before it (uniform or adaptive) and `perch replay` maps it back with PointOf.
  std::uint64_t RunIndex(std::size_t node, std::uint64_t sample) const { return node * samples_per_node_ + sample; }
  // The perturbation columns of the sweep's records.csv: the swept targets and the inner ones, sorted
  // (an axis over a controller option is no column: a run's grid point follows from its number).
  std::vector<PerturbationTarget> RecordColumns() const;
  // The inverse of RunIndex; false when `run` lies beyond the grid.
  bool PointOf(std::uint64_t run, std::size_t* node, std::uint64_t* sample) const;

 private:
  std::vector<SweepAxis> axes_;
  std::uint64_t samples_per_node_ = 1;
  std::shared_ptr<const PerturbationDesign> inner_;
  std::vector<PerturbationTarget> inner_targets_;
  const Study* study_ = nullptr;
  // Per combination of the controller-option axes' indices (ControllerSet), the controller entries.
  std::vector<std::vector<ControllerSpec>> controller_sets_;
  std::size_t ControllerSet(std::size_t node) const;
  void BuildControllerSets(const Study& study);
};

struct GridEvaluationOptions {
  // Small blocks keep progress moving; the batch's results do not depend on the block size.
  RunControl control{.block_size = 256};
  std::string progress_label = "perch sweep";
  // Called on the calling thread with every finished block, in evaluation order (e.g. records.csv),
  // one call per stretch of consecutive run numbers (Grid::RunIndex): the first run's number, and
  // the perturbations and results of that stretch.
  std::function<bool(std::uint64_t first_run, std::span<const Perturbation>, std::span<const RunResult>)> on_block;
  // When set, called on the calling thread as each node's last sample is in, with its statistics
  // per variant; then EvaluateNodes keeps only the node in flight and `cells` may be null (a sweep
  // summarises each point at once: sweeps/sweep_memory.h). A node an interruption cut short is not
  // passed.
  std::function<void(std::size_t node, std::span<const CellStats> per_variant)> on_node;
};

struct GridEvaluationReport {
  std::uint64_t runs = 0;  // samples evaluated (each through every variant)
  bool interrupted = false;
  bool failed = false;     // on_block returned false
  double wall_seconds = 0.0;
  int threads = 0;
};

// Evaluates `nodes` (each samples_per_node() samples through every variant) in one RunBatch and
// writes (*cells)[node * variants + k], or hands each finished node to options.on_node. Deterministic:
// cells depend only on the study and the node, never on threads or on which other nodes ran.
GridEvaluationReport EvaluateNodes(const Study& study, const Grid& grid, const std::vector<std::size_t>& nodes,
                                   const GridEvaluationOptions& options, std::vector<CellStats>* cells);

}  // namespace perch
