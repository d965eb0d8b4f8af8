// The columns of one run's result, from outcome to message: the tail of every row of records.csv
// (reports/files/records_csv.h) and of cases.csv (reports/forms/case_report.h), described once.
#pragma once

#include <vector>

#include "reports/forms/table_schema.h"

namespace perch {

std::vector<TableField> RunResultFields();

}  // namespace perch
