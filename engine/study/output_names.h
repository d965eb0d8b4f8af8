// The file names perch derives from a study's names (simulate's trace_<case>_<controller>.csv, a
// sweep's map_<controller>[_most_failing].png, the tuner's tune_convergence_<controller>.png, the
// report's own OpenLoop run), and the rule that no two of them coincide: a study whose names would
// give two outputs one file, or take a name perch's outputs use, is refused when it is read, before
// anything runs, so that no output silently replaces another (issue 25 item 10).
#pragma once

#include <string>

#include "engine/core/status.h"
#include "engine/study/study.h"

namespace perch {

// The controller the HTML report adds for its paper figures (the plan flown without feedback).
inline constexpr char kOpenLoopControllerName[] = "OpenLoop";

// A controller's name where only letters and digits are safe in a file name (figures.py's
// tune_convergence_<stem>.png): every other ASCII byte becomes '_' (bytes of UTF-8 stay).
std::string FileStem(const std::string& name);

// Bad input naming the names and the file they would share, or Ok.
Status CheckOutputNames(const Study& study);

}  // namespace perch
