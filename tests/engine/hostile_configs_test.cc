// The hostile-config corpus (tests/configs/hostile/*.yaml): every file must be refused at load time
// with a message that starts with FILE:LINE: and names what its first line (`# expect: ...`) says,
// in process (the loader) and through the CLI (`perch validate`, `perch mc`: exit 2, no crash).
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>

#include "engine/study/study_reader.h"
#include "tests/status_testing.h"

namespace perch {
namespace {

const std::string kCorpus = std::string(PERCH_SOURCE_DIR) + "/tests/configs/hostile";

std::vector<std::string> CorpusFiles() {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(kCorpus)) {
    if (entry.path().extension() == ".yaml") files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string Expectation(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::string first;
  std::getline(in, first);
  const std::string tag = "# expect: ";
  return first.starts_with(tag) ? first.substr(tag.size()) : "";
}

// Runs a shell command; returns its exit status (-signal when killed) and its stderr.
int RunShell(const std::string& command, std::string* output) {
  std::FILE* pipe = ::popen((command + " 2>&1 >/dev/null").c_str(), "r");
  if (pipe == nullptr) return -1000;
  char buffer[4096];
  output->clear();
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof(buffer), pipe)) > 0;) output->append(buffer, n);
  const int status = ::pclose(pipe);
  if (WIFSIGNALED(status)) return -WTERMSIG(status);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1000;
}

TEST(HostileConfigsTest, TheCorpusIsThere) { EXPECT_GE(CorpusFiles().size(), 30u); }

TEST(HostileConfigsTest, EveryFileIsRefusedAtLoadTimeNamingFileLineAndKey) {
  for (const std::string& file : CorpusFiles()) {
    const std::string expect = Expectation(file);
    ASSERT_FALSE(expect.empty()) << file << ": the first line must be `# expect: <text of the error>`";
    Study study;
    std::string error;
    EXPECT_TRUE(IsBadInput(LoadStudyFromFile(file, &study), &error)) << file;
    const std::string prefix = file + ":";
    EXPECT_TRUE(error.rfind(prefix, 0) == 0 && std::regex_search(error.substr(prefix.size()), std::regex("^[0-9]+: ")))
        << file << ": " << error;
    EXPECT_NE(error.find(expect), std::string::npos) << file << ": expected \"" << expect << "\" in: " << error;
  }
}

TEST(HostileConfigsTest, TheCliExitsWithTwoAndNeverCrashes) {
  const std::string perch = std::string(PERCH_BINARY_DIR) + "/perch";
  ASSERT_TRUE(std::filesystem::exists(perch)) << perch;
  // One folder per process: a fixed name let another checkout's run leave its records there.
  const std::string out =
      (std::filesystem::temp_directory_path() / ("perch_hostile_out_" + std::to_string(::getpid()))).string();
  std::filesystem::remove_all(out);
  for (const std::string& file : CorpusFiles()) {
    for (const std::string& command : {perch + " validate '" + file + "'",
                                       perch + " mc '" + file + "' --quiet --force --out '" + out + "'"}) {
      std::string output;
      const int code = RunShell(command, &output);
      EXPECT_EQ(code, 2) << command << "\n" << output;
      EXPECT_NE(output.find("perch: invalid study: " + file + ":"), std::string::npos) << command << "\n" << output;
    }
  }
  EXPECT_FALSE(std::filesystem::exists(out + "/records.csv"));
  std::filesystem::remove_all(out);
}

}  // namespace
}  // namespace perch
