// Tests for controllers/option_table.h: a controller type's options read through one table, in
// its order, each checked as its row says and noted with its unit and meaning for the format
// description (the schema and docs/study-format.md take them from there).
#include "controllers/option_table.h"

#include <memory>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "controllers/tracking.h"

namespace perch {
namespace {

using ::testing::HasSubstr;

struct Options {
  double gain = 1.0;
  double tolerance = 0.5;
  int intervals = 20;
  bool on = true;
  PitchCommandSource source = PitchCommandSource::kThrustDirection;
};

const std::vector<OptionRow<Options>>& Table() {
  static const std::vector<OptionRow<Options>> table = {
      {"gain", "N/m", "a gain", AtLeastZero(&Options::gain)},
      {"tolerance", "m", "a tolerance", AboveZero(&Options::tolerance)},
      {"intervals", "", "a count", Within(&Options::intervals, 10, 100)},
      {"on", "", "a switch", AsIs(&Options::on)},
      {"source", "", "a name", AsIs(&Options::source)},
  };
  return table;
}

// Reads `text` through the table; returns the ConfigError message, "" when none.
std::string Read(const std::string& text, Options* o, std::vector<ReadRecord>* log = nullptr) {
  ConfigMap map(ParseYaml(text, "f.yaml"), "controllers[0]", std::make_shared<const std::string>("f.yaml"),
                YAML::Node(YAML::NodeType::Map));
  if (log != nullptr) map.LogReadsTo(log);
  try {
    ReadOptions(map, Table(), o);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(OptionTableTest, ReadsEveryRowIntoItsMemberAndNotesUnitAndMeaning) {
  Options o;
  std::vector<ReadRecord> log;
  ASSERT_EQ(Read("{gain: 2, tolerance: 0.1, intervals: 50, on: false, source: planned}", &o, &log), "");
  EXPECT_EQ(o.gain, 2.0);
  EXPECT_EQ(o.tolerance, 0.1);
  EXPECT_EQ(o.intervals, 50);
  EXPECT_FALSE(o.on);
  EXPECT_EQ(o.source, PitchCommandSource::kPlanned);
  ASSERT_EQ(log.size(), Table().size());
  for (std::size_t i = 0; i < log.size(); ++i) {  // in table order, each with its row's unit and meaning
    EXPECT_EQ(log[i].key, Table()[i].key);
    EXPECT_EQ(log[i].unit, Table()[i].unit);
    EXPECT_EQ(log[i].description, Table()[i].description);
  }
  EXPECT_EQ(log[0].constraints, std::vector<std::string>{"gain >= 0"});
  EXPECT_EQ(log[1].constraints, std::vector<std::string>{"tolerance > 0"});
  EXPECT_EQ(log[2].constraints, std::vector<std::string>{"10 <= intervals <= 100"});
  EXPECT_EQ(log[4].type, "enum");
}

TEST(OptionTableTest, EachRowChecksItsRange) {
  auto error = [](const std::string& text) {
    Options o;  // fresh: a refused value stays in its member
    return Read(text, &o);
  };
  EXPECT_THAT(error("{gain: -1}"), HasSubstr("controllers[0].gain = -1. Violated constraint: gain >= 0"));
  EXPECT_THAT(error("{tolerance: 0}"), HasSubstr("controllers[0].tolerance = 0. Violated constraint: tolerance > 0"));
  EXPECT_THAT(error("{intervals: 9}"), HasSubstr("Violated constraint: 10 <= intervals <= 100"));
  EXPECT_THAT(error("{source: sideways}"), HasSubstr("one of thrust_direction, planned"));
}

}  // namespace
}  // namespace perch
