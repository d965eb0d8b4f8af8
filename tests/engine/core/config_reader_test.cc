// Tests for engine/core/config_reader.h: the strict reader of one YAML map. Each rejected input has its
// own test, asserting that the message names the file, the 1-based line, the key path and the
// violated constraint; accepted values and defaults are recorded in the resolved node.
#include "engine/core/config_reader.h"

#include <cmath>
#include <cstdint>
#include <memory>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

namespace perch {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

// A ConfigMap over `text` (file "f.yaml") with its resolved node.
struct Reader {
  explicit Reader(const std::string& text)
      : resolved(YAML::NodeType::Map),
        root(ParseYaml(text, "f.yaml"), "", std::make_shared<const std::string>("f.yaml"), resolved) {}
  YAML::Node resolved;
  ConfigMap root;
};

// Runs `read` on a reader of `text` and returns the ConfigError message ("" if none was thrown).
template <typename F>
std::string ErrorOf(const std::string& text, F read) {
  try {
    Reader r(text);
    read(r.root);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigReaderTest, ReadsEachTypeAndRecordsIt) {
  Reader r("x: 0.5\nn: -7\nflag: true\nlabel: GTC\nbig: 12345678901\n");
  double x = 0;
  int n = 0;
  bool flag = false;
  std::string label;
  std::int64_t big = 0;
  r.root.Read("x", &x);
  r.root.Read("n", &n);
  r.root.Read("flag", &flag);
  r.root.Read("label", &label);
  r.root.Read("big", &big);
  r.root.RejectUnknownKeys();
  EXPECT_EQ(x, 0.5);
  EXPECT_EQ(n, -7);
  EXPECT_TRUE(flag);
  EXPECT_EQ(label, "GTC");
  EXPECT_EQ(big, 12345678901);
  EXPECT_EQ(r.resolved["x"].as<std::string>(), "0.5");
  EXPECT_EQ(r.resolved["n"].as<int>(), -7);
  EXPECT_EQ(r.resolved["label"].as<std::string>(), "GTC");
}

TEST(ConfigReaderTest, AbsentKeyKeepsTheDefaultAndRecordsIt) {
  Reader r("present: 1\n");
  double present = 0, absent = 0.25;
  bool switch_on = true;
  r.root.Read("present", &present);
  r.root.Read("absent", &absent);
  r.root.Read("switch_on", &switch_on);
  EXPECT_EQ(absent, 0.25);
  EXPECT_TRUE(switch_on);
  EXPECT_FALSE(r.root.Has("absent"));
  EXPECT_EQ(r.resolved["absent"].as<std::string>(), "0.25");
  EXPECT_TRUE(r.resolved["switch_on"].as<bool>());
}

TEST(ConfigReaderTest, NumbersAcceptALeadingPlusAndExponents) {
  Reader r("a: +2.5\nb: 1e-3\nc: -0\n");
  double a = 0, b = 0, c = 1;
  r.root.Read("a", &a);
  r.root.Read("b", &b);
  r.root.Read("c", &c);
  EXPECT_EQ(a, 2.5);
  EXPECT_EQ(b, 1e-3);
  EXPECT_EQ(c, 0.0);
}

TEST(ConfigReaderTest, RejectsUnknownKeyAtTopLevel) {
  const std::string error = ErrorOf("mass_kg: 1\nmas_kg: 2\n", [](ConfigMap& m) {
    double mass = 0;
    m.Read("mass_kg", &mass);
    m.RejectUnknownKeys();
  });
  EXPECT_THAT(error, AllOf(HasSubstr("f.yaml:2:"), HasSubstr("unknown key mas_kg"), HasSubstr("known keys here: mass_kg")));
}

TEST(ConfigReaderTest, RejectsUnknownKeyInANestedMapWithItsPath) {
  const std::string error = ErrorOf("name: a\nvehicle:\n  mass_kg: 1\n  mas_kg: 2\n", [](ConfigMap& m) {
    std::string name;
    m.Read("name", &name);
    ConfigMap vehicle = m.Child("vehicle");
    double mass = 0;
    vehicle.Read("mass_kg", &mass);
    vehicle.RejectUnknownKeys();
  });
  EXPECT_THAT(error, AllOf(HasSubstr("f.yaml:4:"), HasSubstr("unknown key vehicle.mas_kg")));
}

TEST(ConfigReaderTest, RejectsDuplicateKey) {
  // yaml-cpp keeps both entries and returns the first on lookup; the reader must not.
  const std::string error = ErrorOf("a: 1\nb: 2\na: 3\n", [](ConfigMap&) {});
  EXPECT_THAT(error, AllOf(HasSubstr("f.yaml:3:"), HasSubstr("duplicate key a"), HasSubstr("first given at line 1")));
}

TEST(ConfigReaderTest, RejectsDuplicateKeyInANestedMap) {
  const std::string error = ErrorOf("vehicle:\n  mass_kg: 1\n  inertia_kgm2: 2\n  mass_kg: 3\n",
                                    [](ConfigMap& m) { m.Child("vehicle"); });
  EXPECT_THAT(error, AllOf(HasSubstr("f.yaml:4:"), HasSubstr("duplicate key vehicle.mass_kg"),
                           HasSubstr("first given at line 2")));
}

TEST(ConfigReaderTest, RejectsTextForANumber) {
  const std::string error = ErrorOf("\nmass_kg: heavy\n", [](ConfigMap& m) {
    double mass = 0;
    m.Read("mass_kg", &mass);
  });
  EXPECT_THAT(error, HasSubstr("f.yaml:2: mass_kg = heavy. Expected a number"));
}

// One rule for quoted numbers in loader and schema (issue 25 item 13): a quoted scalar is text, which
// the schema's type number / integer / boolean refuses, so the loader refuses it too, naming key and value.
TEST(ConfigReaderTest, RejectsAQuotedNumberIntegerOrBooleanSayingWriteItUnquoted) {
  const std::string number = ErrorOf("\nmass_kg: '0.235'\n", [](ConfigMap& m) {
    double mass = 0;
    m.Read("mass_kg", &mass);
  });
  EXPECT_THAT(number, HasSubstr("f.yaml:2: mass_kg = \"0.235\" (quoted, so text). Expected a number: write it "
                                "unquoted (mass_kg: 0.235)"));
  const std::string integer = ErrorOf("samples: \"100\"\n", [](ConfigMap& m) {
    std::int64_t samples = 0;
    m.Read("samples", &samples);
  });
  EXPECT_THAT(integer, HasSubstr("f.yaml:1: samples = \"100\" (quoted, so text). Expected an integer: write it unquoted"));
  const std::string seed = ErrorOf("seed: '7'\n", [](ConfigMap& m) {
    std::uint64_t seed = 0;
    m.Read("seed", &seed);
  });
  EXPECT_THAT(seed, HasSubstr("seed = \"7\" (quoted, so text). Expected an integer"));
  const std::string flag = ErrorOf("flag: 'true'\n", [](ConfigMap& m) {
    bool flag = false;
    m.Read("flag", &flag);
  });
  EXPECT_THAT(flag, HasSubstr("flag = \"true\" (quoted, so text). Expected true or false: write it unquoted"));
  // Quoted text that is no number either keeps the usual message; quoted text where text belongs is fine.
  EXPECT_THAT(ErrorOf("mass_kg: 'heavy'\n", [](ConfigMap& m) {
                double mass = 0;
                m.Read("mass_kg", &mass);
              }),
              HasSubstr("mass_kg = heavy. Expected a number"));
  EXPECT_EQ(ErrorOf("label: '0.235'\n", [](ConfigMap& m) {
              std::string label;
              m.Read("label", &label);
            }),
            "");
}

// -0.0 is read as 0 and echoed (resolved) as 0 (engine/core/format.h).
TEST(ConfigReaderTest, NegativeZeroResolvesAsZero) {
  Reader r("x: -0.0\n");
  double x = 1;
  r.root.Read("x", &x);
  EXPECT_EQ(x, 0.0);
  EXPECT_FALSE(std::signbit(x));
  EXPECT_EQ(r.resolved["x"].as<std::string>(), "0");
}

TEST(ConfigReaderTest, RejectsAListForANumber) {
  const std::string error = ErrorOf("mass_kg: [1, 2]\n", [](ConfigMap& m) {
    double mass = 0;
    m.Read("mass_kg", &mass);
  });
  EXPECT_THAT(error, HasSubstr("f.yaml:1: mass_kg = a list. Expected a number"));
}

TEST(ConfigReaderTest, RejectsAnEmptyValueForANumber) {
  const std::string error = ErrorOf("mass_kg:\n", [](ConfigMap& m) {
    double mass = 0;
    m.Read("mass_kg", &mass);
  });
  EXPECT_THAT(error, HasSubstr("f.yaml:1: mass_kg = null. Expected a number"));
}

TEST(ConfigReaderTest, RejectsNotANumber) {
  for (const char* spelling : {".nan", ".NaN", ".NAN", "nan"}) {
    const std::string error = ErrorOf(std::string("x: 1\nmass_kg: ") + spelling + "\n", [](ConfigMap& m) {
      double mass = 0;
      m.Read("mass_kg", &mass);
    });
    EXPECT_THAT(error, HasSubstr(std::string("f.yaml:2: mass_kg = ") + spelling + ". Violated constraint: a finite number"));
  }
}

// Regression: the YAML spellings .NAN, .INF, +.inf, -.Inf ... were rejected as "Expected a number"
// instead of naming the constraint they violate.
TEST(ConfigReaderTest, RejectsInfinityInEverySpelling) {
  for (const char* spelling : {".inf", "-.inf", "+.inf", ".Inf", "-.Inf", ".INF", "-.INF", "inf", "-inf", "infinity"}) {
    const std::string error = ErrorOf(std::string("mass_kg: ") + spelling + "\n", [](ConfigMap& m) {
      double mass = 0;
      m.Read("mass_kg", &mass);
    });
    EXPECT_THAT(error, HasSubstr(std::string("f.yaml:1: mass_kg = ") + spelling + ". Violated constraint: a finite number"));
  }
}

TEST(ConfigReaderTest, RejectsAFractionForAnInteger) {
  const std::string error = ErrorOf("steps: 2.5\n", [](ConfigMap& m) {
    std::int64_t steps = 0;
    m.Read("steps", &steps);
  });
  EXPECT_THAT(error, HasSubstr("f.yaml:1: steps = 2.5. Expected an integer"));
}

TEST(ConfigReaderTest, RejectsAnIntegerBeyond32Bits) {
  const std::string error = ErrorOf("intervals: 3000000000\n", [](ConfigMap& m) {
    int intervals = 0;
    m.Read("intervals", &intervals);
  });
  EXPECT_THAT(error, HasSubstr("f.yaml:1: intervals = 3000000000. Violated constraint: fits in 32 bits"));
}

TEST(ConfigReaderTest, RejectsANonBoolean) {
  const std::string error = ErrorOf("a: 1\nlag_compensation: yes\n", [](ConfigMap& m) {
    bool on = false;
    m.Read("lag_compensation", &on);
  });
  EXPECT_THAT(error, HasSubstr("f.yaml:2: lag_compensation = yes. Expected true or false"));
}

TEST(ConfigReaderTest, RejectsAMapForText) {
  const std::string error = ErrorOf("name: {a: 1}\n", [](ConfigMap& m) {
    std::string name;
    m.Read("name", &name);
  });
  EXPECT_THAT(error, HasSubstr("f.yaml:1: name is a map. Expected a text value"));
}

TEST(ConfigReaderTest, RejectsAScalarWhereAMapIsExpected) {
  const std::string error = ErrorOf("name: a\nvehicle: 3\n", [](ConfigMap& m) { m.Child("vehicle"); });
  EXPECT_THAT(error, HasSubstr("f.yaml:2: vehicle is 3. Expected a map of keys to values"));
}

TEST(ConfigReaderTest, RejectsAMapWhereAListIsExpected) {
  const std::string error = ErrorOf("cases:\n  a: 1\n", [](ConfigMap& m) { m.ChildList("cases"); });
  EXPECT_THAT(error, HasSubstr("f.yaml:1: cases is a map. Expected a list"));
}

TEST(ConfigReaderTest, RejectsAListItemThatIsNotAMap) {
  const std::string error = ErrorOf("cases:\n  - name: A\n  - B\n", [](ConfigMap& m) { m.ChildList("cases"); });
  EXPECT_THAT(error, HasSubstr("f.yaml:3: cases[1] is B. Expected a map of keys to values"));
}

TEST(ConfigReaderTest, RejectsADocumentThatIsNotAMap) {
  const std::string error = ErrorOf("- a\n- b\n", [](ConfigMap&) {});
  EXPECT_THAT(error, HasSubstr("f.yaml:1: the document is a list. Expected a map of keys to values"));
}

enum class Color { kRed, kBlue };
constexpr EnumName<Color> kColorNames[] = {{Color::kRed, "red"}, {Color::kBlue, "blue"}};
constexpr std::span<const EnumName<Color>> NamesOf(Color) { return kColorNames; }

TEST(ConfigReaderTest, RejectsAnUnknownEnumValueListingTheChoices) {
  const std::string error = ErrorOf("a: 1\ncolor: green\n", [](ConfigMap& m) {
    Color color = Color::kRed;
    m.ReadEnum("color", &color);
  });
  EXPECT_THAT(error, HasSubstr("f.yaml:2: color = green. Violated constraint: one of red, blue"));
}

TEST(ConfigReaderTest, RequireNamesTheKeyLineAndConstraint) {
  const std::string error = ErrorOf("gains:\n  k_p: 1\n  k_v: -2\n", [](ConfigMap& m) {
    ConfigMap gains = m.Child("gains");
    double kv = 0;
    gains.Read("k_v", &kv);
    gains.Require("k_v", kv >= 0.0, kv, "k_v >= 0");
  });
  EXPECT_THAT(error, HasSubstr("f.yaml:3: gains.k_v = -2. Violated constraint: k_v >= 0"));
}

TEST(ConfigReaderTest, ReportsYamlSyntaxErrorsWithTheirLine) {
  struct Bad { const char* text; const char* location; };
  const Bad cases[] = {
      {"a: 1\nb: 2\n  c: 3\n", "f.yaml:3: YAML syntax error"},        // over-indented key on line 3
      {"a: 1\n\tb: 2\n", "f.yaml:2: YAML syntax error"},               // a tab indents line 2
      {"a: 1\nb: {c: 1\nd: 2\n", "f.yaml:3: YAML syntax error"},       // unclosed flow map
  };
  for (const Bad& bad : cases) {
    try {
      ParseYaml(bad.text, "f.yaml");
      ADD_FAILURE() << "no error for " << bad.text;
    } catch (const ConfigError& e) {
      EXPECT_THAT(std::string(e.what()), HasSubstr(bad.location)) << bad.text;
    }
  }
}

// Issue 14: a tag on an ordinary value was dropped (`!Uniform 0.3` read as 0.3); now every typed
// read, nested map, list and list item refuses one, naming key and tag. Quoted and plain values
// carry yaml-cpp's non-specific tags and are untagged.
TEST(ConfigReaderTest, RejectsATagOnAnOrdinaryValueNamingKeyAndTag) {
  double number = 0.0;
  std::string text;
  EXPECT_THAT(ErrorOf("a: !Uniform 0.3\n", [&](ConfigMap& m) { m.Read("a", &number); }),
              HasSubstr("f.yaml:1: a = !Uniform 0.3: a YAML tag where none is allowed"));
  EXPECT_THAT(ErrorOf("a: !!str 0.3\n", [&](ConfigMap& m) { m.Read("a", &text); }),
              HasSubstr("f.yaml:1: a = !!str 0.3: a YAML tag where none is allowed"));
  EXPECT_THAT(ErrorOf("s: !Uniform {x: 1}\n", [&](ConfigMap& m) { m.Child("s"); }),
              HasSubstr("f.yaml:1: s = !Uniform a map: a YAML tag where none is allowed"));
  EXPECT_THAT(ErrorOf("l: !!seq [{x: 1}]\n", [&](ConfigMap& m) { m.ChildList("l"); }),
              HasSubstr("l = !!seq a list: a YAML tag"));
  EXPECT_THAT(ErrorOf("l: [!M {x: 1}]\n", [&](ConfigMap& m) { m.ChildList("l"); }),
              HasSubstr("f.yaml:1: l[0] has the YAML tag !M. Expected an untagged map"));
  EXPECT_THAT(ErrorOf("!K a: 1\n", [&](ConfigMap&) {}), HasSubstr("f.yaml:1: the key a has the YAML tag !K"));
  EXPECT_THAT(ErrorOf("--- !S\na: 1\n", [&](ConfigMap&) {}), HasSubstr("the document has the YAML tag !S"));
  // Quoted text where text belongs is untagged (a quoted number where a number belongs is refused:
  // RejectsAQuotedNumberIntegerOrBooleanSayingWriteItUnquoted).
  EXPECT_EQ(ErrorOf("a: '0.3'\nb: \"x\"\n", [&](ConfigMap& m) { m.Read("a", &text); m.Read("b", &text); }), "");
}

// Issue 14: yaml-cpp called a NUL "unknown escape character"; a second document was dropped.
TEST(ConfigReaderTest, RejectsControlCharactersAndASecondDocument) {
  EXPECT_THAT(ErrorOf(std::string("a: 1\nb: \"x\0y\"\n", 14), [](ConfigMap&) {}),
              HasSubstr("f.yaml:2: YAML syntax error: a NUL character (byte 0) at line 2, column 6"));
  // The reproducer: a NUL after a backslash was "unknown escape character".
  EXPECT_THAT(ErrorOf(std::string("a: \"x\\\0y\"\n", 10), [](ConfigMap&) {}),
              HasSubstr("f.yaml:1: YAML syntax error: a NUL character (byte 0) at line 1, column 7"));
  EXPECT_THAT(ErrorOf("a: 1\x01\n", [](ConfigMap&) {}), HasSubstr("a control character (byte 0x01) at line 1"));
  EXPECT_EQ(ErrorOf("a: 1\t# tab\r\n", [](ConfigMap&) {}), "");
  EXPECT_THAT(ErrorOf("a: 1\n---\nb: 2\n", [](ConfigMap&) {}),
              HasSubstr("f.yaml:2: a second YAML document (after ---)"));
}

// The fuzzer's find: yaml-cpp's LoadAll never returned on a ',' where a document's root starts.
TEST(ConfigReaderTest, AStrayCommaAtTheTopIsASyntaxErrorNotAHang) {
  for (const std::string text : {",\n", ",#nte_carloarls:\n4\n", "- a\n,\n", "a: 1\n--- ,\n", "&a ,\n"}) {
    EXPECT_THAT(ErrorOf(text, [](ConfigMap&) {}), HasSubstr("f.yaml:")) << text;
  }
  EXPECT_THAT(ErrorOf(",\n", [](ConfigMap&) {}),
              HasSubstr("f.yaml:1: YAML syntax error: text after the end of the document"));
  EXPECT_THAT(ErrorOf("a: 1\n--- ,\n", [](ConfigMap&) {}), HasSubstr("f.yaml:2: a second YAML document (after ---)"));
}

// Issue 14: a map whose reader marks nothing as known said "(known keys here: )".
TEST(ConfigReaderTest, AnUnknownKeyWhereNoneIsKnownSaysSo) {
  EXPECT_THAT(ErrorOf("a: 1\n", [](ConfigMap& m) { m.RejectUnknownKeys(); }),
              HasSubstr("f.yaml:1: unknown key a (no key is known here)"));
}

TEST(ConfigReaderTest, ChildMapsRecordTheirResolvedValuesUnderTheirKey) {
  Reader r("vehicle:\n  mass_kg: 0.3\n");
  ConfigMap vehicle = r.root.Child("vehicle");
  double mass = 0, inertia = 0.002;
  vehicle.Read("mass_kg", &mass);
  vehicle.Read("inertia_kgm2", &inertia);
  EXPECT_EQ(r.resolved["vehicle"]["mass_kg"].as<std::string>(), "0.3");
  EXPECT_EQ(r.resolved["vehicle"]["inertia_kgm2"].as<std::string>(), "0.002");
  EXPECT_EQ(vehicle.KeyPath("mass_kg"), "vehicle.mass_kg");
  EXPECT_EQ(vehicle.Location("mass_kg"), "f.yaml:2");
}

// What LogReadsTo records is what the reader asked for: how the schema learns a controller's options.
TEST(ConfigReaderTest, LogsEachReadWithTypeDefaultEnumNamesAndConstraints) {
  Reader r("gain: 2\n");
  std::vector<ReadRecord> log;
  r.root.LogReadsTo(&log);
  double gain = 1.5;
  std::int64_t steps = 7;
  bool on = true;
  std::string label = "x";
  r.root.Read("gain", &gain);
  r.root.Require("gain", gain >= 0, gain, "gain >= 0");
  r.root.Read("steps", &steps);
  r.root.Read("on", &on);
  r.root.Read("label", &label);
  ASSERT_EQ(log.size(), 4u);
  EXPECT_EQ(log[0].key, "gain");
  EXPECT_EQ(log[0].type, "number");
  EXPECT_EQ(log[0].default_text, "2");  // the value it holds after the read
  EXPECT_EQ(log[0].constraints, std::vector<std::string>{"gain >= 0"});
  EXPECT_EQ(log[1].type, "integer");
  EXPECT_EQ(log[1].default_text, "7");
  EXPECT_EQ(log[2].type, "boolean");
  EXPECT_EQ(log[3].type, "text");
  EXPECT_TRUE(log[3].constraints.empty());
}

// DescribeKey adds a key's unit and meaning to its record (a controller's option table documents
// itself so), and is silent when the map is not logging.
TEST(ConfigReaderTest, DescribeKeyNotesUnitAndMeaningInTheLog) {
  Reader r("gain: 2\n");
  double gain = 1.5;
  r.root.Read("gain", &gain);
  r.root.DescribeKey("gain", "N/m", "force per metre");  // not logging: nothing to note, no error
  std::vector<ReadRecord> log;
  r.root.LogReadsTo(&log);
  r.root.Read("gain", &gain);
  r.root.DescribeKey("gain", "N/m", "force per metre");
  ASSERT_EQ(log.size(), 1u);
  EXPECT_EQ(log[0].unit, "N/m");
  EXPECT_EQ(log[0].description, "force per metre");
}

// A map limited to a table's keys (LimitKeysTo, as ReadFields does) cannot read another: a key read
// in code beside the table is a programmer error, not a key the schema silently lacks.
TEST(ConfigReaderTest, AMapLimitedToKeysRefusesToReadAnother) {
  Reader r("a: 1\nb: 2\n");
  r.root.LimitKeysTo({"a"});
  double a = 0.0, b = 0.0;
  r.root.Read("a", &a);
  EXPECT_EQ(a, 1.0);
  EXPECT_THROW(r.root.Read("b", &b), std::logic_error);
  EXPECT_THROW(r.root.Has("b"), std::logic_error);
  EXPECT_THROW(r.root.Child("b"), std::logic_error);
  EXPECT_THROW(r.root.Raw("b"), std::logic_error);
  ConfigMap copy(r.root);  // a copy keeps the limit
  EXPECT_THROW(copy.Read("b", &b), std::logic_error);
  r.root.LiftKeyLimit();
  r.root.Read("b", &b);
  EXPECT_EQ(b, 2.0);
}

}  // namespace
}  // namespace perch
