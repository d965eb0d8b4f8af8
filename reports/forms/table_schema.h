// The sidecar of every CSV perch writes: a Frictionless Table Schema (https://specs.frictionlessdata.io/table-schema/,
// "$schema" https://datapackage.org/profiles/2.0/tableschema.json) beside the file, records.csv ->
// records.schema.json. The CSV holds its header on its first line and nothing but rows below; the
// units, types, descriptions and the perch schema version live here. Each writer builds its
// TableSchema once and derives both the header line and the sidecar from it, so they cannot differ.
#pragma once

#include <string>
#include <vector>

namespace perch {

struct TableField {
  std::string name;         // the CSV column
  std::string type;         // Table Schema type: "integer", "number", "string"
  std::string description;
  std::string unit;         // SI unit ("m/s"), empty for none; a custom field property ("unit")
  std::vector<std::string> values;  // constraints.enum when not empty
};

struct TableSchema {
  std::string name;         // "perch records"
  int version = 0;          // perch's schema version of this file kind ("perch_schema_version")
  std::string description;  // what one row is
  std::vector<TableField> fields;
  std::vector<std::string> primary_key;
};

// The header line (field names joined by commas), without newline.
std::string CsvHeader(const TableSchema& schema);

// The sidecar's JSON text (ends with a newline). An empty cell is a missing value ("missingValues": [""]).
std::string TableSchemaJson(const TableSchema& schema);

// The sidecar's name for a CSV path: "DIR/records.csv" and "DIR/records.csv.zst" -> "DIR/records.schema.json";
// a name without ".csv" gets ".schema.json" appended.
std::string SchemaSidecarPath(const std::string& csv_path);

// The unit a column name carries in its suffix ("u_mps" -> "m/s", "margin_pitch_rad" -> "rad"); empty when none.
std::string UnitOfColumn(const std::string& name);

// A number column whose unit is its name's suffix.
TableField NumberField(const std::string& name, const std::string& description);

}  // namespace perch
