// `perch schema [--markdown]`: the study format as a JSON Schema (draft 2020-12), generated from the
// loader's tables (reports/study_schema.h), or as the Markdown of docs/study-format.md.
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "cli/exit_codes.h"
#include "reports/study_schema.h"

namespace perch {

void AddSchemaCommand(CLI::App& app, const CliContext& /*context*/, CommandList* commands) {
  auto markdown = std::make_shared<bool>(false);
  CLI::App* schema = app.add_subcommand(
      "schema", "Print the study format as a JSON Schema (draft 2020-12), generated from the loader's own tables: "
                "every key with its type, unit, default, range and enum names, the distribution tags (in JSON, "
                "{\"!Uniform\": {\"min\": ..., \"max\": ...}}), the perturbation targets and each controller "
                "type's options. docs/study.schema.json is its output.");
  schema->add_flag("--markdown", *markdown, "Print the reference page docs/study-format.md instead");
  // SetExample's form, with the command that regenerates both checked-in files after it.
  schema->footer(std::string("Example:\n  perch schema > docs/study.schema.json\nBoth checked-in files: ") +
                 kRegenerateStudyFormatDocs);
  commands->Add(schema, [markdown] {
    std::cout << (*markdown ? StudyFormatMarkdown() : StudySchemaJson());
    std::cout.flush();
    return static_cast<int>(std::cout ? kExitSuccess : kExitRuntimeFailure);
  });
}

}  // namespace perch
