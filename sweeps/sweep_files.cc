#include "sweeps/sweep_files.h"

#include <algorithm>

#include "reports/files/streamed_file.h"

namespace perch {
namespace {

constexpr std::size_t kFlushBytes = std::size_t{1} << 20;

std::string DumpAt(const nlohmann::json& value, int spaces) { return DumpNested(value, 1, spaces); }

// One variant's object at depth 2 (an element of the top-level "variants"), its keys in
// nlohmann's (sorted) order, the per-point fields a row at a time.
Status WriteVariant(const Grid& grid, const SuccessMap& map, StreamedFile* file) {
  const std::vector<std::string>& fields = SuccessMapFieldNames();
  std::vector<std::string> keys = fields;
  const std::string boundary = grid.dimensions() == 2 ? "contour_50" : "crossings_50";
  keys.push_back(boundary);
  keys.push_back("name");
  std::sort(keys.begin(), keys.end());
  std::string out = "{\n";
  for (std::size_t k = 0; k < keys.size(); ++k) {
    out += std::string(3, ' ') + nlohmann::json(keys[k]).dump() + ": ";
    if (keys[k] == "name") {
      out += nlohmann::json(map.variant).dump();
    } else if (keys[k] == boundary) {
      out += DumpAt(SuccessMapBoundaryJson(grid, map), 3);
    } else {
      const std::size_t f = static_cast<std::size_t>(std::find(fields.begin(), fields.end(), keys[k]) - fields.begin());
      out += "[\n";
      for (int i = 0; i < grid.points(0); ++i) {
        out += std::string(4, ' ') + DumpAt(SuccessMapRow(grid, map, f, i), 4);
        out += i + 1 < grid.points(0) ? ",\n" : "\n";
        if (Status s = file->Append(out); !s.ok()) return s;
        out.clear();
      }
      out += std::string(3, ' ') + "]";
    }
    out += k + 1 < keys.size() ? ",\n" : "\n";
  }
  out += std::string(2, ' ') + "}";
  return file->Append(out);
}

}  // namespace

Status WriteSweepJson(const std::string& path, const Study& study, const Grid& grid, const SweepOptions& options,
                      const SweepResult& result) {
  nlohmann::json head = SweepJsonHead(study, grid, options, result);
  head["variants"] = nlohmann::json::array();
  std::string before, after;
  SplitAtEmptyArray(head, "variants", 1, &before, &after);
  StreamedFile file;
  if (Status s = file.Open(path); !s.ok()) return s;
  if (Status s = file.Append(before + (result.maps.empty() ? "[]" : "[\n")); !s.ok()) return s;
  for (std::size_t k = 0; k < result.maps.size(); ++k) {
    if (Status s = file.Append(std::string(2, ' ')); !s.ok()) return s;
    Status s = MapsLeftOut(grid, result) ? file.Append(DumpAt(SuccessMapBoundaryOnlyJson(grid, result.maps[k]), 2))
                                         : WriteVariant(grid, result.maps[k], &file);
    if (!s.ok()) return s;
    if (Status s = file.Append(k + 1 < result.maps.size() ? ",\n" : "\n ]"); !s.ok()) return s;
  }
  if (Status s = file.Append(after + "\n"); !s.ok()) return s;
  return file.Commit();
}

Status WriteSweepCellsCsv(const std::string& path, const Grid& grid, const std::vector<SuccessMap>& maps,
                          bool only_points_that_ran) {
  StreamedFile file;
  if (Status s = file.Open(path); !s.ok()) return s;
  std::string rows = CsvHeader(SweepCellsSchema(grid)) + '\n';
  for (const SuccessMap& m : maps) {
    // No cells: stopped before they were laid out (SuccessMap::cells), so no point to write.
    for (std::size_t node = 0; node < std::min(grid.node_count(), m.cells.size()); ++node) {
      if (only_points_that_ran && m.cells[node].not_run()) continue;
      AppendSweepCellRow(grid, m, node, &rows);
      if (rows.size() < kFlushBytes) continue;
      if (Status s = file.Append(rows); !s.ok()) return s;
      rows.clear();
    }
  }
  if (Status s = file.Append(rows); !s.ok()) return s;
  return file.Commit();
}

}  // namespace perch
