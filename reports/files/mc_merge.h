// `perch merge`: joins the shard folders of one study (`perch mc CONFIG --shard K/N`, K = 1..N) into
// the folder the single run would have written: records.csv and summary.json identical byte for byte,
// the summary rebuilt from the records and the study loaded from the shards' study.resolved.yaml. Every shard must be complete, intact (checksums of
// records.chunks) and of the same study and engine; anything else is refused by name.
#pragma once

#include <string>
#include <vector>

#include "engine/core/status.h"

namespace perch {

struct MergeOptions {
  std::vector<std::string> shard_dirs;
  std::string out_dir;
  bool force = false;  // a non-empty out_dir: replace perch's result files in it (never a shard: refused)
};

struct MergeResult {
  Status status;  // bad input: shards missing, damaged, unfinished or of different runs; out_dir not empty
  std::string summary_text;  // as printed by `perch mc`
};

MergeResult MergeShards(const MergeOptions& options);

}  // namespace perch
