#include "cli/gate_command.h"
#include "cli/commands.h"

#include <algorithm>
#include <iostream>
#include <memory>

#include "cli/cli_support.h"
#include "cli/exit_codes.h"
#include "reports/gate/gate.h"
#include "reports/gate/gate_record.h"
#include "reports/gate/baseline.h"
#include "reports/files/output_files.h"
#include "reports/files/output_folder.h"

namespace perch {
namespace {

std::string Describe(const SampleSetIdentity& id) {
  return std::to_string(id.samples) + " samples, " + id.sampler + ", seed " + std::to_string(id.seed) +
         ", study hash " + id.study_hash;
}

// --update-baseline: the record written as a baseline file, and what it holds.
int WriteBaseline(const GateArguments& args, const GateRecord& current, std::ostream& out, std::ostream& err) {
  const std::string text = BaselineToJson(current, !args.counts_only);
  if (const int code = ReportStatus(WriteFileAtomically(args.update_baseline, text), "perch gate", err);
      code != kExitSuccess) {
    return code;
  }
  out << "perch gate: wrote baseline " << args.update_baseline << " (" << Describe(current.identity) << "; "
      << (args.counts_only ? "counts only" : "per-sample outcomes") << ", " << text.size() << " bytes)\n";
  for (const VariantRecord& v : current.variants) {
    out << "  " << v.name << ": success " << v.successes << "/" << v.samples << ", contacts " << v.contacts
        << ", solver failures " << v.solver_failures << "\n";
  }
  return kExitSuccess;
}

// The verdict table: against the baseline (when given) and candidate against reference (A/B).
GateReport JudgeRecords(const GateArguments& args, const Study& study, const GateRecord& baseline,
                        const GateRecord& current, const std::string& engine_version) {
  GateReport report;
  report.title = "perch gate " + args.config + " (" + Describe(current.identity) + ")";
  if (!args.baseline.empty()) {
    const bool paired = std::all_of(baseline.variants.begin(), baseline.variants.end(),
                                    [](const VariantRecord& v) { return v.has_per_sample_outcomes(); });
    report.title += "\n  against baseline " + args.baseline + " (engine " + baseline.engine_version + ", now " +
                    engine_version + "; " +
                    (paired ? "per-sample outcomes: paired one-sided McNemar"
                            : "counts only: two-proportion lower bound") +
                    "); \"(changed)\": the variant's options differ from the baseline's";
    CompareWithBaseline(study.gate, baseline, current, &report);
  }
  if (study.gate.has_ab()) {
    report.title += "\n  A/B: " + study.gate.candidate + " against " + study.gate.reference + " on the same samples";
    CompareCandidate(study.gate, *current.Find(study.gate.reference), *current.Find(study.gate.candidate), &report);
  }
  return report;
}

}  // namespace

int RunGate(const GateArguments& args, const std::string& engine_version, const std::atomic<bool>* stop,
            std::ostream& out, std::ostream& err) {
  if (!args.baseline.empty() && !args.update_baseline.empty()) {
    err << "perch gate: --baseline and --update-baseline exclude each other\n";
    return kExitBadInput;
  }
  if (args.counts_only && args.update_baseline.empty()) {
    err << "perch gate: --counts-only applies to --update-baseline only\n";
    return kExitBadInput;
  }
  Study study;
  if (!LoadStudyOrComplain(args.config, &study, args.overrides, "perch gate", err)) return kExitBadInput;
  const bool updating = !args.update_baseline.empty();
  if (!updating && args.baseline.empty() && !study.gate.has_ab()) {
    err << "perch gate: nothing to compare: give --baseline FILE, or name gate.reference and gate.candidate in "
        << args.config << " (or write a baseline with --update-baseline FILE)\n";
    return kExitBadInput;
  }
  GateRecord current;
  if (Status status = GateRecordSkeleton(study, engine_version, &current); !status.ok()) {
    err << "perch gate: invalid study: " << status.message << "\n";
    return kExitBadInput;
  }
  // The outputs, before anything runs: never an input, a folder or a special file.
  std::vector<std::string> inputs = CommandInputs(args.config, study);
  if (!args.baseline.empty()) inputs.push_back(args.baseline);
  if (updating) {
    const int code = ReportStatus(CheckOutputFile(args.update_baseline, "--update-baseline", inputs, args.force,
                                                  FileSignature(BaselineToJson(current, false))),
                                  "perch gate", err);
    if (code != kExitSuccess) return code;
  }
  if (!args.report.empty()) {
    const int code = ReportStatus(CheckOutputFile(args.report, "--report", inputs, args.force,
                                                  FileSignature(GateReport{}.ToJson().dump(2))),
                                  "perch gate", err);
    if (code != kExitSuccess) return code;
  }
  GateRecord baseline;
  if (!args.baseline.empty()) {
    Status checked = ReadBaselineFile(args.baseline, &baseline);
    if (checked.ok()) checked = CheckSameSampleSet(baseline, current.identity, args.baseline, args.config);
    if (checked.ok()) checked = CheckComparable(study.gate, baseline, current, args.baseline);
    if (!checked.ok()) return ReportStatus(checked.Prefixed("bad baseline"), "perch gate", err);  // bad input: 2
  }
  bool interrupted = false;
  const GateRunOptions options{{.threads = args.threads, .stop = stop}};
  const Status recorded = RecordGateStudy(study, options, engine_version, &current, &interrupted);
  if (!recorded.ok()) return ReportStatus(recorded, "perch gate", err);
  if (interrupted) {
    err << "perch gate: interrupted; nothing compared or written\n";
    return StopOnSignals::ExitCode();
  }
  if (updating) return WriteBaseline(args, current, out, err);

  const GateReport report = JudgeRecords(args, study, baseline, current, engine_version);
  out << report.ToText();
  if (!args.report.empty()) {
    const Status written = WriteFileAtomically(args.report, report.ToJson().dump(2) + "\n");
    if (const int code = ReportStatus(written, "perch gate", err); code != kExitSuccess) return code;
  }
  return report.passed() ? kExitSuccess : kExitCheckFailed;
}

void AddGateCommand(CLI::App& app, const CliContext& context, CommandList* commands) {
  auto args = std::make_shared<GateArguments>();
  CLI::App* gate = app.add_subcommand(
      "gate", "Regression gate for controller changes: run the study's samples (fixed seed, common random numbers) "
              "through every controller variant and compare with a stored baseline (--baseline) and/or gate "
              "gate.candidate against gate.reference; or write a new baseline (--update-baseline). Exit 0 within "
              "bounds, 1 regression (with a table), 2 bad input (study, missing, corrupted or mismatched baseline). "
              "docs/gate.md explains the tests.");
  SetExample(gate, "perch gate configs/gate.yaml --baseline configs/baselines/gate.json");
  gate->add_option("config", args->config, "Gate study YAML file (e.g. configs/gate.yaml)")->required();
  AddSetOption(gate, &args->overrides);
  CLI::Option* baseline =
      gate->add_option("--baseline", args->baseline, "Baseline JSON to compare against")->check(NonEmptyPath());
  CLI::Option* update = gate->add_option("--update-baseline", args->update_baseline,
                                         "Write a baseline of the current controllers to this file instead of "
                                         "comparing")
                            ->check(NonEmptyPath());
  baseline->excludes(update);
  gate->add_flag("--counts-only", args->counts_only,
                 "With --update-baseline: store counts and quantiles only, no per-sample outcomes (the gate then "
                 "uses the two-proportion bound instead of McNemar)")
      ->needs(update);
  gate->add_option("--report", args->report, "Also write the verdict table as JSON to this file")
      ->check(NonEmptyPath());
  gate->add_flag("--force", args->force,
                 "Replace an existing --report or --update-baseline file that perch did not write (never an input)");
  AddThreadsOption(gate, &args->threads);
  const std::string version = context.engine_version;
  commands->Add(gate, [args, version] {
    StopOnSignals stop;  // SIGINT and SIGTERM: the gate stops after its current block
    return RunGate(*args, version, stop.flag(), std::cout, std::cerr);
  });
}

}  // namespace perch
