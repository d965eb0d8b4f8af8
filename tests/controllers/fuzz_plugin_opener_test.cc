// The fuzz targets' plugin opener (tests/fuzz/fuzz_plugin_opener.h) on the plugins_fuzz seeds: the
// seed with fuzz_plugin* loads its law without dlopen, the other is refused, so the corpus reaches
// both the plugin laws' entries and the loader's refusals.
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/study/study_reader.h"
#include "tests/fuzz/fuzz_plugin_opener.h"
#include "tests/status_testing.h"

namespace perch {
namespace {

using ::testing::HasSubstr;

TEST(FuzzPluginOpenerTest, TheSeedsLoadAndAreRefusedWithoutTheDynamicLoader) {
  SetPluginOpenerForTesting(fuzz::OpenWithoutDlopen);
  Study study;
  ASSERT_TRUE(IsOk(LoadStudyFromFile(PERCH_SOURCE_DIR "/tests/configs/plugins/plugged_mc.yaml", &study)));
  ASSERT_EQ(study.input_files.size(), 2u);
  EXPECT_EQ(study.input_files[1].key, "plugins[1]");
  EXPECT_EQ(study.controllers[0].type, "fuzz_law");
  const Status refused = LoadStudyFromFile(PERCH_SOURCE_DIR "/tests/configs/plugins/refused_plugin.yaml", &study);
  EXPECT_TRUE(IsBadInput(refused));
  EXPECT_THAT(refused.message, HasSubstr("refused_plugin.yaml:4: plugins[0] = libmissing.so: plugin "));
  SetPluginOpenerForTesting(nullptr);
}

}  // namespace
}  // namespace perch
