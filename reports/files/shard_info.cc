#include "reports/files/shard_info.h"

#include <limits>

#include "reports/files/json_fields.h"

namespace perch {

nlohmann::json ToJson(const ShardInfo& shard) {
  nlohmann::json controllers = nlohmann::json::array();
  for (const ShardInfo::Variant& v : shard.controllers) controllers.push_back({{"name", v.name}, {"type", v.type}});
  nlohmann::json columns = nlohmann::json::array();
  for (PerturbationTarget t : shard.columns) columns.push_back(ToString(t));
  return {{"schema_version", 1},
          {"shard", shard.shard},
          {"shards", shard.shards},
          {"first_sample", shard.first_sample},
          {"end_sample", shard.end_sample},
          {"complete", shard.complete},
          {"study", shard.study},
          {"controllers", controllers},
          {"columns", columns},
          {"config_hash", shard.provenance.config_hash},
          {"engine_version", shard.provenance.engine_version},
          {"seed", shard.provenance.seed},
          {"sampler", shard.provenance.sampler},
          {"samples_requested", shard.provenance.samples_requested}};
}

Status FromJson(const nlohmann::json& json, ShardInfo* shard) {
  const JsonFields f("");  // the caller names the file
  try {
    if (!json.is_object()) f.Fail("not a perch shard description (expected a JSON object)");
    ShardInfo s;
    // perch mc --shard K/N takes N < 2^31 (an int): anything else was not written by perch.
    s.shards = static_cast<int>(f.Integer(json, "shards", "", 1, std::numeric_limits<int>::max()));
    s.shard = static_cast<int>(f.Integer(json, "shard", "", 1, s.shards));
    s.first_sample = f.Unsigned(json, "first_sample", "");
    s.end_sample = f.Unsigned(json, "end_sample", "");
    if (s.end_sample < s.first_sample) {
      f.Fail("field end_sample = " + std::to_string(s.end_sample) + " is below first_sample = " +
             std::to_string(s.first_sample));
    }
    s.complete = json.contains("complete") && f.Boolean(json, "complete", "");
    s.study = json.contains("study") ? f.String(json, "study", "") : "study";
    const nlohmann::json& controllers = f.Array(json, "controllers", "");
    for (std::size_t k = 0; k < controllers.size(); ++k) {
      const std::string path = "controllers[" + std::to_string(k) + "].";
      s.controllers.push_back({f.String(controllers[k], "name", path), f.String(controllers[k], "type", path)});
    }
    for (const auto& name : f.Array(json, "columns", "")) {
      PerturbationTarget t;
      if (!FromString(f.StringValue(name, "columns[]"), &t)) f.Fail("unknown column " + name.dump());
      s.columns.push_back(t);
    }
    s.provenance.config_hash = f.String(json, "config_hash", "");
    s.provenance.engine_version = json.contains("engine_version") ? f.String(json, "engine_version", "") : "";
    s.provenance.seed = f.Unsigned(json, "seed", "");
    s.provenance.sampler = json.contains("sampler") ? f.String(json, "sampler", "") : "";
    s.provenance.samples_requested = f.Unsigned(json, "samples_requested", "");
    s.provenance.complete = s.complete;
    *shard = std::move(s);
    return Status::Ok();
  } catch (const JsonFieldError& e) {
    return Status::BadInput(e.what());
  }
}

std::vector<std::pair<std::string, std::string>> RunIdentityFields(const ShardInfo& shard) {
  const SummaryProvenance& p = shard.provenance;
  return {{"config_hash", nlohmann::json(p.config_hash).dump()},
          {"shards", std::to_string(shard.shards)},
          {"engine_version", nlohmann::json(p.engine_version).dump()},
          {"seed", std::to_string(p.seed)},
          {"sampler", nlohmann::json(p.sampler).dump()},
          {"samples_requested", std::to_string(p.samples_requested)}};
}

}  // namespace perch
