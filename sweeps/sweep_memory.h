// What a sweep keeps in memory, bounded and estimated up front (issue 25 item 4). Runs are not
// kept: they stream to records.csv as they finish, and each grid point's statistics are summarised
// into its map cells as soon as its last sample is in (only the point in flight holds its contact
// speeds). What stays is one MapCell per point and controller, the adaptive bookkeeping and the
// 50 % boundary; sweep.json and sweep_cells.csv are written row by row. RunSweep and perch sweep
// refuse, before anything runs, a grid whose estimate does not fit the machine's available memory.
#pragma once

#include <cstdint>

#include "engine/core/status.h"
#include "engine/study/study.h"

namespace perch {

// The documented bounds (README "Sweeps", docs/study-format.md): bytes per grid point and
// controller (its MapCell, its success rate for the boundary, and up to two boundary segments),
// bytes per grid point whatever the controllers (node lists, flags, squares of the refinement),
// bytes per inner sample and controller for the point in flight (its contact speeds and their
// sorted copies), and a fixed allowance for the rest of the process (study, threads, blocks).
inline constexpr std::uint64_t kSweepBytesPerPointAndController = 192;
inline constexpr std::uint64_t kSweepBytesPerPoint = 64;
inline constexpr std::uint64_t kSweepBytesPerInnerSample = 48;
inline constexpr std::uint64_t kSweepFixedBytes = std::uint64_t{64} << 20;
// A grid with an axis over a controller option builds the controllers once per distinct value
// (sweeps/grid.h); this is allowed per such build and controller.
inline constexpr std::uint64_t kSweepBytesPerControllerBuild = 4096;

// The estimate of a study's sweep (study.sweep enabled), in bytes.
std::uint64_t EstimateSweepBytes(const Study& study);

// Ok when the estimate fits `budget_bytes` (0: the machine's available memory); else bad input
// whose message gives the grid, the estimate and the budget.
Status CheckSweepMemory(const Study& study, std::uint64_t budget_bytes);

}  // namespace perch
