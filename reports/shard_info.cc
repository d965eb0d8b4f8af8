#include "reports/shard_info.h"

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

bool FromJson(const nlohmann::json& json, ShardInfo* shard, std::string* error) {
  try {
    ShardInfo s;
    s.shard = json.at("shard").get<int>();
    s.shards = json.at("shards").get<int>();
    s.first_sample = json.at("first_sample").get<std::uint64_t>();
    s.end_sample = json.at("end_sample").get<std::uint64_t>();
    s.complete = json.value("complete", false);
    s.study = json.value("study", std::string("study"));
    for (const auto& c : json.at("controllers")) {
      s.controllers.push_back({c.value("name", std::string()), c.value("type", std::string())});
    }
    for (const auto& name : json.at("columns")) {
      PerturbationTarget t;
      if (!name.is_string() || !FromString(name.get<std::string>(), &t)) {
        *error = "unknown column " + name.dump();
        return false;
      }
      s.columns.push_back(t);
    }
    s.provenance.config_hash = json.at("config_hash").get<std::string>();
    s.provenance.engine_version = json.value("engine_version", std::string());
    s.provenance.seed = json.at("seed").get<std::uint64_t>();
    s.provenance.sampler = json.value("sampler", std::string());
    s.provenance.samples_requested = json.at("samples_requested").get<std::uint64_t>();
    s.provenance.complete = s.complete;
    *shard = std::move(s);
    return true;
  } catch (const nlohmann::json::exception&) {
    *error = "not a perch shard description";
    return false;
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
