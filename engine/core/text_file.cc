#include "engine/core/text_file.h"

#include <fstream>
#include <sstream>

namespace perch {

FileRead ReadFile(const std::string& path, std::string* text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return FileRead::kCannotOpen;
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (in.bad()) return FileRead::kReadError;
  *text = bytes.str();
  return FileRead::kOk;
}

}  // namespace perch
