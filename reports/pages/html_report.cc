#include "reports/pages/html_report.h"
#include "reports/pages/report_inputs.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/core/format.h"
#include "engine/core/text_file.h"
#include "reports/forms/summary_report.h"

namespace perch {
namespace {

namespace fs = std::filesystem;

bool ReadJson(const std::string& path, nlohmann::json* json) {
  std::string text;
  if (!ReadWholeFile(path, kDataFileLimitBytes, &text)) return false;
  *json = nlohmann::json::parse(text, nullptr, false);
  return !json->is_discarded();
}

std::string Num(const nlohmann::json& v, const char* format = "%.4g") {
  if (!v.is_number()) return "&ndash;";
  char b[64];
  std::snprintf(b, sizeof(b), format, v.get<double>());
  return b;
}

// The two-sided McNemar p, or "p < 1e-300 (log10 p = ...)" where it underflowed; summaries
// written before the log10 field show the p-value alone.
std::string PairedPValue(const nlohmann::json& pair) {
  const nlohmann::json& p = pair["mcnemar_p_two_sided"];
  const auto log10_p = pair.find("mcnemar_log10_p_two_sided");
  if (!p.is_number() || log10_p == pair.end() || !log10_p->is_number() || p.get<double>() >= 1e-300) {
    return Num(p, "%.3g");
  }
  return HtmlEscape(PValueText(p.get<double>(), log10_p->get<double>()));
}

std::string Interval(const nlohmann::json& v) {
  if (!v.is_array() || v.size() != 2) return "&ndash;";
  return "[" + Num(v[0], "%.4f") + ", " + Num(v[1], "%.4f") + "]";
}

constexpr const char* kStyle = R"(
body { font-family: sans-serif; max-width: 1100px; margin: 1.5em auto; padding: 0 1em; color: #222; }
h1 { font-size: 1.6em; } h2 { border-bottom: 1px solid #ccc; padding-bottom: 0.2em; margin-top: 1.8em; }
table { border-collapse: collapse; margin: 0.6em 0; font-size: 0.92em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.6em; text-align: right; }
th { background: #f0f0f0; } td:first-child, th:first-child { text-align: left; }
figure { display: inline-block; margin: 0.6em; vertical-align: top; width: 500px; max-width: 100%; }
figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-size: 0.88em; color: #444; }
pre { background: #f7f7f7; border: 1px solid #ddd; padding: 0.8em; overflow-x: auto; font-size: 0.85em; }
.note { background: #fff4d6; border: 1px solid #e0c060; padding: 0.5em 0.8em; }
.headline { display: flex; gap: 1em; align-items: flex-start; }
.headline .lead { flex: 0 0 390px; font-size: 0.92em; } .headline .lead p { margin: 0.3em 0 0.6em; }
.headline figure { width: auto; margin: 0; } .headline .lead figure img { width: 390px; }
.headline .wide img { width: 690px; } figure.wide { width: auto; }
)";

// How each controller ran (continuous or a discrete flight computer) and what the plant and the air
// did beyond the initial errors.
void ConditionsTables(const nlohmann::json& s, std::ostringstream& out) {
  out << "<h3>Flight computers</h3>\n<table><tr><th>controller</th><th>law</th><th>pose delay</th>"
         "<th>noise standard deviations per tick</th></tr>\n";
  for (const auto& v : s["variants"]) {
    if (!v.contains("flight_computer")) continue;
    const auto& fc = v["flight_computer"];
    const double rate = fc.value("rate_hz", 0.0);
    std::string noise;
    for (auto it = fc["noise_stddev"].begin(); it != fc["noise_stddev"].end(); ++it) {
      if (it.value().get<double>() != 0.0) noise += (noise.empty() ? "" : ", ") + it.key() + " " + Num(it.value());
    }
    char law[96];
    if (rate > 0.0) std::snprintf(law, sizeof law, "discrete, %g Hz, zero-order hold", rate);
    else std::snprintf(law, sizeof law, "continuous (ideal)");
    out << "<tr><td>" << HtmlEscape(v.value("name", "")) << "</td><td>" << law << "</td><td>"
        << (rate > 0.0 ? Num(fc["pose_delay_s"]) + " s" : std::string("&ndash;")) << "</td><td>"
        << (noise.empty() ? std::string("none") : HtmlEscape(noise)) << "</td></tr>\n";
  }
  out << "</table>\n";
  if (!s.contains("disturbances") || s["disturbances"].empty()) {
    out << "<p>Plant and air: the nominal vehicle in still air (no dispersion, no drag, no wind).</p>\n";
    return;
  }
  out << "<h3>Plant dispersions, drag and wind</h3>\n<table><tr><th>target</th><th>distribution</th></tr>\n";
  for (const auto& d : s["disturbances"]) {
    out << "<tr><td>" << HtmlEscape(d.value("target", "")) << "</td><td>" << HtmlEscape(d.value("distribution", ""))
        << "</td></tr>\n";
  }
  out << "</table>\n";
}

// The samples whose dispersed plant or wind is not physical, apart from every rate.
void InvalidSamples(const nlohmann::json& s, std::ostringstream& out) {
  const long long invalid = s.value("invalid_samples", 0LL);
  out << "<p>Invalid samples (dispersed plant or wind not physical: not simulated, in no rate, interval, paired "
         "count or quantile): <b>"
      << invalid << "</b> of " << s.value("samples", 0) << ".";
  if (invalid > 0 && s.contains("invalid") && s["invalid"].contains("by_constraint")) {
    out << " Violated constraints:";
    for (auto it = s["invalid"]["by_constraint"].begin(); it != s["invalid"]["by_constraint"].end(); ++it) {
      out << " " << HtmlEscape(it.key()) << " (" << it.value().get<long long>() << ")";
    }
    out << ".";
  }
  out << "</p>\n";
}

// "u0_mps ~ Uniform[-0.3, 0.3], ..." for a list of {target, distribution}.
std::string DistributionList(const nlohmann::json& list) {
  std::string text;
  for (const auto& d : list) {
    text += (text.empty() ? "" : "; ") + d.value("target", "") + " ~ " + d.value("distribution", "");
  }
  return text;
}

// The first two sentences: what was sampled, and what counts as a perch.
void HeadlineSentences(const nlohmann::json& s, std::ostringstream& out) {
  const nlohmann::json none = nlohmann::json::array();
  const std::string errors = DistributionList(s.value("initial_errors", none));
  const std::string disturbances = DistributionList(s.value("disturbances", none));
  out << "<p><b>Perturbation box.</b> " << s.value("samples", 0) << " samples, each adding to the planned start "
      << (errors.empty() ? std::string("no initial error") : HtmlEscape(errors)) << " (deltas from nominal)"
      << (disturbances.empty() ? std::string(", with the nominal vehicle in still air")
                               : "; the plant and the air: " + HtmlEscape(disturbances))
      << ".</p>\n";
  if (!s.contains("success_criteria")) return;
  const nlohmann::json& c = s["success_criteria"];
  out << "<p><b>Success envelope.</b> A run succeeds when it touches the wall by t &le; "
      << Num(c["max_contact_time_s"]) << " s with " << Num(c["min_normal_speed_mps"]) << " &le; U &le; "
      << Num(c["max_normal_speed_mps"]) << " m/s, |W| &le; " << Num(c["max_tangential_speed_mps"])
      << " m/s, |&theta; &minus; 90&deg;| &le; " << Num(c["pitch_tolerance_rad"]) << " rad, |q| &le; "
      << Num(c["max_pitch_rate_radps"]) << " rad/s and |z &minus; z<sub>target</sub>| &le; "
      << Num(c["height_tolerance_m"]) << " m.</p>\n";
}

// The printed summary's opening (reports/forms/summary_report.h) from summary.json: the verdict and
// whose gains it ranks.
void Verdict(const nlohmann::json& s, std::ostringstream& out) {
  std::vector<RankedVariant> variants;
  for (const auto& v : s["variants"]) {
    variants.push_back({v.value("name", ""), v.value("successes", 0LL), v.value("valid_samples", 0LL)});
  }
  // A number or nothing: a summary written before the log10 field, or a hand-edited one, still renders
  // (a pair without its p counts as not told apart).
  auto number = [](const nlohmann::json& pair, const char* key, double otherwise) {
    const auto it = pair.find(key);
    return it != pair.end() && it->is_number() ? it->get<double>() : otherwise;
  };
  std::vector<PairedVerdict> pairs;
  for (const auto& p : s.value("paired", nlohmann::json::array())) {
    const double two_sided = number(p, "mcnemar_p_two_sided", 1.0);
    pairs.push_back({p.value("a", ""), p.value("b", ""), two_sided,
                     number(p, "mcnemar_log10_p_two_sided", two_sided > 0.0 ? std::log10(two_sided) : -300.0)});
  }
  out << "<p><b>Verdict.</b> " << HtmlEscape(VerdictText(variants, pairs)) << ". <i>" << HtmlEscape(kGainsNote)
      << ".</i></p>\n";
}

void FigureTag(const std::string& dir, const nlohmann::json& f, const char* css_class, std::ostringstream& out) {
  const std::string png = f.value("png", ""), svg = f.value("svg", "");
  std::error_code ec;  // a name too long or unreadable is a missing figure, never an exception
  if (png.empty() || !fs::exists(dir + "/" + png, ec)) return;
  out << "<figure" << (*css_class ? std::string(" class=\"") + css_class + "\"" : std::string()) << "><img src=\""
      << HtmlEscape(png) << "\" alt=\"" << HtmlEscape(f.value("title", "")) << "\">"
      << "<figcaption><b>" << HtmlEscape(f.value("title", "")) << ".</b> " << HtmlEscape(f.value("caption", ""));
  if (!svg.empty()) out << " (<a href=\"" << HtmlEscape(svg) << "\">SVG</a>)";
  out << "</figcaption></figure>\n";
}

constexpr const char* kHeadlineSection = "Headline";  // figures.py's section of the headline figures

// The answer first: the verdict and the two sentences beside the success-rate forest plot, the success
// against the strongest perturbation targets, where each controller fails and on what, then the other
// targets.
void Headline(const std::string& dir, const nlohmann::json& s, const nlohmann::json& figures,
              std::ostringstream& out) {
  std::map<std::string, const nlohmann::json*> headline;
  for (const auto& f : figures) {
    if (f.value("section", "") == kHeadlineSection) headline[f.value("png", "")] = &f;
  }
  auto figure = [&](const char* name, const char* css_class) {
    const auto it = headline.find(std::string("figures/") + name + ".png");
    if (it != headline.end()) FigureTag(dir, *it->second, css_class, out);
  };
  out << "<div class=\"headline\"><div class=\"lead\">\n";
  Verdict(s, out);
  HeadlineSentences(s, out);
  figure("headline_success_rates", "");
  out << "</div>\n";
  figure("headline_success_vs_perturbation", "wide");
  out << "</div>\n";
  figure("headline_failure_map", "wide");
  figure("headline_success_vs_perturbation_more", "wide");
  out << "<h3>What each controller fails on</h3>\n<p>Among the runs that reach the wall: the runs that fail "
         "that criterion alone (what relaxing that one limit would recover), and in brackets every run that "
         "fails it, with others (the counts overlap).</p>\n<table><tr><th>controller</th>";
  const nlohmann::json& first = s["variants"][0];
  for (auto it = first["criterion_failures"].begin(); it != first["criterion_failures"].end(); ++it) {
    out << "<th>" << HtmlEscape(it.key()) << "</th>";
  }
  out << "<th>no contact</th></tr>\n";
  for (const auto& v : s["variants"]) {
    out << "<tr><td>" << HtmlEscape(v.value("name", "")) << "</td>";
    const nlohmann::json sole = v.value("sole_criterion_failures", nlohmann::json::object());
    for (auto it = v["criterion_failures"].begin(); it != v["criterion_failures"].end(); ++it) {
      const auto alone = sole.find(it.key());
      out << "<td>" << (alone != sole.end() ? std::to_string(alone->get<long long>()) : std::string("&ndash;"))
          << " (" << it.value().get<long long>() << ")</td>";
    }
    out << "<td>" << v.value("no_contact", 0LL) << "</td></tr>\n";
  }
  out << "</table>\n";
}

void McTables(const nlohmann::json& s, std::ostringstream& out) {
  out << "<h2>Monte Carlo summary</h2>\n<p>" << s.value("samples", 0) << " samples (sampler "
      << HtmlEscape(s.value("sampler", "?")) << ", seed " << s.value("seed", 0) << ")"
      << (s.value("complete", true) ? "" : " &mdash; <b>incomplete (interrupted)</b>") << ".</p>\n";
  InvalidSamples(s, out);
  out << "<table><tr><th>controller</th><th>successes / valid samples</th><th>rate</th><th>invalid samples</th>"
         "<th>Wilson 95 %</th><th>Clopper-Pearson 95 %</th></tr>\n";
  for (const auto& v : s["variants"]) {
    out << "<tr><td>" << HtmlEscape(v.value("name", "")) << "</td><td>" << v.value("successes", 0) << " / "
        << v.value("valid_samples", v.value("samples", 0)) << "</td><td>" << Num(v["success_rate"], "%.4f")
        << "</td><td>" << v.value("invalid_samples", 0) << "</td><td>" << Interval(v["wilson_95"]) << "</td><td>"
        << Interval(v["clopper_pearson_95"]) << "</td></tr>\n";
  }
  out << "</table>\n<h3>Failures per criterion (among contacts) and outcomes</h3>\n<table><tr><th>controller</th>";
  const nlohmann::json& first = s["variants"][0];
  for (auto it = first["criterion_failures"].begin(); it != first["criterion_failures"].end(); ++it) {
    out << "<th>" << HtmlEscape(it.key()) << "</th>";
  }
  out << "<th>outcomes</th></tr>\n";
  for (const auto& v : s["variants"]) {
    out << "<tr><td>" << HtmlEscape(v.value("name", "")) << "</td>";
    for (auto it = v["criterion_failures"].begin(); it != v["criterion_failures"].end(); ++it) {
      out << "<td>" << it.value().get<long long>() << "</td>";
    }
    std::string outcomes;
    for (auto it = v["outcomes"].begin(); it != v["outcomes"].end(); ++it) {
      outcomes += (outcomes.empty() ? "" : ", ") + it.key() + " " + std::to_string(it.value().get<long long>());
    }
    out << "<td>" << HtmlEscape(outcomes) << "</td></tr>\n";
  }
  out << "</table>\n<h3>Contact envelope (median and 95th percentile, with 95 % intervals)</h3>\n"
         "<table><tr><th>controller</th><th>quantity</th><th>count</th><th>min</th><th>median</th><th>p95</th>"
         "<th>max</th></tr>\n";
  for (const auto& v : s["variants"]) {
    for (const char* q : {"u_mps", "w_mps", "pitch_rad", "q_radps", "z_m", "time_s"}) {
      if (!v["contact_envelope"].contains(q)) continue;
      const auto& e = v["contact_envelope"][q];
      std::string median = "&ndash;", p95 = "&ndash;";
      for (const auto& qe : e["quantiles"]) {
        const std::string text = Num(qe["value"]) + " " + Interval(qe["ci_95"]);
        if (qe["p"].get<double>() == 0.5) median = text;
        if (qe["p"].get<double>() == 0.95) p95 = text;
      }
      out << "<tr><td>" << HtmlEscape(v.value("name", "")) << "</td><td>" << q << "</td><td>" << e.value("count", 0)
          << "</td><td>" << Num(e["min"]) << "</td><td>" << median << "</td><td>" << p95 << "</td><td>"
          << Num(e["max"]) << "</td></tr>\n";
    }
  }
  out << "</table>\n";
  if (s.contains("paired") && s["paired"].is_array()) {
    out << "<h3>Paired comparison (the same valid samples; " << s.value("invalid_samples", 0LL)
        << " invalid left out)</h3>\n<table><tr><th>pair</th><th>both</th><th>only A</th>"
           "<th>only B</th><th>neither</th><th>McNemar exact p</th></tr>\n";
    for (const auto& p : s["paired"]) {
      out << "<tr><td>" << HtmlEscape(p.value("a", "") + " vs " + p.value("b", "")) << "</td><td>"
          << p.value("both_succeed", 0) << "</td><td>" << p.value("only_a", 0) << "</td><td>" << p.value("only_b", 0)
          << "</td><td>" << p.value("neither", 0) << "</td><td>" << PairedPValue(p)
          << "</td></tr>\n";
    }
    out << "</table>\n";
  }
}

void SweepTables(const nlohmann::json& s, std::ostringstream& out) {
  out << "<h2>Sweep summary</h2>\n<p>Mode <b>" << HtmlEscape(s.value("mode", "")) << "</b>; axes: ";
  bool first = true;
  for (const auto& a : s["axes"]) {
    out << (first ? "" : " &times; ") << HtmlEscape(a.value("target", "")) << " &isin; [" << Num(a["min"]) << ", "
        << Num(a["max"]) << "] in " << a.value("points", 0) << " points";
    first = false;
  }
  const long long inner = s.value("inner_samples", 0LL);
  out << "; " << (inner > 0 ? std::to_string(inner) + " inner Monte Carlo samples per point"
                            : std::string("one deterministic run per point"))
      << (s.value("complete", true) ? "" : " &mdash; <b>incomplete (interrupted)</b>") << ".</p>\n";
  out << "<table><tr><th>runs used</th><th>uniform grid</th><th>share</th><th>points evaluated</th></tr>"
      << "<tr><td>" << s.value("runs", 0ULL) << "</td><td>" << s.value("uniform_runs", 0ULL) << "</td><td>"
      << Num(s.value("run_fraction_of_uniform", 0.0) * 100.0, "%.1f") << " %</td><td>" << s.value("nodes_evaluated", 0ULL)
      << " of " << s.value("nodes", 0ULL)
      << (s.value("nodes_not_run", 0ULL) > 0 ? "; " + std::to_string(s.value("nodes_not_run", 0ULL)) +
                                                   " not run (empty in the maps)"
                                             : std::string())
      << "</td></tr></table>\n";
  if (s.contains("sensitivity_seed") && s["sensitivity_seed"].is_object()) {
    const nlohmann::json& seed = s["sensitivity_seed"];
    std::string unseeded;
    long long seeded = 0, total = 0;
    for (const auto& v : seed.value("variants", nlohmann::json::array())) {
      ++total;
      if (v.value("seeded", false)) {
        ++seeded;
      } else {
        unseeded += (unseeded.empty() ? "" : "; ") + v.value("name", "") + ": " + v.value("note", "");
      }
    }
    out << "<p>Sensitivity seed: " << seed.value("squares_refined_by_seed_only", 0ULL)
        << " squares refined because the success boundary linearised from the sensitivities passes through "
           "them while the plain rule found them settled (" << seeded << " of " << total << " controllers seeded"
        << (unseeded.empty() ? "" : "; plain rule only for " + HtmlEscape(unseeded)) << ").</p>\n";
  }
  out << "<table><tr><th>controller</th><th>grid average of the success rate (unweighted mean over the points)</th><th>points with rate &ge; 0.5</th>"
         "<th>most-failing criterion (points)</th></tr>\n";
  for (const auto& v : s["variants"]) {
    double sum = 0.0;
    long long n = 0, above = 0, not_run = 0;
    std::map<std::string, long long> failing;
    auto visit = [&](const nlohmann::json& rate, const nlohmann::json& fail) {
      if (!rate.is_number()) {  // a point that did not run (an interrupted sweep)
        ++not_run;
        return;
      }
      sum += rate.get<double>();
      ++n;
      if (rate.get<double>() >= 0.5) ++above;
      ++failing[fail.get<std::string>()];
    };
    const auto& rates = v["success_rate"];
    const auto& fails = v["most_failing"];
    for (std::size_t i = 0; i < rates.size(); ++i) {
      if (rates[i].is_array()) {
        for (std::size_t j = 0; j < rates[i].size(); ++j) visit(rates[i][j], fails[i][j]);
      } else {
        visit(rates[i], fails[i]);
      }
    }
    std::string f;
    for (const auto& [name, count] : failing) f += (f.empty() ? "" : ", ") + name + " " + std::to_string(count);
    out << "<tr><td>" << HtmlEscape(v.value("name", "")) << "</td><td>" << Num(n ? sum / n : 0.0, "%.4f")
        << "</td><td>" << above << " / " << n
        << (not_run > 0 ? " (" + std::to_string(not_run) + " points not run)" : std::string()) << "</td><td>"
        << HtmlEscape(f) << "</td></tr>\n";
  }
  out << "</table>\n<p>Per-point values (rate, Wilson interval, contact speed quantiles, |W|, most-failing "
         "criterion) are in <a href=\"sweep_cells.csv\">sweep_cells.csv</a>; the 50 % boundary as segments in "
         "<a href=\"sweep.json\">sweep.json</a>. In an adaptive sweep, points not evaluated lie in settled cells "
         "(every corner at rate 0, or every corner at 1, and, with the sensitivity seed, no linearised success "
         "boundary inside): their values are bilinear blends of those corners (evaluated = 0 in the "
         "CSV).</p>\n";
}

// perch tune's results (tune.json): per controller the tuned values, the training and held-out
// rates with intervals, the paired test and the train-vs-validation gap.
void TuneTables(const nlohmann::json& t, std::ostringstream& out) {
  out << "<h2>Tuning</h2>\n<p>Algorithm <b>" << HtmlEscape(t.value("algorithm", "")) << "</b>, "
      << t.value("max_evaluations", 0LL) << " evaluations per controller on " << t.value("training_samples", 0LL)
      << " training samples (seed " << t.value("seed", 0ULL) << "); held out: " << t.value("validation_samples", 0LL)
      << " samples (seed " << t.value("validation_seed", 0ULL) << ")"
      << (t.value("complete", true) ? "" : " &mdash; <b>incomplete (interrupted): the best point so far</b>")
      << ". The study with the tuned values: <a href=\"tuned.yaml\">tuned.yaml</a>; every evaluation: <a "
         "href=\"tune.json\">tune.json</a>.</p>\n";
  out << "<table><tr><th>controller</th><th>option</th><th>untuned</th><th>tuned</th><th>bounds</th></tr>\n";
  for (const auto& c : t["controllers"]) {
    for (const auto& p : c["parameters"]) {
      out << "<tr><td>" << HtmlEscape(c.value("controller", "")) << "</td><td>" << HtmlEscape(p.value("key", ""))
          << "</td><td>" << Num(p["initial"]) << "</td><td>" << Num(p["tuned"]) << "</td><td>[" << Num(p["min"])
          << ", " << Num(p["max"]) << "] " << HtmlEscape(p.value("scale", "")) << "</td></tr>\n";
    }
  }
  out << "</table>\n<table><tr><th>controller</th><th>training untuned</th><th>training tuned</th><th>held-out "
         "untuned (95 % Wilson)</th><th>held-out tuned (95 % Wilson)</th><th>McNemar one-sided p</th><th>train "
         "&minus; held-out</th></tr>\n";
  for (const auto& c : t["controllers"]) {
    const nlohmann::json& train = c["training"];
    out << "<tr><td>" << HtmlEscape(c.value("controller", "")) << "</td><td>" << Num(train["untuned"]["rate"], "%.4f")
        << "</td><td>" << Num(train["tuned"]["rate"], "%.4f") << "</td>";
    if (c.contains("validation")) {
      const nlohmann::json& v = c["validation"];
      out << "<td>" << Num(v["untuned"]["rate"], "%.4f") << " " << Interval(v["untuned"]["wilson95"]) << "</td><td>"
          << Num(v["tuned"]["rate"], "%.4f") << " " << Interval(v["tuned"]["wilson95"]) << "</td><td>"
          << Num(v["mcnemar"]["p_tuned_better"], "%.3g")
          << (v.value("significantly_better", false) ? " (significantly better)" : "") << "</td><td>"
          << Num(v["train_minus_validation"], "%+.4f") << "</td>";
    } else {
      out << "<td colspan=\"4\">not validated (interrupted)</td>";
    }
    out << "</tr>\n";
  }
  out << "</table>\n";
}

}  // namespace

const char* ReportStyle() { return kStyle; }

std::string HtmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

namespace {

Status HtmlReportOrThrow(const std::string& dir, const HtmlReportStatus& status, const char** reading,
                         std::string* html) {
  nlohmann::json summary, sweep, tune, info, figures, traces;
  const bool has_mc = ReadJson(dir + "/summary.json", &summary);
  const bool has_sweep = ReadJson(dir + "/sweep.json", &sweep);
  const bool has_tune = !has_mc && !has_sweep && ReadJson(dir + "/tune.json", &tune);
  if (!has_mc && !has_sweep && !has_tune) {
    return Status::BadInput(dir + ": neither summary.json, sweep.json nor tune.json can be read");
  }
  // Checked before anything is rendered or figures.py reads them (reports/pages/report_inputs.h).
  if (has_mc) {
    if (Status s = CheckSummaryJson(summary, dir + "/summary.json"); !s.ok()) return s;
  }
  if (has_sweep) {
    if (Status s = CheckSweepJson(sweep, dir + "/sweep.json"); !s.ok()) return s;
  }
  ReadJson(dir + "/run_info.json", &info);
  const bool has_figures = status.figures_available && ReadJson(dir + "/figures/figures.json", &figures);
  std::string config;
  const bool has_config = ReadWholeFile(dir + "/study.resolved.yaml", kStudyFileLimitBytes, &config);
  *reading = has_tune ? "tune.json" : has_sweep ? "sweep.json" : "summary.json";
  const std::string study =
      has_tune ? tune.value("study", "") : has_sweep ? sweep.value("study", "") : summary.value("study", "");

  std::ostringstream out;
  out << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>perch report: "
      << HtmlEscape(study) << "</title>\n<style>" << kStyle << "</style></head>\n<body>\n<h1>perch report: "
      << HtmlEscape(study) << "</h1>\n<p>" << (has_tune ? "Tuning" : has_sweep ? "Sweep" : "Monte Carlo batch")
      << " results of the study below. Every number comes from the files beside this page.</p>\n";
  if (has_mc) {
    *reading = "summary.json";
    Headline(dir, summary, has_figures ? figures : nlohmann::json::array(), out);
    McTables(summary, out);
    ConditionsTables(summary, out);
  }
  *reading = "sweep.json";
  if (has_sweep) SweepTables(sweep, out);
  *reading = "tune.json";
  if (has_tune) TuneTables(tune, out);
  *reading = "run_info.json";
  if (info.is_object()) {
    out << "<p>Run: " << Num(info["wall_seconds"], "%.2f") << " s wall time on " << info.value("threads", 0)
        << " threads.</p>\n";
  }
  out << "<h2>Figures</h2>\n";
  if (!has_figures) {
    out << "<p class=\"note\">" << HtmlEscape(status.figures_note.empty() ? "figures are unavailable"
                                                                           : status.figures_note)
        << ". The tables above are complete without them.</p>\n";
  } else {
    std::string section;
    *reading = "figures/figures.json";
    for (const auto& f : figures) {
      const std::string s = f.value("section", "");
      if (s == kHeadlineSection && has_mc) continue;  // at the top of the page
      if (s != section) {
        out << "<h3>" << HtmlEscape(s) << "</h3>\n";
        section = s;
      }
      FigureTag(dir, f, "", out);
    }
  }
  if (!status.traces_note.empty()) out << "<p class=\"note\">" << HtmlEscape(status.traces_note) << "</p>\n";
  out << "<h2>Resolved configuration</h2>\n<p>Every value used, defaults included (<a "
         "href=\"study.resolved.yaml\">study.resolved.yaml</a>):</p>\n<pre>"
      << HtmlEscape(has_config ? config : "(study.resolved.yaml is missing)") << "</pre>\n</body></html>\n";
  *html = out.str();
  return Status::Ok();
}

}  // namespace

// A value of the wrong type in one of the files (a hand-edited summary.json) is bad input naming the
// file and the value's JSON pointer (JSON_DIAGNOSTICS is on for every target, CMakeLists.txt), never
// an exception that ends as "internal error".
Status HtmlReport(const std::string& dir, const HtmlReportStatus& status, std::string* html) {
  const char* reading = "summary.json";
  try {
    return HtmlReportOrThrow(dir, status, &reading, html);
  } catch (const nlohmann::json::exception& e) {
    std::string what = e.what();
    if (what.starts_with("[json.exception.")) what = what.substr(what.find(']') + 1);
    if (what.starts_with(" (")) what = "field " + what.substr(2, what.find(')') - 2) + ":" + what.substr(what.find(')') + 1);
    return Status::BadInput(dir + "/" + reading + ": " + what +
                            ". Expected the file as perch wrote it; rerun the command to regenerate it");
  }
}

Status CheckHtmlReportInputs(const std::string& dir) {
  std::string html;
  return HtmlReport(dir, HtmlReportStatus{}, &html);
}

}  // namespace perch
