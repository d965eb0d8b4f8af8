#include "reports/files/streamed_file.h"

#include <stdexcept>

namespace perch {

Status StreamedFile::Append(const std::string& bytes) {
  buffer_ += bytes;
  return buffer_.size() >= (std::size_t{1} << 20) ? Flush() : Status::Ok();
}

Status StreamedFile::Flush() {
  Status s = writer_.Append(buffer_);
  buffer_.clear();
  return s;
}

Status StreamedFile::Commit() {
  if (Status s = Flush(); !s.ok()) return s;
  return writer_.Commit();
}

std::string DumpNested(const nlohmann::json& value, int indent, int spaces) {
  const std::string flat = value.dump(indent);
  std::string out;
  out.reserve(flat.size());
  for (char c : flat) {
    out += c;
    if (c == '\n') out.append(static_cast<std::size_t>(spaces), ' ');
  }
  return out;
}

void SplitAtEmptyArray(const nlohmann::json& document, const std::string& key, int indent, std::string* before,
                       std::string* after) {
  const std::string text = document.dump(indent);
  const std::string marker =
      "\n" + std::string(static_cast<std::size_t>(indent), ' ') + nlohmann::json(key).dump() + ": ";
  const std::size_t at = text.find(marker + "[]");
  if (at == std::string::npos) throw std::logic_error("SplitAtEmptyArray: no empty top-level " + key);
  *before = text.substr(0, at + marker.size());
  *after = text.substr(at + marker.size() + 2);
}

std::string TopLevelArrayElement(const nlohmann::json& element, int indent, std::size_t index, std::size_t count) {
  const std::string inner(static_cast<std::size_t>(2 * indent), ' ');
  std::string out = index == 0 ? "[\n" : "";
  out += inner + DumpNested(element, indent, 2 * indent);
  out += index + 1 < count ? ",\n" : "\n" + std::string(static_cast<std::size_t>(indent), ' ') + "]";
  return out;
}

}  // namespace perch
