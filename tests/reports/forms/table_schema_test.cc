// reports/forms/table_schema.h and the schemas of the CSV writers: the header on the first line is the
// sidecar's field names, units follow the column names, and the sidecar is a Table Schema.
#include "reports/forms/table_schema.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "reports/forms/case_report.h"
#include "reports/files/records_csv.h"
#include "reports/files/trace_csv.h"

namespace perch {
namespace {

TEST(TableSchemaTest, HeaderIsTheFieldNamesAndTheSidecarATableSchema) {
  TableSchema schema;
  schema.name = "t";
  schema.version = 3;
  schema.fields = {NumberField("u_mps", "speed"), {"name", "string", "a name", "", {"a", "b"}}};
  EXPECT_EQ(CsvHeader(schema), "u_mps,name");
  const nlohmann::json j = nlohmann::json::parse(TableSchemaJson(schema));
  EXPECT_EQ(j.at("$schema"), "https://datapackage.org/profiles/2.0/tableschema.json");
  EXPECT_EQ(j.at("perch_schema_version"), 3);
  EXPECT_EQ(j.at("missingValues"), nlohmann::json::array({""}));
  EXPECT_EQ(j.at("fields")[0].at("unit"), "m/s");
  EXPECT_EQ(j.at("fields")[0].at("type"), "number");
  EXPECT_FALSE(j.at("fields")[1].contains("unit"));
  EXPECT_EQ(j.at("fields")[1].at("constraints").at("enum"), nlohmann::json::array({"a", "b"}));
}

TEST(TableSchemaTest, SidecarNamesAndUnitsFromColumnNames) {
  EXPECT_EQ(SchemaSidecarPath("dir/records.csv"), "dir/records.schema.json");
  EXPECT_EQ(SchemaSidecarPath("dir/records.csv.zst"), "dir/records.schema.json");
  EXPECT_EQ(SchemaSidecarPath("traces/GTC_success.csv"), "traces/GTC_success.schema.json");
  EXPECT_EQ(SchemaSidecarPath("out.txt"), "out.txt.schema.json");
  EXPECT_EQ(UnitOfColumn("q_radps"), "rad/s");
  EXPECT_EQ(UnitOfColumn("pitch_accel_radps2"), "rad/s^2");
  EXPECT_EQ(UnitOfColumn("d_inertia_kgm2"), "kg m^2");
  EXPECT_EQ(UnitOfColumn("moment_command_Nm"), "N m");
  EXPECT_EQ(UnitOfColumn("d_drag_coefficient_Nspm"), "N s/m");
  EXPECT_EQ(UnitOfColumn("margin_contact_time_s"), "s");
  EXPECT_EQ(UnitOfColumn("controller"), "");
}

// Every writer starts with its schema's header, not with a comment line.
TEST(TableSchemaTest, WritersStartWithTheHeaderOfTheirSchema) {
  const std::vector<PerturbationTarget> columns = {PerturbationTarget::kU0, PerturbationTarget::kMass};
  RecordsLayout layout;
  layout.columns = columns;
  EXPECT_EQ(RecordsCsvPreamble(layout), CsvHeader(RecordsSchema(layout)) + "\n");
  EXPECT_TRUE(RecordsCsvPreamble(layout).starts_with("sample,controller,d_u0_mps,d_mass_kg,outcome,success,"));
  EXPECT_EQ(TraceCsv({}, {}), CsvHeader(TraceSchema({})) + "\n");
  EXPECT_EQ(TraceCsv({}, {"observer_x_N"}), CsvHeader(TraceSchema({"observer_x_N"})) + "\n");
  EXPECT_EQ(RecordsSchema(layout).version, 2);
  EXPECT_EQ(TraceSchema({}).version, 2);
  EXPECT_EQ(CasesSchema().version, 2);
  std::vector<PerturbationTarget> parsed;
  const Status header = ParseRecordsHeader(RecordsCsvHeader(layout), &parsed);
  EXPECT_TRUE(header.ok()) << header.message;
  EXPECT_EQ(parsed, columns);
}

}  // namespace
}  // namespace perch
