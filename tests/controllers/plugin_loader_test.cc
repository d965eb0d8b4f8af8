// The plugin loader (controllers/plugin_loader.h) on plugins built beside this test
// (tests/controllers/plugins/): a good one loads once and its types join the registry; each
// malformed one is refused as bad input naming the file, and leaves the registry as it was.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include "controllers/plugin_loader.h"
#include "controllers/registry.h"
#include "engine/core/hash.h"
#include "engine/core/text_file.h"
#include "engine/study/study_reader.h"
#include "tests/status_testing.h"

namespace perch {
namespace {

using ::testing::HasSubstr;

std::string PluginFile(const std::string& name) { return std::string(PERCH_TEST_PLUGIN_DIR) + "/" + name + ".so"; }

bool Registered(const std::string& type) {
  const std::vector<std::string> types = RegisteredControllerTypes();
  return std::find(types.begin(), types.end(), type) != types.end();
}

std::string FileHash(const std::string& path) {
  std::string bytes;
  EXPECT_EQ(ReadFile(path, kDataFileLimitBytes, &bytes), FileRead::kOk) << path;
  return ConfigHash(bytes);
}

// A fresh folder for a test's files, removed at the end.
class TempFolder {
 public:
  TempFolder()
      : path_(std::filesystem::temp_directory_path() /
              ("perch_plugin_test_" + std::to_string(getpid()) + "_" +
               ::testing::UnitTest::GetInstance()->current_test_info()->name())) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempFolder() { std::filesystem::remove_all(path_); }
  std::string Write(const std::string& name, const std::string& text) const {
    const std::string file = (path_ / name).string();
    std::ofstream(file) << text;
    return file;
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

TEST(PluginLoaderTest, RegistersAPluginsTypesOnceWithItsContentHash) {
  const std::string file = PluginFile("test_hold");
  LoadedPlugin plugin;
  ASSERT_TRUE(IsOk(LoadControllerPlugin(file, &plugin)));
  EXPECT_EQ(plugin.path, file);
  EXPECT_EQ(plugin.hash, FileHash(file));
  EXPECT_EQ(plugin.types, std::vector<std::string>{"test_hold"});
  EXPECT_TRUE(Registered("test_hold"));
  const std::vector<std::string> shipped = ShippedControllerTypes();
  EXPECT_EQ(std::count(shipped.begin(), shipped.end(), "test_hold"), 0);
  // The same file again: nothing is opened or registered twice (no clash with itself).
  LoadedPlugin again;
  ASSERT_TRUE(IsOk(LoadControllerPlugin(file, &again)));
  EXPECT_EQ(again.types, plugin.types);
  EXPECT_EQ(again.hash, plugin.hash);
}

struct Refusal {
  const char* plugin;    // built from tests/controllers/plugins/refused_plugins.cc
  const char* reason;    // in the message
  const char* never;     // a type that must not be registered afterwards
};

class PluginRefusalTest : public ::testing::TestWithParam<Refusal> {};

TEST_P(PluginRefusalTest, IsBadInputNamingTheFileAndRegistersNothing) {
  LoadedPlugin hold;
  ASSERT_TRUE(IsOk(LoadControllerPlugin(PluginFile("test_hold"), &hold)));  // for the clash with another plugin
  const std::vector<std::string> before = RegisteredControllerTypes();
  const std::string file = PluginFile(GetParam().plugin);
  LoadedPlugin plugin;
  const Status status = LoadControllerPlugin(file, &plugin);
  EXPECT_EQ(status.code, StatusCode::kBadInput) << status.message;
  EXPECT_THAT(status.message, HasSubstr("plugin " + file + ": "));
  EXPECT_THAT(status.message, HasSubstr(GetParam().reason));
  EXPECT_EQ(RegisteredControllerTypes(), before);
  EXPECT_FALSE(Registered(GetParam().never));
}

INSTANTIATE_TEST_SUITE_P(
    EveryMalformedPlugin, PluginRefusalTest,
    ::testing::Values(
        Refusal{"plugin_api_version", "built for perch's plugin API version 999; this perch loads version 1", "test_never"},
        Refusal{"plugin_not_a_plugin", "not a perch controller plugin: it defines no perch_plugin_api_version", "-"},
        Refusal{"plugin_no_entry", "no entry point perch_plugin_register", "-"},
        Refusal{"plugin_registers_nothing", "registers no controller type", "-"},
        Refusal{"plugin_clash_shipped", "controller type gtc is already one of perch's own (shipped) types", "-"},
        Refusal{"plugin_clash_plugin", "controller type test_hold is already registered by plugin ", "test_clash_first"},
        Refusal{"plugin_static_registration", "registers controller type test_static from a static initialiser",
                "test_static_entry"},
        Refusal{"plugin_entry_throws", "its entry point threw: no licence file", "-"},
        Refusal{"plugin_twice", "registers controller type test_twice twice", "test_twice"}),
    [](const ::testing::TestParamInfo<Refusal>& info) { return std::string(info.param.plugin).substr(7); });

TEST(PluginLoaderTest, RefusesAMissingFileAndOneThatIsNoSharedLibrary) {
  const TempFolder folder;
  LoadedPlugin plugin;
  const std::string missing = (folder.path() / "libnone.so").string();
  Status status = LoadControllerPlugin(missing, &plugin);
  EXPECT_EQ(status.code, StatusCode::kBadInput);
  EXPECT_THAT(status.message, HasSubstr("plugin " + missing + ": cannot open it (No such file or directory)"));
  const std::string text = folder.Write("notes.so", "not a library\n");
  status = LoadControllerPlugin(text, &plugin);
  EXPECT_EQ(status.code, StatusCode::kBadInput);
  EXPECT_THAT(status.message, HasSubstr("plugin " + text + ": does not load as a shared library: "));
}

// A study names plugins relative to its own file; the resolved study names them absolutely, and the
// file's hash joins the run's inputs as plugins[i].
TEST(PluginLoaderTest, AStudyLoadsItsPluginsRelativeToItsFile) {
  const TempFolder folder;
  const std::string relative = std::filesystem::relative(PluginFile("test_hold"), folder.path()).string();
  const std::string study_file = folder.Write("study.yaml", "name: plugged\nplugins: [" + relative +
                                                                "]\ncontrollers:\n  - name: Hold\n    type: test_hold\n"
                                                                "    pitch_gain_Nmprad: 0.5\ncases:\n  - name: nominal\n");
  Study study;
  ASSERT_TRUE(IsOk(LoadStudyFromFile(study_file, &study)));
  ASSERT_EQ(study.controllers.size(), 1u);
  EXPECT_EQ(study.controllers[0].type, "test_hold");
  ASSERT_EQ(study.input_files.size(), 1u);
  EXPECT_EQ(study.input_files[0].key, "plugins[0]");
  EXPECT_EQ(study.input_files[0].path, relative);
  EXPECT_EQ(study.input_files[0].opened, PluginFile("test_hold"));
  EXPECT_EQ(study.input_files[0].hash, FileHash(PluginFile("test_hold")));
  EXPECT_THAT(study.resolved_yaml, HasSubstr("plugins:\n  - " + PluginFile("test_hold") + "\n"));
  // The resolved study loads from anywhere, with the same plugin.
  Study again;
  ASSERT_TRUE(IsOk(LoadStudyFromText(study.resolved_yaml, "/elsewhere/study.resolved.yaml", &again)));
  EXPECT_EQ(again.resolved_yaml, study.resolved_yaml);
}

TEST(PluginLoaderTest, APluginLawsOptionsAreReadStrictly) {
  const TempFolder folder;
  const std::string study_file =
      folder.Write("study.yaml", "name: plugged\nplugins: [" + PluginFile("test_hold") +
                                     "]\ncontrollers:\n  - name: Hold\n    type: test_hold\n    pitch_gain: 0.5\n");
  Study study;
  const Status status = LoadStudyFromFile(study_file, &study);
  EXPECT_EQ(status.code, StatusCode::kBadInput);
  EXPECT_THAT(status.message, HasSubstr(study_file + ":6: unknown key controllers[0].pitch_gain"));
}

TEST(PluginLoaderTest, AStudysRefusedPluginNamesTheStudyLineAndTheFile) {
  const TempFolder folder;
  const std::string study_file = folder.Write("study.yaml", "name: plugged\nplugins: [libmissing.so]\n");
  Study study;
  Status status = LoadStudyFromFile(study_file, &study);
  EXPECT_EQ(status.code, StatusCode::kBadInput);
  EXPECT_THAT(status.message, HasSubstr(study_file + ":2: plugins[0] = libmissing.so: plugin " +
                                        (folder.path() / "libmissing.so").string() + ": cannot open it"));
  EXPECT_THAT(status.message, HasSubstr("relative to the study file's folder"));
  for (const char* plugins : {"plugins: []", "plugins: lib.so", "plugins: [[a]]"}) {
    status = LoadStudyFromText(std::string("name: plugged\n") + plugins + "\n", study_file, &study);
    EXPECT_EQ(status.code, StatusCode::kBadInput) << plugins;
    EXPECT_THAT(status.message, HasSubstr(study_file + ":2: plugins")) << plugins;
  }
  const std::string twice = "name: plugged\nplugins: [" + PluginFile("test_hold") + ", " + PluginFile("test_hold") + "]\n";
  status = LoadStudyFromText(twice, study_file, &study);
  EXPECT_THAT(status.message, HasSubstr("plugins[1] = " + PluginFile("test_hold") + ": names a plugin listed before it"));
}

TEST(PluginLoaderTest, ATypeOfNoLoadedPluginSaysWhereTypesComeFrom) {
  Study study;
  const Status status =
      LoadStudyFromText("name: x\ncontrollers:\n  - name: A\n    type: test_unknown\n", "study.yaml", &study);
  EXPECT_EQ(status.code, StatusCode::kBadInput);
  EXPECT_THAT(status.message, HasSubstr("controllers[0].type = test_unknown. Violated constraint: one of gtc"));
  EXPECT_THAT(status.message, HasSubstr("a plugin's types once the study names it under plugins:"));
}

}  // namespace
}  // namespace perch
