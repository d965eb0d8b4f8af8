#include "reports/files/rare_folder.h"

#include "reports/files/folder_identity.h"
#include "reports/files/json_fields.h"
#include "reports/files/records_checkpoint.h"

namespace perch {

Status ReadRareProposal(const nlohmann::json& json, RareProposal* proposal) {
  const JsonFields f(kRareFileName);
  try {
    if (!json.is_object() || !json.contains("schema_version") || json["schema_version"] != kRareSchemaVersion) {
      f.Fail("not a perch rare.json of schema " + std::to_string(kRareSchemaVersion));
    }
    RareProposal read;
    read.controller = f.String(json, "controller", "");
    const nlohmann::json& p = f.Object(json, "proposal", "");
    read.samples = f.Unsigned(p, "samples", "proposal.");
    read.nominal_fraction = f.Number(p, "nominal_fraction", "proposal.");
    const nlohmann::json& points = f.Array(p, "design_points", "proposal.");
    for (std::size_t i = 0; i < points.size(); ++i) {
      const std::string path = "proposal.design_points[" + std::to_string(i) + "].";
      std::vector<double> shift;
      for (const nlohmann::json& v : f.Array(points[i], "shift", path)) shift.push_back(f.NumberValue(v, path + "shift[]"));
      read.shifts.push_back(shift);
    }
    *proposal = std::move(read);
    return Status::Ok();
  } catch (const JsonFieldError& e) {
    return Status::BadInput(e.what());
  }
}

Status WriteRareFolder(OutputFolder& folder, const Study& study, const nlohmann::json& rare,
                       const std::string& records, const TableSchema& records_schema) {
  const DefiningFile proposal{kRareFileName, rare.dump(2) + "\n"};
  if (Status s = folder.WriteFile(kResolvedStudyFileName, study.resolved_yaml); !s.ok()) return s;
  if (Status s = folder.WriteTable(kRecordsFileName, records, records_schema); !s.ok()) return s;
  if (Status s = folder.WriteFile(proposal.name, proposal.content); !s.ok()) return s;
  return WriteFolderIdentity(folder, study, study.input_files, {&proposal, 1});
}

}  // namespace perch
