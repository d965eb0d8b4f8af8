// A result file written a row at a time (sweep.json, sweep_cells.csv, cases.json, cases.csv), so
// that writing it needs memory for a row, not for the document (issue 25 item 4): a buffered
// AtomicFileWriter, and the piece of nlohmann's pretty print that lets a JSON document be written
// element by element with the bytes dump(indent) would give.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "engine/core/status.h"
#include "reports/files/output_files.h"

namespace perch {

// AtomicFileWriter with a 1 MiB buffer (one write(2) per MiB, not per row).
class StreamedFile {
 public:
  Status Open(const std::string& path) { return writer_.Open(path); }
  Status Append(const std::string& bytes);
  Status Commit();

 private:
  Status Flush();
  AtomicFileWriter writer_;
  std::string buffer_;
};

// `value.dump(indent)` as it reads nested `spaces` spaces deep in a larger dump(indent): every line
// after the first indented by `spaces` more.
std::string DumpNested(const nlohmann::json& value, int indent, int spaces);

// `document.dump(indent)` with the empty array at top-level key `key` (which must be there, empty)
// cut out: *before* ends just after `"key": ` and *after* starts with what follows its "[]". The
// elements go between, as "[\n", each at DumpNested(element, indent, 2 * indent) after 2 * indent
// spaces, separated by ",\n", then "\n" + indent spaces + "]" (JsonArrayOpen and friends).
void SplitAtEmptyArray(const nlohmann::json& document, const std::string& key, int indent, std::string* before,
                       std::string* after);
// The text of element `index` of `count` of such a top-level array: the opening "[\n" before the
// first, the separator or the closing after each.
std::string TopLevelArrayElement(const nlohmann::json& element, int indent, std::size_t index, std::size_t count);

}  // namespace perch
