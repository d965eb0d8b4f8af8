// sweep.json and sweep_cells.csv written row by row, so that writing a sweep's results needs
// memory for one grid row, not for the grid (issue 25 item 4); the bytes are those of
// SweepJson(...).dump(1) + "\n" and SuccessMapsCsv, written atomically (reports/files/streamed_file.h).
#pragma once

#include <string>

#include "engine/core/status.h"
#include "sweeps/sweep.h"

namespace perch {

Status WriteSweepJson(const std::string& path, const Study& study, const Grid& grid, const SweepOptions& options,
                      const SweepResult& result);
// The CSV only; the caller writes the schema sidecar (SweepCellsSchema). `only_points_that_ran`
// (MapsLeftOut): the rows of points neither evaluated nor filled are left out.
Status WriteSweepCellsCsv(const std::string& path, const Grid& grid, const std::vector<SuccessMap>& maps,
                          bool only_points_that_ran = false);

}  // namespace perch
