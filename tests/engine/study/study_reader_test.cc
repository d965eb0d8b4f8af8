// Tests for engine/study/section_tables.h: each table lists every key of its section in
// the order study.resolved.yaml writes them, with the default the loader writes for an empty
// study; each range in a table is enforced by the loader with the table's own constraint text;
// each enum's allowed names are the ones the loader's message lists.
#include "engine/study/study_format.h"
#include "engine/study/study_reader.h"

#include <charconv>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <stdlib.h>
#include <yaml-cpp/yaml.h>

#include "controllers/registry.h"
#include "engine/core/config_reader.h"
#include "engine/core/format.h"
#include "engine/core/hash.h"
#include "engine/sampling/plant_validity.h"
#include "tests/status_testing.h"

namespace perch {
namespace {

using ::testing::HasSubstr;

// A sweep needs one axis; with it, every section of a study is present in the resolved form.
constexpr const char* kAxis = "{target: u0_mps, min: -0.1, max: 0.1, points: 5}";
// And one tuned parameter (tune.parameters.*).
constexpr const char* kTuneParameter = "tune: {parameters: {position_gain_Npm: {}}}\n";

std::string LoadError(const std::string& text) {
  Study study;
  const Status loaded = LoadStudyFromText(text, "study.yaml", &study);
  EXPECT_TRUE(loaded.ok() || loaded.code == StatusCode::kBadInput) << loaded.message;
  return loaded.message;
}

// The resolved map of a section path ("simulation.solver", "sweep.axes[]": the first entry). A
// fresh node per step: assigning to a yaml-cpp node would write into the tree.
YAML::Node ResolvedSection(const YAML::Node& node, const std::string& path) {
  if (path.empty()) return node;
  const std::size_t dot = path.find('.');
  std::string part = path.substr(0, dot);
  const std::string rest = dot == std::string::npos ? "" : path.substr(dot + 1);
  if (part.ends_with("[]")) {
    part.resize(part.size() - 2);
    return ResolvedSection(node[part][0], rest);
  }
  if (part == "*") return ResolvedSection(node.begin()->second, rest);  // the map's first entry
  return ResolvedSection(node[part], rest);
}

TEST(StudyReaderTablesTest, ListEveryResolvedKeyInOrderWithItsDefault) {
  Study study;
  ASSERT_TRUE(IsOk(LoadStudyFromText(std::string("sweep: {axes: [") + kAxis + "]}\ngate: {}\nablation: {}\n" + kTuneParameter,
                                     "s.yaml", &study)));
  const YAML::Node resolved = YAML::Load(study.resolved_yaml);
  for (const SectionSpec& section : StudySections()) {
    const YAML::Node map = ResolvedSection(resolved, section.path);
    ASSERT_TRUE(map.IsMap()) << section.path;
    std::vector<std::string> resolved_keys, table_keys;
    for (const auto& entry : map) resolved_keys.push_back(entry.first.Scalar());
    for (const FieldSpec& field : section.fields) table_keys.push_back(field.key);
    EXPECT_EQ(table_keys, resolved_keys) << section.path;
    if (section.path == "sweep.axes[]") continue;  // the axis above is given, not defaulted
    for (const FieldSpec& field : section.fields) {
      if (field.type == FieldType::kSection) continue;
      EXPECT_EQ(map[field.key].Scalar(), field.default_value) << section.path << "." << field.key;
    }
  }
}

// The YAML of a study that sets `key` of section `path` to `value` (and whatever else the section needs).
std::string StudyWith(const std::string& path, const std::string& key, const std::string& value) {
  const std::string entry = key + ": " + value;
  if (path == "sweep.axes[]") {
    std::string axis = "{" + entry;
    for (const char* given : {"target: u0_mps", "min: -0.1", "max: 0.1", "points: 5"}) {
      if (!std::string(given).starts_with(key + ":")) axis += std::string(", ") + given;
    }
    return "sweep: {axes: [" + axis + "}]}\n";
  }
  if (path == "sweep") return std::string("sweep: {axes: [") + kAxis + "], " + entry + "}\n";
  if (path == "tune.parameters.*") return "tune: {parameters: {position_gain_Npm: {" + entry + "}}}\n";
  const std::size_t dot = path.find('.');
  if (dot != std::string::npos) return path.substr(0, dot) + ": {" + path.substr(dot + 1) + ": {" + entry + "}}\n";
  return path + ": {" + entry + "}\n";
}

// A value just outside `bound`, as YAML text and as the message writes it.
struct Outside {
  std::string yaml;
  std::string shown;
};
Outside JustOutside(const FieldSpec& field, const FieldBound& bound, bool below) {
  const double step = bound.inclusive ? 1.0 : 0.0;
  const double value = below ? bound.value - step : bound.value + step;
  if (field.type == FieldType::kInteger) {
    return {std::to_string(static_cast<std::int64_t>(value)), FormatDouble(value)};
  }
  return {FormatDouble(value), FormatDouble(value)};
}

TEST(StudyReaderTablesTest, EnforceEachRangeWithTheTablesMessage) {
  int checked = 0;
  for (const SectionSpec& section : StudySections()) {
    for (const FieldSpec& field : section.fields) {
      for (const bool below : {true, false}) {
        const FieldBound& bound = below ? field.lower : field.upper;
        if (!bound.present) continue;
        const Outside outside = JustOutside(field, bound, below);
        const std::string error = LoadError(StudyWith(section.path, field.key, outside.yaml));
        EXPECT_THAT(error,
                    HasSubstr(field.key + " = " + outside.shown + ". Violated constraint: " + field.Constraint()))
            << section.path << "." << field.key << " = " << outside.yaml;
        ++checked;
      }
    }
  }
  EXPECT_GE(checked, 30);
}

TEST(StudyReaderTablesTest, ListTheEnumNamesTheLoaderAccepts) {
  for (const SectionSpec& section : StudySections()) {
    for (const FieldSpec& field : section.fields) {
      if (field.type != FieldType::kEnum) continue;
      ASSERT_FALSE(field.allowed.empty()) << field.key;
      std::string list;
      for (const std::string& name : field.allowed) list += (list.empty() ? "" : ", ") + name;
      EXPECT_THAT(LoadError(StudyWith(section.path, field.key, "no_such_name")),
                  HasSubstr(field.key + " = no_such_name. Violated constraint: one of " + list))
          << section.path << "." << field.key;
    }
  }
}

TEST(StudyReaderTablesTest, WriteConstraintsInTheCeresForm) {
  FieldSpec samples;
  samples.key = "samples";
  samples.lower = {true, 1, true, ""};
  samples.upper = {true, 0, true, "2^40"};
  EXPECT_EQ(samples.Constraint(), "1 <= samples <= 2^40");
  FieldSpec ratio;
  ratio.key = "max_thrust_ratio";
  ratio.lower = {true, 1, false, ""};
  ratio.note = "(hover)";
  EXPECT_EQ(ratio.Constraint(), "max_thrust_ratio > 1 (hover)");
  FieldSpec rate;
  rate.key = "r";
  rate.upper = {true, 0.5, false, ""};
  EXPECT_EQ(rate.Constraint(), "r < 0.5");
  rate.constraint_words = "a rate in words";
  EXPECT_EQ(rate.Constraint(), "a rate in words");
}

// Regression: study.resolved.yaml kept `cases_file: cases.csv` and no cases, so the study written
// beside a run's results (perch replay RUN_DIR, perch merge, the report) did not load there, or
// loaded other cases. The resolved form holds the file's cases inline, bit for bit.
TEST(StudyReaderTest, ResolvedStudyHoldsTheCasesOfItsCasesFile) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "perch_study_reader_cases_file";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "cases.csv") << "name,u0_mps,z0_m\nA,0.1,0.01\nB,-0.2,0\n";
  std::ofstream(dir / "s.yaml") << "name: cf\ncontrollers: [{name: GTC, type: gtc}]\n"
                                   "cases: [{name: Inline, w0_mps: 0.05}]\ncases_file: cases.csv\n";
  Study study, again;
  ASSERT_TRUE(IsOk(LoadStudyFromFile((dir / "s.yaml").string(), &study)));
  ASSERT_EQ(study.cases.size(), 3u);
  ASSERT_TRUE(IsOk(LoadStudyFromText(study.resolved_yaml, "/elsewhere/study.resolved.yaml", &again)));
  ASSERT_EQ(again.cases.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(again.cases[i].name, study.cases[i].name);
    EXPECT_EQ(again.cases[i].perturbation, study.cases[i].perturbation);
  }
  EXPECT_EQ(again.resolved_yaml, study.resolved_yaml);
  std::filesystem::remove_all(dir);
}

// Issue 25 item 4: a cases file's rows are written into the resolved form as text, not as yaml-cpp
// nodes (25 KB a row); the text is the emitter's own, names it must quote included: loaded back as
// inline cases (emitted from nodes), the resolved form is the same bytes.
TEST(StudyReaderTest, TheCasesFilesRowsInTheResolvedStudyAreTheEmittersText) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("perch_study_reader_case_text_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "cases.csv") << "name,u0_mps,mass_kg\ntrue,0.1,0\nnull,-0.2,0.001\na: b,1e-3,0\nx #y,0,0\n"
                                      "-x,0,0\n\xc3\xa9t\xc3\xa9,0,0\n1e3,0,0\n~,0,0\n[y],0,0\n";
  std::ofstream(dir / "s.yaml") << "name: cf\ncontrollers: [{name: GTC, type: gtc}]\ncases_file: cases.csv\n";
  Study study, again;
  ASSERT_TRUE(IsOk(LoadStudyFromFile((dir / "s.yaml").string(), &study)));
  ASSERT_EQ(study.cases.size(), 9u);
  ASSERT_TRUE(IsOk(LoadStudyFromText(study.resolved_yaml, "/elsewhere/study.resolved.yaml", &again)));
  ASSERT_EQ(again.cases.size(), 9u);
  for (std::size_t i = 0; i < again.cases.size(); ++i) EXPECT_EQ(again.cases[i].name, study.cases[i].name);
  EXPECT_EQ(again.resolved_yaml, study.resolved_yaml);
  std::filesystem::remove_all(dir);
}

// The cases file's content hash travels with the study (Study::input_files), for the run identity:
// a resume must not mix rows of two versions of the file (issue 14, item 5). Its numbers are parsed
// as the YAML's are.
TEST(StudyReaderTest, TheCasesFileIsHashedAndItsNumbersParsedAsYamlNumbers) {
  char pattern[] = "/tmp/perch_study_reader_inputs.XXXXXX";
  ASSERT_NE(::mkdtemp(pattern), nullptr);
  const std::filesystem::path dir = pattern;
  std::ofstream(dir / "s.yaml") << "controllers: [{name: GTC, type: gtc}]\ncases_file: cases.csv\n";
  const auto load = [&](const std::string& csv, Study* study) {
    std::ofstream(dir / "cases.csv", std::ios::trunc) << csv;
    return LoadStudyFromFile((dir / "s.yaml").string(), study);
  };
  Study a, b, c;
  std::string error;
  ASSERT_TRUE(IsOk(load("name,u0_mps\nA,0.1\n", &a)));
  ASSERT_EQ(a.input_files.size(), 1u);
  EXPECT_EQ(a.input_files[0].key, "cases_file");
  EXPECT_EQ(a.input_files[0].path, "cases.csv");
  EXPECT_EQ(a.input_files[0].hash, ConfigHash("name,u0_mps\nA,0.1\n"));
  ASSERT_TRUE(IsOk(load("name,u0_mps\nA,0.2\n", &b)));
  EXPECT_NE(b.input_files[0].hash, a.input_files[0].hash);
  EXPECT_TRUE(IsBadInput(load("name,u0_mps\nA,1e-400\n", &c), &error));
  EXPECT_NE(error.find("u0_mps = 1e-400. The number underflows"), std::string::npos) << error;
  std::filesystem::remove_all(dir);
}

// Issue 14: a folder, an empty file or `~` loaded as a study of defaults, and a second YAML
// document was dropped. Every command loads through LoadStudyFromFile.
TEST(StudyReaderTest, RefusesAFolderAnEmptyFileANullDocumentAndASecondDocument) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("perch_study_reader_not_a_study_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir / "folder.yaml");
  std::ofstream(dir / "empty.yaml").flush();
  std::ofstream(dir / "null.yaml") << "~\n";
  std::ofstream(dir / "scalar.yaml") << "3\n";
  std::ofstream(dir / "two.yaml") << "name: a\n---\nname: b\n";
  std::ofstream(dir / "end_marker.yaml") << "name: a\n---\n";
  std::ofstream(dir / "three.yaml") << "---\nname: a\n--- # b\nname: b\n---\nname: c\n";
  const std::pair<const char*, const char*> expected[] = {
      {"folder.yaml", "folder.yaml: is a directory. Expected a study YAML file"},
      {"empty.yaml", "empty.yaml:1: the study is empty"},
      {"null.yaml", "null.yaml:1: the study is empty"},
      {"scalar.yaml", "the document is 3. Expected a map of keys to values"},
      {"two.yaml", "two.yaml:2: a second YAML document (after ---). Expected one study per file"},
      {"three.yaml", "three.yaml:3: a second YAML document"},
      {"end_marker.yaml", "end_marker.yaml:2: a second YAML document"},
  };
  for (const auto& [file, message] : expected) {
    Study study;
    std::string error;
    EXPECT_TRUE(IsBadInput(LoadStudyFromFile((dir / file).string(), &study), &error)) << file;
    EXPECT_THAT(error, HasSubstr(message)) << file;
  }
  std::filesystem::remove_all(dir);
}

// Issue 14: the duplicate-name checks were O(n^2) (44 s for a 200k-row cases_file). They use a
// sorted set now; what remains is about linear, mostly yaml-cpp building and emitting the resolved
// study (20 values per case). `perch validate`, Release, on a loaded 2-core machine: 50k rows 20.6 s
// before, 9.4 s after; 200k rows 200 s before, 41 to 59 s after. The test checks the set's answers
// on 20k rows, not a time (too noisy on a shared machine).
TEST(StudyReaderTest, ALargeCasesFileLoadsAndARepeatedNameInItIsFound) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("perch_study_reader_large_cases_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  {
    std::ofstream csv(dir / "cases.csv");
    csv << "name,u0_mps\n";
    for (int i = 0; i < 20000; ++i) csv << "C" << i << "," << (i % 100) * 0.001 << "\n";
  }
  std::ofstream(dir / "s.yaml") << "name: large\ncontrollers: [{name: GTC, type: gtc}]\n"
                                   "cases: [{name: C19999x}]\ncases_file: cases.csv\n";
  Study study;
  std::string error;
  ASSERT_TRUE(IsOk(LoadStudyFromFile((dir / "s.yaml").string(), &study)));
  EXPECT_EQ(study.cases.size(), 20001u);
  // A name repeated within the file, or one of an inline case, is found and named.
  std::ofstream(dir / "cases.csv", std::ios::app) << "C12345,0\n";
  EXPECT_TRUE(IsBadInput(LoadStudyFromFile((dir / "s.yaml").string(), &study), &error));
  EXPECT_THAT(error, HasSubstr("case name C12345 in cases.csv is used twice"));
  std::ofstream(dir / "s.yaml") << "name: large\ncontrollers: [{name: GTC, type: gtc}]\n"
                                   "cases: [{name: C7}]\ncases_file: cases.csv\n";
  EXPECT_TRUE(IsBadInput(LoadStudyFromFile((dir / "s.yaml").string(), &study), &error));
  EXPECT_THAT(error, HasSubstr("case name C7 in cases.csv is used twice"));
  std::filesystem::remove_all(dir);
}

// ---- Documented defaults: a default written out as its documented decimal is the same value ----

// `text` as the documented decimal of a number that is not an integer: 15 significant digits
// (every decimal of up to 15 digits round-trips through a double); other scalars unchanged.
std::string DocumentedDecimal(const std::string& text) {
  if (text.find_first_of(".eE") == std::string::npos) return text;  // an integer, a name or a switch
  double value = 0.0;
  const auto parsed = std::from_chars(text.data(), text.data() + text.size(), value);
  if (parsed.ec != std::errc() || parsed.ptr != text.data() + text.size()) return text;
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.15g", value);
  return buffer;
}

// A copy of `node` with every number written as its documented decimal.
YAML::Node WithDocumentedDecimals(const YAML::Node& node) {
  if (node.IsScalar()) return YAML::Node(DocumentedDecimal(node.Scalar()));
  YAML::Node out(node.Type());
  if (node.IsMap()) {
    for (const auto& entry : node) out[entry.first.Scalar()] = WithDocumentedDecimals(entry.second);
  } else if (node.IsSequence()) {
    for (const auto& item : node) out.push_back(WithDocumentedDecimals(item));
  }
  return out;
}

// Every numeric default of the section tables prints as a decimal that reads back as the same
// double (a default computed as 2 * 0.235 * 5 = 2.3499999999999996 would document as 2.35, and a
// study that writes 2.35 would then run, and hash, differently from one that leaves it out).
TEST(StudyReaderDefaultsTest, EveryTableDefaultReadsBackFromItsDocumentedDecimal) {
  for (const SectionSpec& section : StudySections()) {
    for (const FieldSpec& field : section.fields) {
      if (field.type != FieldType::kNumber) continue;
      double value = 0.0;
      const std::string& text = field.default_value;
      ASSERT_EQ(std::from_chars(text.data(), text.data() + text.size(), value).ec, std::errc())
          << section.path << "." << field.key << " = " << text;
      const std::string documented = DocumentedDecimal(text);
      double back = 0.0;
      std::from_chars(documented.data(), documented.data() + documented.size(), back);
      EXPECT_EQ(back, value) << section.path << "." << field.key << ": default " << text << " documents as "
                             << documented;
    }
  }
}

// The resolved study of an empty file (every table's defaults and the default controllers'
// options), and a study of one entry of each registered controller type: written back with each
// number as its documented decimal, they load to the same resolved text. So writing a default
// explicitly never makes a variant's options differ (the gate's "(changed)").
TEST(StudyReaderDefaultsTest, WritingEveryDefaultExplicitlyResolvesToTheSameStudy) {
  std::vector<std::string> studies = {std::string("sweep: {axes: [") + kAxis + "]}\ngate: {}\n" + kTuneParameter};
  for (const std::string& type : RegisteredControllerTypes()) {
    studies.push_back("controllers: [{name: X, type: " + type + "}]\n");
  }
  for (const std::string& text : studies) {
    Study defaults, explicit_study;
    ASSERT_TRUE(IsOk(LoadStudyFromText(text, "defaults.yaml", &defaults)));
    const YAML::Node written = WithDocumentedDecimals(YAML::Load(defaults.resolved_yaml));
    ASSERT_TRUE(IsOk(LoadStudyFromText(YAML::Dump(written), "explicit.yaml", &explicit_study)));
    const std::string before = EmitSequenceEntry(defaults.resolved_yaml, "controllers", 0);
    const std::string after = EmitSequenceEntry(explicit_study.resolved_yaml, "controllers", 0);
    EXPECT_EQ(after, before) << text << DescribeYamlDifference(defaults.resolved_yaml, explicit_study.resolved_yaml);
    EXPECT_EQ(explicit_study.resolved_yaml, defaults.resolved_yaml)
        << text << DescribeYamlDifference(defaults.resolved_yaml, explicit_study.resolved_yaml);
  }
}


// ---- Relative dispersions (scale: relative) ----

const PerturbationSpec& Dispersion(const Study& study, PerturbationTarget target) {
  for (const PerturbationSpec& p : study.monte_carlo.perturbations) {
    if (p.target == target) return p;
  }
  throw std::logic_error("no dispersion of " + ToString(target));
}

TEST(StudyReaderRelativeTest, AFractionOfTheNominalValueResolvesToTheAdditiveDelta) {
  Study study;
  ASSERT_TRUE(IsOk(LoadStudyFromText("vehicle: {mass_kg: 0.5}\nmonte_carlo:\n  perturbations:\n"
                                     "    mass_kg: !Normal {mean: 0.01, stddev: 0.05, scale: relative}\n"
                                     "    inertia_kgm2: {distribution: uniform, min: -0.1, max: 0.2, scale: relative}\n",
                                     "s.yaml", &study)));
  const PerturbationSpec& mass = Dispersion(study, PerturbationTarget::kMass);
  EXPECT_EQ(mass.scale, DispersionScale::kRelative);
  EXPECT_EQ(mass.distribution.kind, DistributionKind::kNormal);
  EXPECT_EQ(mass.distribution.mean, 0.01 * 0.5);
  EXPECT_EQ(mass.distribution.stddev, 0.05 * 0.5);
  EXPECT_EQ(mass.written.stddev, 0.05);
  const PerturbationSpec& inertia = Dispersion(study, PerturbationTarget::kInertia);
  EXPECT_EQ(inertia.distribution.min, -0.1 * study.vehicle.inertia_kgm2);
  EXPECT_EQ(inertia.distribution.max, 0.2 * study.vehicle.inertia_kgm2);
  EXPECT_EQ(DescribeDispersion(mass),
            "Normal{mean: 0.01, stddev: 0.05} relative to the nominal 0.5 = Normal{mean: 0.005, stddev: 0.025} additive");
  // The resolved study keeps what was written, scale included, and loads to the same design.
  EXPECT_THAT(study.resolved_yaml, HasSubstr("scale: relative"));
  Study again;
  ASSERT_TRUE(IsOk(LoadStudyFromText(study.resolved_yaml, "resolved.yaml", &again)));
  EXPECT_EQ(again.resolved_yaml, study.resolved_yaml);
  EXPECT_EQ(Dispersion(again, PerturbationTarget::kMass).distribution.stddev, mass.distribution.stddev);
}

// Additive stays the default, and an additive study's resolved form gains no `scale` key (the shipped
// configs' outputs stay byte for byte as before).
TEST(StudyReaderRelativeTest, AdditiveIsTheDefaultAndWritesNoScale) {
  Study study;
  ASSERT_TRUE(IsOk(LoadStudyFromText("monte_carlo: {perturbations: {mass_kg: !Normal {mean: 0, stddev: 0.01}}}\n",
                                     "s.yaml", &study)));
  const PerturbationSpec& mass = Dispersion(study, PerturbationTarget::kMass);
  EXPECT_EQ(mass.scale, DispersionScale::kAdditive);
  EXPECT_EQ(mass.distribution.stddev, 0.01);
  const YAML::Node written = YAML::Load(study.resolved_yaml)["monte_carlo"]["perturbations"]["mass_kg"];
  ASSERT_TRUE(written.IsMap());
  EXPECT_FALSE(written["scale"]) << study.resolved_yaml;
  ASSERT_TRUE(IsOk(LoadStudyFromText("monte_carlo: {perturbations: {mass_kg: !Normal {mean: 0, stddev: 0.01, "
                                     "scale: additive}}}\n", "s.yaml", &study)));
  EXPECT_EQ(Dispersion(study, PerturbationTarget::kMass).distribution.stddev, 0.01);
}

// The invalid-plant warning of perch validate reads the resolved spread, and says it was relative.
TEST(StudyReaderRelativeTest, TheInvalidPlantWarningAppliesToTheResolvedSpread) {
  Study study;
  ASSERT_TRUE(IsOk(LoadStudyFromText("monte_carlo: {perturbations: {mass_kg: !Normal {mean: 0, stddev: 0.5, "
                                     "scale: relative}}}\n", "s.yaml", &study)));
  const std::vector<std::string> warnings = DispersionWarnings(study.vehicle, study.monte_carlo.perturbations);
  std::string all;
  for (const std::string& line : warnings) all += line + "\n";
  EXPECT_THAT(all, HasSubstr("monte_carlo.perturbations.mass_kg = Normal{mean: 0, stddev: 0.5} relative to "
                                     "the nominal 0.235 = Normal{mean: 0, stddev: 0.1175} additive can leave no "
                                     "physical plant"));
}

TEST(StudyReaderRelativeTest, RefusedWhereThereIsNoPositiveNominalValue) {
  EXPECT_THAT(LoadError("monte_carlo: {perturbations: {z0_m: !Uniform {min: -1, max: 1, scale: relative}}}\n"),
              HasSubstr("monte_carlo.perturbations.z0_m.scale = relative. Violated constraint: a plant parameter"));
  EXPECT_THAT(LoadError("monte_carlo: {perturbations: {wind_u_mps: !Fixed {value: 0.1, scale: relative}}}\n"),
              HasSubstr("wind_u_mps.scale = relative. Violated constraint"));
  EXPECT_THAT(LoadError("monte_carlo: {perturbations: {mass_kg: !Normal {mean: 0, stddev: 0, scale: relative}}}\n"),
              HasSubstr("stddev = 0. Violated constraint: stddev > 0"));
  EXPECT_THAT(LoadError("monte_carlo: {perturbations: {mass_kg: !Normal {mean: 0, stddev: 1, scale: half}}}\n"),
              HasSubstr("mass_kg.scale = half. Violated constraint: one of additive, relative"));
}

}  // namespace
}  // namespace perch
