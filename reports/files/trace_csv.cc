#include "reports/files/trace_csv.h"

#include <sstream>

#include "engine/core/format.h"
#include "reports/forms/controller_state_fields.h"

namespace perch {

TableSchema TraceSchema(const std::vector<std::string>& state_names) {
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
  for (TableField& f : ControllerStateFields(state_names, "state of the controller's memory at that time")) {
    schema.fields.push_back(std::move(f));
  }
  return schema;
}

std::string TraceCsv(const std::vector<TraceRow>& rows, const std::vector<std::string>& state_names) {
  std::ostringstream out;
  out << CsvHeader(TraceSchema(state_names)) << '\n';
  for (const TraceRow& row : rows) {
    out << FormatDouble(row.time_s);
    for (double v : row.state) out << ',' << FormatDouble(v);
    const ReferencePoint& r = row.control.reference;
    for (double v : {r.time_s, r.x_m, r.z_m, r.u_mps, r.w_mps, r.pitch_rad, r.pitch_rate_radps,
                     row.control.pitch_command_rad, row.control.command.thrust_N, row.control.command.moment_Nm}) {
      out << ',' << FormatDouble(v);
    }
    for (double v : row.rotor_command_radps) out << ',' << FormatDouble(v);
    // Every row of a law with memory holds all its states; a cell stays empty only if one did not.
    for (std::size_t i = 0; i < state_names.size(); ++i) {
      out << ',';
      if (row.controller_state.size() == state_names.size()) out << FormatDouble(row.controller_state[i]);
    }
    out << '\n';
  }
  return out.str();
}

}  // namespace perch
