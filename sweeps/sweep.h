// Running a study's sweep: every point of the grid (uniform), or adaptive refinement that starts
// from a coarse grid and halves the spacing only inside cells that are not settled (corners that
// disagree, a rate strictly between 0 and 1, or an inner Monte Carlo interval still wide; and,
// with sweep.seed_with_sensitivities, a success boundary linearised from the sensitivities that
// passes through the cell: sweeps/sensitivity_seed.h), down to the grid's full resolution; then
// the per-variant success maps and the sweep's JSON.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/core/status.h"
#include "engine/run_control.h"
#include "engine/study/study.h"
#include "sweeps/grid.h"
#include "sweeps/sensitivity_seed.h"
#include "sweeps/success_map.h"

namespace perch {

struct SweepOptions {
  bool adaptive = false;
  RunControl control{.block_size = 256};  // the grid's (sweeps/grid.h)
  std::string records_path;  // when set, every run is streamed there (reports/files/records_csv.h)
  // The memory the sweep may plan on (sweeps/sweep_memory.h); 0: the machine's available memory.
  std::uint64_t memory_budget_bytes = 0;
};

struct SweepResult {
  std::vector<SuccessMap> maps;   // one per controller variant
  std::vector<bool> evaluated;    // per node
  std::uint64_t nodes_evaluated = 0;
  std::uint64_t samples = 0;          // samples run (each through every variant)
  std::uint64_t uniform_samples = 0;  // what the uniform grid of the same resolution needs
  std::vector<std::uint64_t> nodes_per_level;  // adaptive: coarse grid first
  // Adaptive with sweep.seed_with_sensitivities: the seed (one model or note per variant) and the
  // squares refined because of it alone (the plain rule found them settled), per level and in all.
  bool seeded = false;
  SensitivitySeed seed;
  std::vector<std::uint64_t> seed_only_squares_per_level;
  std::uint64_t seed_only_squares = 0;
  // Adaptive with sweep.seed_with_sensitivities on a grid with an axis over a controller option:
  // why there is no seed (the sensitivities are with respect to perturbations only), for the
  // caller to tell the user; empty otherwise.
  std::string seed_notice;
  bool interrupted = false;
  double wall_seconds = 0.0;
  int threads = 0;
};

// Bad input when the study has no sweep (study.sweep.enabled() false), naming what it needs.
Status RequireSweep(const Study& study);

// The study must have a sweep (RequireSweep) whose memory estimate fits options.memory_budget_bytes
// (CheckSweepMemory: bad input before anything runs otherwise). A failure
// when the records file cannot be written; an interrupted sweep is ok with result->interrupted set
// (maps partial).
Status RunSweep(const Study& study, const SweepOptions& options, SweepResult* result);

// An interrupted sweep on a grid of more than this many points writes no per-point maps into
// sweep.json (each variant keeps its name and boundary, and "maps_left_out" says why) and only the
// points that ran (or were filled) into sweep_cells.csv: writing every empty point of a large grid
// would take far longer than the second a SIGINT or SIGTERM is answered in (issue 25 item 4).
inline constexpr std::size_t kInterruptedMapPointLimit = 65536;
bool MapsLeftOut(const Grid& grid, const SweepResult& result);

// sweep.json: axes, mode, run counts, and every variant's maps and boundary (a whole grid's worth
// of JSON values: perch sweep writes it row by row instead, sweeps/sweep_files.h).
nlohmann::json SweepJson(const Study& study, const Grid& grid, const SweepOptions& options,
                         const SweepResult& result);
// The same without "variants".
nlohmann::json SweepJsonHead(const Study& study, const Grid& grid, const SweepOptions& options,
                             const SweepResult& result);
// A few lines for the terminal: per variant the share of the grid that succeeds, and the run counts.
std::string SweepSummaryText(const Study& study, const Grid& grid, const SweepOptions& options,
                             const SweepResult& result);

}  // namespace perch
