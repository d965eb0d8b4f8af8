// reports/files/folder_identity.h: identity.json is written with the resolved study, and a changed
// study.resolved.yaml or defining file, a symlink in its place, or a damaged identity.json is refused
// with what differs; a folder without identity.json passes with a note.
#include "reports/files/folder_identity.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "engine/core/hash.h"
#include "engine/study/study_reader.h"
#include "tests/status_testing.h"

namespace perch {
namespace {

namespace fs = std::filesystem;

constexpr const char* kStudyText = R"(name: identity_test
monte_carlo:
  samples: 8
  seed: 7
  perturbations:
    u0_mps: !Uniform {min: -0.1, max: 0.1}
controllers:
  - {name: GTC, type: gtc}
)";

std::string Fresh(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("perch_folder_identity_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  return dir.string();
}

std::string Read(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void Write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

void Replace(const std::string& path, const std::string& from, const std::string& to) {
  std::string text = Read(path);
  const std::size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from << " not in " << path;
  Write(path, text.replace(at, from.size(), to));
}

// A folder written as the commands write one: the resolved study and identity.json.
std::string FolderWithStudy(const std::string& name, Study* study) {
  EXPECT_TRUE(IsOk(LoadStudyFromText(kStudyText, "identity_test.yaml", study)));
  const std::string dir = Fresh(name);
  OutputFolder folder;
  OutputFolderOptions options;
  options.dir = dir;
  options.command = "test";
  EXPECT_TRUE(IsOk(folder.Open(options)));
  EXPECT_TRUE(IsOk(WriteStudyAndIdentity(folder, *study)));
  return dir;
}

TEST(FolderIdentityTest, RecordsTheResolvedStudysHashAndEveryField) {
  Study study;
  const std::string dir = FolderWithStudy("records", &study);
  const nlohmann::json identity = nlohmann::json::parse(Read(dir + "/" + kIdentityFileName));
  EXPECT_EQ(identity["schema_version"], kIdentitySchemaVersion);
  EXPECT_EQ(identity["files"][kResolvedStudyFileName], ConfigHash(Read(dir + "/" + kResolvedStudyFileName)));
  EXPECT_EQ(identity["study_fields"]["monte_carlo.seed"], ConfigHash("7"));
  EXPECT_TRUE(identity["study_fields"].contains("controllers[0].name"));
  EXPECT_TRUE(identity["inputs"].is_array());
  std::string note;
  EXPECT_TRUE(IsOk(CheckFolderIdentity(dir, &note)));
  EXPECT_EQ(note, "");
}

TEST(FolderIdentityTest, AnEditedStudyIsRefusedNamingTheFieldsThatDiffer) {
  Study study;
  const std::string dir = FolderWithStudy("edited", &study);
  const std::string resolved = dir + "/" + kResolvedStudyFileName;
  Replace(resolved, "seed: 7", "seed: 8");
  std::string note;
  const Status seed = CheckFolderIdentity(dir, &note);
  EXPECT_EQ(seed.code, StatusCode::kBadInput);
  EXPECT_NE(seed.message.find(resolved + " has changed since perch wrote it"), std::string::npos) << seed.message;
  EXPECT_NE(seed.message.find("the fields that differ: monte_carlo.seed (now 8)"), std::string::npos) << seed.message;
  Replace(resolved, "seed: 8", "seed: 7\n  extra: 1");
  const Status added = CheckFolderIdentity(dir, &note);
  EXPECT_NE(added.message.find("monte_carlo.extra (added: 1)"), std::string::npos) << added.message;
  EXPECT_EQ(added.message.find("monte_carlo.seed"), std::string::npos) << added.message;
}

TEST(FolderIdentityTest, AFormattingChangeIsStillAChange) {
  Study study;
  const std::string dir = FolderWithStudy("format", &study);
  Write(dir + "/" + kResolvedStudyFileName, Read(dir + "/" + kResolvedStudyFileName) + "# a comment\n");
  std::string note;
  const Status s = CheckFolderIdentity(dir, &note);
  EXPECT_EQ(s.code, StatusCode::kBadInput);
  EXPECT_NE(s.message.find("it differs in formatting only"), std::string::npos) << s.message;
}

TEST(FolderIdentityTest, ASymlinkInPlaceOfAFilePerchWroteIsRefused) {
  Study study;
  const std::string dir = FolderWithStudy("symlink", &study);
  const std::string resolved = dir + "/" + kResolvedStudyFileName;
  // The same bytes behind the link: refused all the same, perch never wrote a link.
  fs::rename(resolved, dir + "/copy.yaml");
  fs::create_symlink("copy.yaml", resolved);
  std::string note;
  const Status s = CheckFolderIdentity(dir, &note);
  EXPECT_EQ(s.code, StatusCode::kBadInput);
  EXPECT_NE(s.message.find(resolved + " is a symlink"), std::string::npos) << s.message;
}

TEST(FolderIdentityTest, AChangedDefiningFileIsNamed) {
  Study study;
  ASSERT_TRUE(IsOk(LoadStudyFromText(kStudyText, "identity_test.yaml", &study)));
  const std::string dir = Fresh("defining");
  OutputFolder folder;
  OutputFolderOptions options;
  options.dir = dir;
  options.command = "test";
  ASSERT_TRUE(IsOk(folder.Open(options)));
  const DefiningFile proposal{"rare.json", "{\"a\": 1}\n"};
  ASSERT_TRUE(IsOk(folder.WriteFile(kResolvedStudyFileName, study.resolved_yaml)));
  ASSERT_TRUE(IsOk(folder.WriteFile(proposal.name, proposal.content)));
  ASSERT_TRUE(IsOk(WriteFolderIdentity(folder, study, study.input_files, {&proposal, 1})));
  std::string note;
  EXPECT_TRUE(IsOk(CheckFolderIdentity(dir, &note)));
  Write(dir + "/rare.json", "{\"a\": 2}\n");
  const Status s = CheckFolderIdentity(dir, &note);
  EXPECT_EQ(s.code, StatusCode::kBadInput);
  EXPECT_NE(s.message.find(dir + "/rare.json has changed since perch wrote it"), std::string::npos) << s.message;
  fs::remove(dir + "/rare.json");
  const Status gone = CheckFolderIdentity(dir, &note);
  EXPECT_NE(gone.message.find("though " + dir + "/identity.json records it"), std::string::npos) << gone.message;
}

TEST(FolderIdentityTest, AFolderWithoutIdentityPassesWithANote) {
  Study study;
  const std::string dir = FolderWithStudy("older", &study);
  fs::remove(dir + "/" + kIdentityFileName);
  std::string note;
  EXPECT_TRUE(IsOk(CheckFolderIdentity(dir, &note)));
  EXPECT_NE(note.find("has no identity.json"), std::string::npos) << note;
  std::vector<InputFile> inputs{{"x", "y", "z", "h"}};
  EXPECT_TRUE(IsOk(ReadIdentityInputs(dir, &inputs)));
  EXPECT_TRUE(inputs.empty());
}

TEST(FolderIdentityTest, ADamagedIdentityIsRefusedNamingTheField) {
  Study study;
  const std::string dir = FolderWithStudy("damaged", &study);
  const std::string file = dir + "/" + kIdentityFileName;
  const std::string good = Read(file);
  struct Damage {
    std::string from, to, expected;
  };
  for (const Damage& d : std::vector<Damage>{
           {"\"schema_version\": 1", "\"schema_version\": 9", "not a perch identity.json of schema 1"},
           {"\"study.resolved.yaml\":", "\"../escape\":", "field files: ../escape is not a file name of the folder"},
           {"\"inputs\": []", "\"inputs\": 3", "inputs"}}) {
    Write(file, good);
    Replace(file, d.from, d.to);
    std::string note;
    const Status s = CheckFolderIdentity(dir, &note);
    EXPECT_EQ(s.code, StatusCode::kBadInput) << d.to;
    EXPECT_NE(s.message.find(file + ": "), std::string::npos) << s.message;
    EXPECT_NE(s.message.find(d.expected), std::string::npos) << s.message;
  }
}

}  // namespace
}  // namespace perch
