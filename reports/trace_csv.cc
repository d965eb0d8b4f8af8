#include "reports/trace_csv.h"

#include <sstream>

#include "engine/core/format.h"

namespace perch {

std::string TraceCsv(const std::vector<TraceRow>& rows) {
  std::ostringstream out;
  out << "# perch trace, schema " << kTraceSchemaVersion << "; ground frame, x towards the wall, z up, "
      << "pitch positive nose-up\n";
  out << "time_s,x_m,z_m,pitch_rad,u_mps,w_mps,q_radps,rotor1_radps,rotor2_radps,rotor3_radps,rotor4_radps,"
         "ref_time_s,ref_x_m,ref_z_m,ref_u_mps,ref_w_mps,ref_pitch_rad,ref_pitch_rate_radps,"
         "pitch_command_rad,thrust_command_N,moment_command_Nm,"
         "rotor1_command_radps,rotor2_command_radps,rotor3_command_radps,rotor4_command_radps\n";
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
