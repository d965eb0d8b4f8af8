// The optional columns of a law with memory (controllers/controller.h): one "controller_<state>"
// column per state the law declares, its unit from the name's suffix ("observer_x_N" -> "N"). The
// tail of records.csv (the states at the end of the run, reports/files/records_csv.h) and of a
// trace CSV (the states over time, reports/files/trace_csv.h), described once.
#pragma once

#include <string>
#include <vector>

#include "controllers/controller.h"
#include "reports/forms/table_schema.h"

namespace perch {

// The law's state names in Outcome::controller_state's order: continuous, then discrete.
std::vector<std::string> StateNames(const ControllerStates& states);

// "controller_<name>". An underscore, not a dot: numpy.genfromtxt(names=True) deletes dots from
// names, and every perch CSV must read there with its sidecar's names (tests/reports/files/csv_readers_test.py).
std::string ControllerStateColumn(const std::string& state_name);

// One number column per name, in order; `what` says what a row's value is.
std::vector<TableField> ControllerStateFields(const std::vector<std::string>& state_names, const std::string& what);

}  // namespace perch
