#include "reports/forms/run_result_fields.h"

#include "engine/core/enum_names.h"
#include "engine/run.h"
#include "engine/success.h"

namespace perch {

std::vector<TableField> RunResultFields() {
  std::vector<TableField> fields;
  fields.push_back({"outcome", "string", "how the run ended", "", EnumNames<OutcomeKind>()});
  fields.push_back({"success", "integer", "1 when every success criterion holds at contact, else 0", "", {"0", "1"}});
  fields.push_back(NumberField("time_s", "time of contact (or of the end of the run)"));
  for (const char* name : {"x_m", "z_m", "pitch_rad", "u_mps", "w_mps", "q_radps"}) {
    fields.push_back(NumberField(name, std::string("state at that time: ") + name +
                                           " (ground frame, x towards the wall, z up, pitch positive nose-up)"));
  }
  for (std::size_t c = 0; c < kCriterionCount; ++c) {
    std::string unit = UnitOf(Criterion(c));
    for (char& ch : unit) ch = ch == '/' ? 'p' : ch;  // "m/s" -> "mps" in the name
    fields.push_back(NumberField("margin_" + ToString(Criterion(c)) + "_" + unit,
                                 "signed margin of criterion " + ToString(Criterion(c)) +
                                     ": positive inside the success envelope"));
  }
  fields.push_back({"steps", "integer", "integrator steps taken", "", {}});
  fields.push_back({"rhs_evaluations", "integer", "right-hand-side evaluations", "", {}});
  fields.push_back({"message", "string", "the outcome's message (commas, quotes and newlines replaced by ';')", "", {}});
  return fields;
}

}  // namespace perch
