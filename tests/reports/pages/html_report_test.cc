// The report (reports/pages/html_report.h, reports/pages/report_assets.h) of a small sweep and a small Monte
// Carlo batch: the page's content, that it stands alone offline, what it says without matplotlib,
// and a real browser's view of it (headless Chromium: the page loads, every image loads, the
// screenshot is not blank; a Monte Carlo report's headline figures sit in the first 1280x800 screen).
#include "reports/pages/html_report.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/study/study_reader.h"
#include "reports/files/output_files.h"
#include "reports/forms/summary_report.h"
#include "reports/pages/report_assets.h"
#include "reports/pages/report_assets.h"
#include "sweeps/sweep.h"
#include "tests/status_testing.h"

namespace perch {
namespace {

namespace fs = std::filesystem;

std::string Read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

constexpr const char* kStudy = R"(name: report_test
vehicle: {mass_kg: 0.235, inertia_kgm2: 0.002, arm_length_m: 0.075, gravity_mps2: 9.82,
          thrust_coefficient_Ns2: 0.0015, motor_gain_per_s: 20, max_thrust_ratio: 1.8}
plan: {time_scale: 2.0, pitch_profile: cubic, initial_speed_mps: 3.0}
controllers: [{name: GTC, type: gtc}, {name: Mod, type: mod}]
monte_carlo:
  seed: 3
  perturbations: {w0_mps: !Uniform {min: -0.05, max: 0.05}}
sweep:
  axes: [{target: u0_mps, min: -0.15, max: 0.15, points: 9}, {target: z0_m, min: -0.2, max: 0.2, points: 9}]
  inner_samples: 4
)";

// Runs the sweep into `dir` as perch sweep does (without the report).
void WriteSweep(const std::string& dir) {
  fs::remove_all(dir);
  Study study;
  std::string error;
  ASSERT_TRUE(IsOk(LoadStudyFromText(kStudy, "report_test.yaml", &study)));
  ASSERT_TRUE(IsOk(EnsureDirectory(dir)));
  SweepOptions options;
  options.records_path = dir + "/records.csv";
  SweepResult result;
  ASSERT_TRUE(RunSweep(study, options, &result).ok());
  const Grid grid(study, study.sweep);
  ASSERT_TRUE(IsOk(WriteFileAtomically(dir + "/study.resolved.yaml", study.resolved_yaml)));
  ASSERT_TRUE(IsOk(WriteFileAtomically(dir + "/sweep.json", SweepJson(study, grid, options, result).dump() + "\n")));
  ASSERT_TRUE(IsOk(WriteFileAtomically(dir + "/sweep_cells.csv", SuccessMapsCsv(grid, result.maps))));
}

std::vector<std::string> ImageSources(const std::string& html) {
  std::vector<std::string> sources;
  const std::regex img("<img src=\"([^\"]+)\"");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), img); it != std::sregex_iterator(); ++it) {
    sources.push_back((*it)[1]);
  }
  return sources;
}

bool MatplotlibAvailable() {
  return std::system((PythonInterpreter() + " -c 'import matplotlib, numpy' > /dev/null 2>&1").c_str()) == 0;
}

// Each TEST runs in its own process under CTest, and drawing the figures takes most of this
// file's time, so one test builds the report and checks it as a file and then in the browser.
std::string ReportDir() {
  return (fs::temp_directory_path() / ("perch_report_test_" + std::to_string(getpid()))).string();
}

void CheckInChromium(const std::string& dir);
void CheckHeadlineInFirstScreen(const std::string& dir);

// MakeReport into `dir`, through its output folder as `perch report DIR` opens it.
Status MakeReportIn(const std::string& dir) {
  OutputFolder folder;
  OutputFolderOptions options;
  options.dir = dir;
  options.in_place = true;
  if (Status s = folder.Open(options); !s.ok()) return s;
  return MakeReport(folder, ReportOptions{});
}

TEST(HtmlReportTest, ReportOfASweepHasTablesFiguresConfigAndLoadsInChromium) {
  const std::string dir = ReportDir();
  WriteSweep(dir);
  const Status made = MakeReportIn(dir);
  ASSERT_TRUE(made.ok()) << made.message;
  const std::string html = Read(dir + "/index.html");
  EXPECT_NE(html.find("<h2>Sweep summary</h2>"), std::string::npos);
  EXPECT_NE(html.find("<td>GTC</td>"), std::string::npos);
  EXPECT_NE(html.find("<td>Mod</td>"), std::string::npos);
  EXPECT_NE(html.find("Resolved configuration"), std::string::npos);
  // The exact resolved config, escaped: its text appears verbatim where it has no <, > or &.
  const std::string config = Read(dir + "/study.resolved.yaml");
  EXPECT_NE(html.find(HtmlEscape(config)), std::string::npos);
  // Offline: nothing outside the folder, no script, no stylesheet link.
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  if (!MatplotlibAvailable()) GTEST_SKIP() << "python3 matplotlib is missing: figure and browser checks skipped";
  const std::vector<std::string> images = ImageSources(html);
  EXPECT_GE(images.size(), 15u);
  for (const std::string name : {"figures/map_GTC.png", "figures/map_Mod.png", "figures/map_difference_Mod_minus_GTC.png",
                                  "figures/contact_speed_vs_error.png", "figures/hist_contact_U.png",
                                  "figures/trajectory_success.png", "figures/trajectory_failure.png",
                                  "figures/paper_pitch_history.png", "figures/paper_open_loop.png",
                                  "figures/paper_tracking_Case1.png", "figures/paper_tracking_Case2.png"}) {
    EXPECT_NE(std::find(images.begin(), images.end(), name), images.end()) << name;
    EXPECT_TRUE(fs::exists(dir + "/" + std::string(name).replace(std::string(name).size() - 3, 3, "svg"))) << name;
  }
  for (const std::string& src : images) EXPECT_TRUE(fs::exists(dir + "/" + src)) << src;
  CheckInChromium(dir);
  fs::remove_all(dir);
}

// The shipped wind and noise study through the perch binary, report included: the page names each
// controller's flight computer and the sampled wind, and plots success against each disturbance.
TEST(HtmlReportTest, WindAndNoiseStudyRunsAndReportsItsConditions) {
  const std::string dir = ReportDir() + "_wind";
  fs::remove_all(dir);
  const std::string command = std::string(PERCH_BINARY_DIR) + "/perch mc " + PERCH_SOURCE_DIR +
                              "/configs/wind_noise.yaml --samples 24 --quiet --out " + dir + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const std::string html = Read(dir + "/index.html");
  EXPECT_NE(html.find("<h3>Flight computers</h3>"), std::string::npos);
  EXPECT_NE(html.find("<td>GTC-500Hz</td><td>discrete, 500 Hz, zero-order hold</td><td>0.004 s</td>"),
            std::string::npos);
  EXPECT_NE(html.find("<td>GTC</td><td>continuous (ideal)</td>"), std::string::npos);
  EXPECT_NE(html.find("<h3>Plant dispersions, drag and wind</h3>"), std::string::npos);
  EXPECT_NE(html.find("<td>gust_u_mps</td><td>Uniform{min: -1, max: 1}</td>"), std::string::npos);
  EXPECT_NE(html.find("<td>drag_coefficient_Nspm</td><td>Fixed{value: 0.047}</td>"), std::string::npos);
  if (MatplotlibAvailable()) {
    const std::vector<std::string> images = ImageSources(html);
    EXPECT_NE(std::find(images.begin(), images.end(), "figures/success_vs_disturbance.png"), images.end());
  }
  fs::remove_all(dir);
}

std::vector<std::vector<std::string>> ReadCsv(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(Read(path));
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream cells_in(line);
    std::string cell;
    while (std::getline(cells_in, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

// A Monte Carlo report leads with the answer (issue 17): the perturbation box and the success
// envelope in a sentence each, the headline figures before any table, the runs that fail one
// criterion alone (counted here again from records.csv's margins), a typical failure per controller
// (its most common failure kind, from failures.csv) and, in Chromium at 1280x800, the headline
// figures loaded inside the first screen.
TEST(HtmlReportTest, MonteCarloReportLeadsWithTheAnswer) {
  const std::string dir = ReportDir() + "_mc";
  fs::remove_all(dir);
  const std::string command = std::string(PERCH_BINARY_DIR) + "/perch mc " + PERCH_SOURCE_DIR +
                              "/configs/paper_mc.yaml --samples 300 --quiet --out " + dir + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const std::string html = Read(dir + "/index.html");
  const std::size_t box = html.find("<b>Perturbation box.</b> 300 samples");
  const std::size_t envelope = html.find("<b>Success envelope.</b> A run succeeds when it touches the wall by t &le; ");
  const std::size_t tables = html.find("<h2>Monte Carlo summary</h2>");
  ASSERT_NE(box, std::string::npos) << html.substr(0, 2000);
  ASSERT_NE(envelope, std::string::npos);
  ASSERT_NE(tables, std::string::npos);
  EXPECT_LT(box, tables);
  EXPECT_LT(envelope, tables);
  EXPECT_NE(html.find("u0_mps ~ Uniform"), std::string::npos);
  EXPECT_LT(html.find("<h3>What each controller fails on</h3>"), tables);
  // The verdict and whose gains it ranks, beside the forest plot (issue 26 item 2).
  const std::size_t verdict = html.find("<p><b>Verdict.</b> most robust here: ");
  ASSERT_NE(verdict, std::string::npos);
  EXPECT_LT(verdict, html.find("<img src=\"figures/headline_success_rates.png"));
  EXPECT_LT(verdict, box);  // the answer before the conditions
  EXPECT_NE(html.find(HtmlEscape(kGainsNote), verdict), std::string::npos);

  // The sole-criterion counts of summary.json against records.csv's margins.
  const nlohmann::json summary = nlohmann::json::parse(Read(dir + "/summary.json"));
  const std::vector<std::vector<std::string>> records = ReadCsv(dir + "/records.csv");
  ASSERT_GT(records.size(), 1u);
  const std::vector<std::string>& header = records[0];
  std::map<std::string, std::map<std::string, long long>> sole;  // controller -> criterion -> runs
  std::map<std::string, long long> total_sole;
  for (std::size_t r = 1; r < records.size(); ++r) {
    std::map<std::string, std::string> row;
    for (std::size_t c = 0; c < header.size() && c < records[r].size(); ++c) row[header[c]] = records[r][c];
    if (row["outcome"] != "contact") continue;
    std::vector<std::string> failing;
    for (const auto& [name, value] : row) {
      if (name.starts_with("margin_") && std::stod(value) < 0.0) failing.push_back(name);
    }
    if (failing.size() == 1) {
      ++sole[row["controller"]][failing[0]];
      ++total_sole[row["controller"]];
    }
  }
  long long sole_runs = 0;
  for (const auto& v : summary["variants"]) {
    long long sum = 0;
    for (auto it = v["sole_criterion_failures"].begin(); it != v["sole_criterion_failures"].end(); ++it) {
      sum += it.value().get<long long>();
      EXPECT_LE(it.value().get<long long>(), v["criterion_failures"][it.key()].get<long long>()) << it.key();
    }
    EXPECT_EQ(sum, total_sole[v["name"].get<std::string>()]) << v["name"];
    sole_runs += sum;
  }
  EXPECT_GT(sole_runs, 0) << "the check above needs runs that fail one criterion alone";
  EXPECT_EQ(summary["success_criteria"]["max_pitch_rate_radps"].get<double>(), 2.0);
  ASSERT_EQ(summary["initial_errors"].size(), 3u);

  // Each controller's failure trace is of its most common failure kind (failures.csv).
  std::map<std::string, std::map<std::string, long long>> kinds;
  const std::vector<std::vector<std::string>> failures = ReadCsv(dir + "/failures.csv");
  for (std::size_t r = 1; r < failures.size(); ++r) ++kinds[failures[r][1]][failures[r][3]];
  const nlohmann::json traces = nlohmann::json::parse(Read(dir + "/traces/traces.json"));
  std::size_t failure_traces = 0;
  for (const auto& t : traces) {
    if (t["kind"] != "failure") continue;
    ++failure_traces;
    const auto& by_kind = kinds[t["controller"].get<std::string>()];
    const auto most = std::max_element(by_kind.begin(), by_kind.end(),
                                       [](const auto& a, const auto& b) { return a.second < b.second; });
    ASSERT_NE(most, by_kind.end());
    EXPECT_EQ(t["result"]["failed_on"].get<std::string>(), most->first) << t.dump();
    EXPECT_NE(t["chosen_as"].get<std::string>().find("typical failure: " + most->first), std::string::npos);
  }
  EXPECT_EQ(failure_traces, kinds.size());

  if (!MatplotlibAvailable()) GTEST_SKIP() << "python3 matplotlib is missing: figure and browser checks skipped";
  const std::vector<std::string> images = ImageSources(html);
  for (const std::string name : {"figures/headline_success_rates.png", "figures/headline_success_vs_perturbation.png",
                                  "figures/headline_failure_map.png"}) {
    const auto at = std::find(images.begin(), images.end(), name);
    ASSERT_NE(at, images.end()) << name;
    EXPECT_LT(html.find("<img src=\"" + name), tables) << name << " comes after the tables";
  }
  CheckHeadlineInFirstScreen(dir);
  fs::remove_all(dir);
}

// Invalid samples (a mass dispersion below -0.235 kg) are reported apart, beside every rate.
TEST(HtmlReportTest, InvalidSamplesAreReportedApartFromTheRates) {
  const std::string dir = ReportDir() + "_invalid";
  fs::remove_all(dir);
  fs::create_directories(dir + "_study");
  const std::string study = dir + "_study/heavy.yaml";
  std::ofstream(study) << "name: heavy\nmonte_carlo:\n  samples: 40\n  seed: 5\n  perturbations:\n"
                          "    mass_kg: !Uniform {min: -0.4, max: 0.0}\n";
  const std::string command = std::string(PERCH_BINARY_DIR) + "/perch mc " + study + " --quiet --out " + dir +
                              " > /dev/null 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const std::string html = Read(dir + "/index.html");
  EXPECT_NE(html.find("Invalid samples (dispersed plant or wind not physical"), std::string::npos);
  EXPECT_NE(html.find("Violated constraints: mass_kg &gt; 0 ("), std::string::npos);
  EXPECT_NE(html.find("<th>successes / valid samples</th><th>rate</th><th>invalid samples</th>"), std::string::npos);
  EXPECT_NE(html.find(" invalid left out)</h3>"), std::string::npos);
  fs::remove_all(dir);
  fs::remove_all(dir + "_study");
}

TEST(HtmlReportTest, WithoutMatplotlibThePageSaysSoAndKeepsItsTables) {
  const std::string dir = ReportDir() + "_nofigures";
  WriteSweep(dir);
  setenv("PERCH_PYTHON", "/nonexistent/python3", 1);
  const Status made = MakeReportIn(dir);
  const bool ok = made.ok();
  unsetenv("PERCH_PYTHON");
  ASSERT_TRUE(ok) << made.message;
  const std::string html = Read(dir + "/index.html");
  EXPECT_NE(html.find("figures are unavailable"), std::string::npos);
  EXPECT_NE(html.find("<h2>Sweep summary</h2>"), std::string::npos);
  EXPECT_TRUE(ImageSources(html).empty());
  fs::remove_all(dir);
}

TEST(HtmlReportErrorsTest, FolderWithoutResultsIsAnError) {
  const std::string dir = (fs::temp_directory_path() / ("perch_report_empty_" + std::to_string(getpid()))).string();
  fs::create_directories(dir);
  const Status made = MakeReportIn(dir);
  EXPECT_EQ(made.code, StatusCode::kBadInput);
  EXPECT_NE(made.message.find("no summary.json, sweep.json or tune.json"), std::string::npos) << made.message;
  EXPECT_FALSE(fs::exists(dir + "/index.html"));
  fs::remove_all(dir);
}

std::string FindChromium() {
  for (const char* name : {"chromium", "chromium-browser"}) {
    const std::string command = std::string("command -v ") + name + " > /dev/null 2>&1";
    if (std::system(command.c_str()) == 0) return name;
  }
  return "";
}

// Runs headless Chromium on `url` with a fresh profile; `mode` is --dump-dom or --screenshot=FILE.
int RunChromium(const std::string& chromium, const std::string& mode, const std::string& url,
                const std::string& out_file, const std::string& window = "1200,1600") {
  const std::string profile = (fs::temp_directory_path() / ("perch_chromium_" + std::to_string(getpid()))).string();
  fs::remove_all(profile);
  fs::create_directories(profile);
  const std::string command = "timeout 120 " + chromium +
                              " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
                              "--disable-background-networking --disable-component-update --disable-sync "
                              "--hide-scrollbars --window-size=" + window + " --virtual-time-budget=10000 --user-data-dir=" +
                              profile + " " + mode + " '" + url + "' > '" + out_file + "' 2> /dev/null";
  const int rc = std::system(command.c_str());
  fs::remove_all(profile);
  return rc;
}

// The page in a real browser: it loads, every image decodes, the screenshot is not blank.
void CheckInChromium(const std::string& dir) {
  const std::string chromium = FindChromium();
  if (chromium.empty()) {
    GTEST_SKIP() << "headless Chromium is not installed (Debian package `chromium`; .ci/browser.sh installs it "
                    "in CI): the browser test of index.html is skipped";
  }
  const std::string html = Read(dir + "/index.html");
  const std::size_t images = ImageSources(html).size();
  ASSERT_GT(images, 0u);
  std::string error;
  // A copy of the page with a probe that records, after the load event, how many images decoded.
  std::string probe = html;
  probe.insert(probe.rfind("</body>"),
               "<script>window.addEventListener('load', () => { const all = Array.from(document.images); "
               "const ok = all.filter(i => i.complete && i.naturalWidth > 0).length; "
               "document.body.setAttribute('data-images', ok + '/' + all.length); });</script>");
  ASSERT_TRUE(IsOk(WriteFileAtomically(dir + "/probe.html", probe)));
  const std::string dom_file = dir + "/probe.dom";
  ASSERT_EQ(RunChromium(chromium, "--dump-dom", "file://" + dir + "/probe.html", dom_file), 0);
  const std::string dom = Read(dom_file);
  EXPECT_NE(dom.find("perch report: report_test"), std::string::npos) << dom.substr(0, 400);
  const std::string expected = "data-images=\"" + std::to_string(images) + "/" + std::to_string(images) + "\"";
  EXPECT_NE(dom.find(expected), std::string::npos) << "expected " << expected << "; body: "
                                                   << dom.substr(dom.find("<body"), 120);

  // Not blank: a screenshot of the report against one of an empty white page, same size. PNG
  // compresses a uniform image to almost nothing, so text and figures make the file far larger.
  ASSERT_TRUE(IsOk(WriteFileAtomically(dir + "/blank.html", "<!DOCTYPE html><html><body></body></html>")));
  const std::string shot = dir + "/shot.png", blank = dir + "/blank.png";
  RunChromium(chromium, "--screenshot=" + shot, "file://" + dir + "/index.html", dir + "/shot.log");
  RunChromium(chromium, "--screenshot=" + blank, "file://" + dir + "/blank.html", dir + "/blank.log");
  ASSERT_TRUE(fs::exists(shot));
  ASSERT_TRUE(fs::exists(blank));
  const std::string png = Read(shot);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_GT(fs::file_size(shot), 10 * fs::file_size(blank))
      << "screenshot " << fs::file_size(shot) << " bytes, blank page " << fs::file_size(blank) << " bytes";
}

// At 1280x800, the figures of the headline block are decoded and lie inside the first screen (no
// scrolling), and there are two of them (the success-rate forest plot and success against error).
void CheckHeadlineInFirstScreen(const std::string& dir) {
  const std::string chromium = FindChromium();
  if (chromium.empty()) GTEST_SKIP() << "headless Chromium is not installed: the first-screen check is skipped";
  std::string probe = Read(dir + "/index.html");
  probe.insert(probe.rfind("</body>"),
               "<script>window.addEventListener('load', () => { "
               "const all = Array.from(document.querySelectorAll('.headline img')); "
               "const ok = all.filter(i => i.complete && i.naturalWidth > 0).length; "
               "const seen = all.filter(i => { const r = i.getBoundingClientRect(); "
               "return r.height > 100 && r.top >= 0 && r.bottom <= 800 && r.right <= 1280; }).length; "
               "document.body.setAttribute('data-headline', ok + ' loaded, ' + seen + ' in the first 1280x800 of ' + "
               "all.length); });</script>");
  std::string error;
  ASSERT_TRUE(IsOk(WriteFileAtomically(dir + "/probe.html", probe)));
  ASSERT_EQ(RunChromium(chromium, "--dump-dom", "file://" + dir + "/probe.html", dir + "/probe.dom", "1280,800"), 0);
  const std::string dom = Read(dir + "/probe.dom");
  // (Headless Chromium's --dump-dom reports a viewport shorter than the window; the screen of a
  // 1280x800 window, as the screenshot below shows it, is what a reader sees first.)
  EXPECT_NE(dom.find("data-headline=\"2 loaded, 2 in the first 1280x800 of 2\""), std::string::npos)
      << dom.substr(dom.find("<body"), 160);
  RunChromium(chromium, "--screenshot=" + dir + "/first_screen.png", "file://" + dir + "/index.html",
              dir + "/shot.log", "1280,800");
  EXPECT_TRUE(fs::exists(dir + "/first_screen.png"));
}

}  // namespace
}  // namespace perch
