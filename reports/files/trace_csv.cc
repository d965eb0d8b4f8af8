#include "reports/files/trace_csv.h"

#include <sstream>

#include "engine/core/format.h"

namespace perch {

TableSchema TraceSchema() {
  TableSchema schema;
  schema.name = "perch trace";
  schema.version = kTraceSchemaVersion;
  schema.description = "One row per trace point of a single run: the state, the reference at that time and the "
                       "commands. Ground frame, x towards the wall, z up, pitch positive nose-up.";
  schema.primary_key = {"time_s"};
  const auto add = [&](const std::string& name, const std::string& description) {
    schema.fields.push_back(NumberField(name, description));
  };
  add("time_s", "time since the start of the run");
  for (const char* name : {"x_m", "z_m", "pitch_rad", "u_mps", "w_mps", "q_radps"}) add(name, std::string("state: ") + name);
  for (int i = 1; i <= 4; ++i) add("rotor" + std::to_string(i) + "_radps", "state: rotor " + std::to_string(i) + " speed");
  add("ref_time_s", "time of the reference point the controller tracks");
  for (const char* name : {"ref_x_m", "ref_z_m", "ref_u_mps", "ref_w_mps", "ref_pitch_rad", "ref_pitch_rate_radps"}) {
    add(name, std::string("reference: ") + (name + 4));
  }
  add("pitch_command_rad", "commanded pitch");
  add("thrust_command_N", "commanded collective thrust");
  add("moment_command_Nm", "commanded pitch moment");
  for (int i = 1; i <= 4; ++i) {
    add("rotor" + std::to_string(i) + "_command_radps", "commanded speed of rotor " + std::to_string(i) + " (mixer output)");
  }
  return schema;
}

std::string TraceCsv(const std::vector<TraceRow>& rows) {
  std::ostringstream out;
  out << CsvHeader(TraceSchema()) << '\n';
  for (const TraceRow& row : rows) {
    out << FormatDouble(row.time_s);
    for (double v : row.state) out << ',' << FormatDouble(v);
    const ReferencePoint& r = row.control.reference;
    for (double v : {r.time_s, r.x_m, r.z_m, r.u_mps, r.w_mps, r.pitch_rad, r.pitch_rate_radps,
                     row.control.pitch_command_rad, row.control.command.thrust_N, row.control.command.moment_Nm}) {
      out << ',' << FormatDouble(v);
    }
    for (double v : row.rotor_command_radps) out << ',' << FormatDouble(v);
    out << '\n';
  }
  return out.str();
}

}  // namespace perch
