// Per-variant maps of a sweep: at each grid point the success rate with its 95 % Wilson interval,
// the median and 95th percentile of contact speed U and of |W|, and the criterion that fails most;
// and the boundary of the success region (the 50 % level) as data, by marching squares in 2-D and
// by linear crossings in 1-D.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "reports/forms/table_schema.h"
#include "sweeps/grid.h"

namespace perch {

// A grid point's statistics for one variant. Default-constructed it is a point that did not run
// (an interrupted sweep, or an adaptive level never reached): not evaluated, every statistic NaN
// (empty in CSV, null in JSON) and no most-failing criterion.
struct MapCell {
  bool evaluated = false;  // false: not run, or filled from the corners of a settled coarse cell (adaptive)
  std::int64_t samples = 0;
  std::int64_t successes = 0;
  double success_rate = kNotRun;
  double wilson_lower = kNotRun, wilson_upper = kNotRun;  // NaN when not evaluated
  double median_u_mps = kNotRun, p95_u_mps = kNotRun;     // NaN without any contact
  double median_abs_w_mps = kNotRun, p95_abs_w_mps = kNotRun;
  // A criterion name, "no_contact", "none", or "invalid_sample" (no sample of the point was valid: its
  // rate and interval are NaN, null in sweep.json); empty: not run.
  std::string most_failing;

  static constexpr double kNotRun = std::numeric_limits<double>::quiet_NaN();
  // Neither evaluated nor filled in: there is nothing at this point.
  bool not_run() const { return !evaluated && most_failing.empty(); }
};

struct ContourSegment {
  std::array<double, 2> a{}, b{};  // (axis-0 value, axis-1 value) of the two ends
};

struct SuccessMap {
  std::string variant;
  // One per grid node (Grid::Node order); empty when the sweep was stopped before its cells were laid
  // out (only on a grid above kInterruptedMapPointLimit points: sweeps/sweep.h), where no point ran.
  std::vector<MapCell> cells;
  std::vector<ContourSegment> contour;    // 2-D: the 50 % level
  std::vector<double> crossings;          // 1-D: axis values where the rate crosses 50 %
};

// The statistics of one evaluated point.
MapCell SummarizeCell(const CellStats& stats);

// The cell at `node` as the bilinear blend of four evaluated corner cells (weights sum to 1); the
// most-failing criterion is the heaviest corner's. Marked not evaluated, without an interval.
MapCell BlendCells(const std::array<const MapCell*, 4>& corners, const std::array<double, 4>& weights);

// Marching squares on values[i * ny + j] at (xs[i], ys[j]), level `level`; the ambiguous saddle is
// resolved by the cell's mean. A cell with a NaN corner (a point not run) has no segment. Segment ends are linear interpolations along cell edges.
std::vector<ContourSegment> MarchingSquares(const std::vector<double>& xs, const std::vector<double>& ys,
                                            const std::vector<double>& values, double level);
// Positions along xs where values cross `level` (linear interpolation; exact hits once); none
// between a point and a NaN neighbour (not run).
std::vector<double> LevelCrossings(const std::vector<double>& xs, const std::vector<double>& values, double level);

// Computes contour (2-D) or crossings (1-D) of map->cells' success rates.
void ComputeBoundary(const Grid& grid, SuccessMap* map);

nlohmann::json SuccessMapJson(const Grid& grid, const SuccessMap& map);
// The pieces of SuccessMapJson, for writing it row by row (sweeps/sweep_files.h): the names of the
// per-point fields, field `field`'s entry for row i (2-D: an array over j; 1-D: the value), and
// the boundary (contour_50 in 2-D, crossings_50 in 1-D).
const std::vector<std::string>& SuccessMapFieldNames();
nlohmann::json SuccessMapRow(const Grid& grid, const SuccessMap& map, std::size_t field, int i);
nlohmann::json SuccessMapBoundaryJson(const Grid& grid, const SuccessMap& map);
// The name and the boundary only (an interrupted large sweep: sweeps/sweep.h, MapsLeftOut).
nlohmann::json SuccessMapBoundaryOnlyJson(const Grid& grid, const SuccessMap& map);
// The columns of sweep_cells.csv (the header and the sidecar sweep_cells.schema.json); version 2
// has the header on the first line (1 had a "#" comment line above it).
inline constexpr int kSweepCellsSchemaVersion = 2;
TableSchema SweepCellsSchema(const Grid& grid);
// The sweep_cells.csv row of `node` in map `m`, appended to *out.
void AppendSweepCellRow(const Grid& grid, const SuccessMap& m, std::size_t node, std::string* out);
// One row per node and variant, with the axis values.
std::string SuccessMapsCsv(const Grid& grid, const std::vector<SuccessMap>& maps);

}  // namespace perch
