#include "sweeps/success_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include "engine/core/format.h"
#include "engine/core/statistics.h"

namespace perch {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void Quantiles(std::vector<double> values, double* median, double* p95) {
  if (values.empty()) {
    *median = *p95 = kNaN;
    return;
  }
  std::sort(values.begin(), values.end());
  *median = EstimateQuantile(values, 0.5).value;
  *p95 = EstimateQuantile(values, 0.95).value;
}

nlohmann::json NumberOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::string CsvNumber(double v) { return std::isfinite(v) ? FormatDouble(v) : ""; }

}  // namespace

MapCell SummarizeCell(const CellStats& stats) {
  MapCell cell;
  cell.evaluated = true;
  cell.samples = stats.samples;
  cell.successes = stats.successes;
  cell.success_rate = stats.SuccessRate();
  const Interval w = WilsonInterval(stats.successes, stats.samples);
  cell.wilson_lower = w.lower;
  cell.wilson_upper = w.upper;
  Quantiles(stats.contact_u_mps, &cell.median_u_mps, &cell.p95_u_mps);
  Quantiles(stats.contact_abs_w_mps, &cell.median_abs_w_mps, &cell.p95_abs_w_mps);
  std::int64_t worst = 0;
  cell.most_failing = "none";
  // Ties go to the first in criterion order, so the choice is deterministic.
  for (std::size_t c = 0; c < kCriterionCount; ++c) {
    if (stats.criterion_failures[c] > worst) {
      worst = stats.criterion_failures[c];
      cell.most_failing = ToString(Criterion(c));
    }
  }
  if (stats.no_contact > worst) cell.most_failing = "no_contact";
  if (stats.samples == 0 && stats.invalid > 0) cell.most_failing = "invalid_sample";  // no rate: NaN
  return cell;
}

MapCell BlendCells(const std::array<const MapCell*, 4>& corners, const std::array<double, 4>& weights) {
  MapCell cell;
  cell.evaluated = false;
  cell.success_rate = cell.median_u_mps = cell.p95_u_mps = cell.median_abs_w_mps = cell.p95_abs_w_mps = 0.0;
  cell.wilson_lower = cell.wilson_upper = kNaN;
  std::size_t heaviest = 0;
  for (std::size_t c = 0; c < 4; ++c) {
    const MapCell& m = *corners[c];
    cell.success_rate += weights[c] * m.success_rate;
    cell.median_u_mps += weights[c] * m.median_u_mps;
    cell.p95_u_mps += weights[c] * m.p95_u_mps;
    cell.median_abs_w_mps += weights[c] * m.median_abs_w_mps;
    cell.p95_abs_w_mps += weights[c] * m.p95_abs_w_mps;
    if (weights[c] > weights[heaviest]) heaviest = c;
  }
  cell.most_failing = corners[heaviest]->most_failing;
  return cell;
}

std::vector<ContourSegment> MarchingSquares(const std::vector<double>& xs, const std::vector<double>& ys,
                                            const std::vector<double>& values, double level) {
  std::vector<ContourSegment> segments;
  const std::size_t nx = xs.size(), ny = ys.size();
  if (nx < 2 || ny < 2 || values.size() != nx * ny) return segments;
  auto v = [&](std::size_t i, std::size_t j) { return values[i * ny + j]; };
  for (std::size_t i = 0; i + 1 < nx; ++i) {
    for (std::size_t j = 0; j + 1 < ny; ++j) {
      // Corners counter-clockwise: 0 (i, j), 1 (i+1, j), 2 (i+1, j+1), 3 (i, j+1).
      const std::array<double, 4> cv = {v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)};
      if (std::any_of(cv.begin(), cv.end(), [](double value) { return std::isnan(value); })) continue;
      const std::array<std::array<double, 2>, 4> cp = {{{xs[i], ys[j]}, {xs[i + 1], ys[j]},
                                                        {xs[i + 1], ys[j + 1]}, {xs[i], ys[j + 1]}}};
      int mask = 0;
      for (int c = 0; c < 4; ++c) mask |= (cv[c] >= level ? 1 : 0) << c;
      if (mask == 0 || mask == 15) continue;
      // Point on edge e (from corner e to corner e+1) where the value equals the level.
      auto edge = [&](int e) {
        int a = e, b = (e + 1) % 4;
        // From the lower corner always, so the cell on the other side of the edge gives the same bits
        // and the contour's segments join exactly.
        if (cp[b] < cp[a]) std::swap(a, b);
        const double t = (level - cv[a]) / (cv[b] - cv[a]);
        return std::array<double, 2>{cp[a][0] + t * (cp[b][0] - cp[a][0]), cp[a][1] + t * (cp[b][1] - cp[a][1])};
      };
      // Edges crossed: those whose two corners are on different sides.
      std::vector<int> crossed;
      for (int e = 0; e < 4; ++e) {
        if (((mask >> e) & 1) != ((mask >> ((e + 1) % 4)) & 1)) crossed.push_back(e);
      }
      if (crossed.size() == 2) {
        segments.push_back({edge(crossed[0]), edge(crossed[1])});
      } else {  // saddle (mask 5 or 10): four crossed edges
        const double mean = (cv[0] + cv[1] + cv[2] + cv[3]) / 4.0;
        const bool centre_high = mean >= level;
        // Corner 0 high (mask 5) with a low centre: corners 0 and 2 are cut off separately.
        const bool cut_around_0 = (mask == 5) != centre_high;
        if (cut_around_0) {
          segments.push_back({edge(3), edge(0)});
          segments.push_back({edge(1), edge(2)});
        } else {
          segments.push_back({edge(0), edge(1)});
          segments.push_back({edge(2), edge(3)});
        }
      }
    }
  }
  return segments;
}

std::vector<double> LevelCrossings(const std::vector<double>& xs, const std::vector<double>& values, double level) {
  std::vector<double> out;
  for (std::size_t i = 0; i + 1 < xs.size() && i + 1 < values.size(); ++i) {
    if (std::isnan(values[i]) || std::isnan(values[i + 1])) continue;
    const bool a = values[i] >= level, b = values[i + 1] >= level;
    if (a == b) continue;
    const double t = (level - values[i]) / (values[i + 1] - values[i]);
    out.push_back(xs[i] + t * (xs[i + 1] - xs[i]));
  }
  return out;
}

void ComputeBoundary(const Grid& grid, SuccessMap* map) {
  std::vector<double> xs, ys, rates;
  for (int i = 0; i < grid.points(0); ++i) xs.push_back(grid.axes()[0].Value(i));
  for (const MapCell& c : map->cells) rates.push_back(c.success_rate);
  map->contour.clear();
  map->crossings.clear();
  if (grid.dimensions() == 1) {
    map->crossings = LevelCrossings(xs, rates, 0.5);
    return;
  }
  for (int j = 0; j < grid.points(1); ++j) ys.push_back(grid.axes()[1].Value(j));
  map->contour = MarchingSquares(xs, ys, rates, 0.5);
}

const std::vector<std::string>& SuccessMapFieldNames() {
  static const std::vector<std::string> names = {"success_rate",     "wilson_lower",  "wilson_upper",
                                                 "median_u_mps",     "p95_u_mps",     "median_abs_w_mps",
                                                 "p95_abs_w_mps",    "evaluated",     "samples",
                                                 "most_failing"};
  return names;
}

nlohmann::json SuccessMapRow(const Grid& grid, const SuccessMap& map, std::size_t field, int i) {
  auto value = [&](const MapCell& c) -> nlohmann::json {
    switch (field) {
      case 0: return NumberOrNull(c.success_rate);
      case 1: return NumberOrNull(c.wilson_lower);
      case 2: return NumberOrNull(c.wilson_upper);
      case 3: return NumberOrNull(c.median_u_mps);
      case 4: return NumberOrNull(c.p95_u_mps);
      case 5: return NumberOrNull(c.median_abs_w_mps);
      case 6: return NumberOrNull(c.p95_abs_w_mps);
      case 7: return c.evaluated;
      case 8: return c.samples;
      default: return c.most_failing.empty() ? nlohmann::json(nullptr) : nlohmann::json(c.most_failing);
    }
  };
  if (grid.dimensions() == 1) return value(map.cells[grid.Node(i, 0)]);
  nlohmann::json row = nlohmann::json::array();
  for (int jj = 0; jj < grid.points(1); ++jj) row.push_back(value(map.cells[grid.Node(i, jj)]));
  return row;
}

nlohmann::json SuccessMapBoundaryJson(const Grid& grid, const SuccessMap& map) {
  if (grid.dimensions() == 1) return map.crossings;
  nlohmann::json segments = nlohmann::json::array();
  for (const ContourSegment& s : map.contour) segments.push_back({{s.a[0], s.a[1]}, {s.b[0], s.b[1]}});
  return segments;
}

nlohmann::json SuccessMapBoundaryOnlyJson(const Grid& grid, const SuccessMap& map) {
  nlohmann::json j;
  j["name"] = map.variant;
  j[grid.dimensions() == 2 ? "contour_50" : "crossings_50"] = SuccessMapBoundaryJson(grid, map);
  return j;
}

nlohmann::json SuccessMapJson(const Grid& grid, const SuccessMap& map) {
  nlohmann::json j;
  j["name"] = map.variant;
  // Nested [i][j] for 2-D, flat [i] for 1-D, as a plotting library expects.
  const std::vector<std::string>& names = SuccessMapFieldNames();
  for (std::size_t f = 0; f < names.size(); ++f) {
    nlohmann::json rows = nlohmann::json::array();
    for (int i = 0; i < grid.points(0); ++i) rows.push_back(SuccessMapRow(grid, map, f, i));
    j[names[f]] = rows;
  }
  j[grid.dimensions() == 2 ? "contour_50" : "crossings_50"] = SuccessMapBoundaryJson(grid, map);
  return j;
}

TableSchema SweepCellsSchema(const Grid& grid) {
  TableSchema schema;
  schema.name = "perch sweep cells";
  schema.version = kSweepCellsSchemaVersion;
  schema.description =
      "One row per grid point and controller. evaluated = 0 marks a point filled from a settled coarse cell "
      "(adaptive), or, with an empty success_rate and most_failing, a point that did not run (an interrupted "
      "sweep); an empty cell is a value that is not available.";
  schema.primary_key = {"controller", "i", "j"};
  const std::string first = grid.axes()[0].TargetName();
  const std::string second = grid.dimensions() == 2 ? grid.axes()[1].TargetName() : std::string("unused");
  schema.fields = {
      {"controller", "string", "controller variant name", "", {}},
      {"i", "integer", "grid index along the first axis", "", {}},
      {"j", "integer", "grid index along the second axis (0 for a 1-D sweep)", "", {}},
      NumberField(first, "value of the first swept error at this point"),
      grid.dimensions() == 2 ? NumberField(second, "value of the second swept error at this point")
                             : TableField{second, "number", "empty: a 1-D sweep has no second axis", "", {}},
      {"evaluated", "integer", "1 when the point ran, 0 when filled or not run", "", {"0", "1"}},
      {"samples", "integer", "valid samples at this point", "", {}},
      {"successes", "integer", "successful samples at this point", "", {}},
      {"success_rate", "number", "successes / samples", "1", {}},
      {"wilson_lower", "number", "lower end of the 95 % Wilson interval of the success rate", "1", {}},
      {"wilson_upper", "number", "upper end of the 95 % Wilson interval of the success rate", "1", {}},
      NumberField("median_u_mps", "median normal speed at contact"),
      NumberField("p95_u_mps", "95th percentile of the normal speed at contact"),
      NumberField("median_abs_w_mps", "median |tangential speed| at contact"),
      NumberField("p95_abs_w_mps", "95th percentile of |tangential speed| at contact"),
      {"most_failing", "string", "the criterion that failed most often at this point", "", {}}};
  return schema;
}

void AppendSweepCellRow(const Grid& grid, const SuccessMap& m, std::size_t node, std::string* out) {
  const MapCell& c = m.cells[node];
  const int i = grid.I(node), j = grid.J(node);
  std::ostringstream row;
  row << m.variant << ',' << i << ',' << j << ',' << FormatDouble(grid.axes()[0].Value(i)) << ','
      << (grid.dimensions() == 2 ? FormatDouble(grid.axes()[1].Value(j)) : std::string()) << ','
      << (c.evaluated ? 1 : 0) << ',' << c.samples << ',' << c.successes << ',' << CsvNumber(c.success_rate) << ','
      << CsvNumber(c.wilson_lower) << ',' << CsvNumber(c.wilson_upper) << ',' << CsvNumber(c.median_u_mps) << ','
      << CsvNumber(c.p95_u_mps) << ',' << CsvNumber(c.median_abs_w_mps) << ',' << CsvNumber(c.p95_abs_w_mps) << ','
      << c.most_failing << '\n';
  *out += row.str();
}

std::string SuccessMapsCsv(const Grid& grid, const std::vector<SuccessMap>& maps) {
  std::string out = CsvHeader(SweepCellsSchema(grid)) + '\n';
  for (const SuccessMap& m : maps) {
    for (std::size_t node = 0; node < grid.node_count(); ++node) AppendSweepCellRow(grid, m, node, &out);
  }
  return out;
}

}  // namespace perch
