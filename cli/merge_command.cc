#include "cli/commands.h"

#include <iostream>
#include <memory>

#include "cli/cli_support.h"
#include "reports/files/mc_merge.h"

namespace perch {

void AddMergeCommand(CLI::App& app, const CliContext& /*context*/, CommandList* commands) {
  auto options = std::make_shared<MergeOptions>();
  auto quiet = std::make_shared<bool>(false);
  CLI::App* merge = app.add_subcommand(
      "merge", "Join the shard folders of `perch mc CONFIG --shard K/N` (K = 1..N, each run to completion) into "
               "one folder: records.csv and summary.json identical byte for byte to the single run's. Checks that "
               "every shard is present once, finished, intact (the checksums in records.chunks) and of the same "
               "study.");
  SetExample(merge, "perch merge runs/shard1 runs/shard2 --out runs/paper_mc   (after perch mc configs/paper_mc.yaml --shard 1/2 --out runs/shard1, and 2/2)");
  merge->add_option("dirs", options->shard_dirs, "Shard folders, in any order")->required();
  merge->add_option("--out", options->out_dir, "Output folder (never a shard folder, nor one inside or around one)")
      ->required()
      ->check(NonEmptyPath());
  merge->add_flag("--force", options->force,
                  "Replace perch's files in a non-empty output folder (those its .perch-files lists; nothing else)");
  merge->add_flag("--quiet", *quiet, "Print nothing on success");
  commands->Add(merge, [options, quiet]() -> int {
    const MergeResult result = MergeShards(*options);
    if (!result.status.ok()) return ReportStatus(result.status, "perch merge");
    if (!*quiet) {
      std::cout << result.summary_text << "wrote " << options->out_dir
                << "/{records.csv,records.chunks,summary.json,run_info.json,study.resolved.yaml,identity.json}\n";
    }
    return kExitSuccess;
  });
}

}  // namespace perch
