// How much memory a run may plan on: the machine's available memory (/proc/meminfo MemAvailable,
// else sysconf's available pages), and the up-front check that refuses a run whose estimate does
// not fit, so that a large input ends in a message before anything runs instead of a bad_alloc
// (or the kernel's OOM killer) halfway through (issue 25 item 4).
#pragma once

#include <cstdint>
#include <string>

#include "engine/core/status.h"

namespace perch {

// Bytes available for new allocations now: MemAvailable from /proc/meminfo, else
// sysconf(_SC_AVPHYS_PAGES) * page size; 0 when neither can be read (then no check refuses).
std::uint64_t AvailableMemoryBytes();

// "1.6 GiB (1717986918 bytes)": a byte count as people read it, with the exact figure.
std::string ShowBytes(std::uint64_t bytes);

// Ok when `estimate_bytes` fits `budget_bytes` (0: AvailableMemoryBytes(); still 0: unknown, ok);
// else bad input naming `what` (e.g. "sweep grid 4097 x 4097 with 4 controllers"), the estimate,
// the budget and `how` (how the estimate was made and how to shrink it).
Status CheckMemoryBudget(const std::string& what, std::uint64_t estimate_bytes, std::uint64_t budget_bytes,
                         const std::string& how);

}  // namespace perch
