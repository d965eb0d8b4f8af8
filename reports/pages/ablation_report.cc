#include "reports/pages/ablation_report.h"

#include <cstdio>
#include <sstream>

#include "engine/core/format.h"
#include "reports/pages/html_report.h"

namespace perch {
namespace {

std::string Fixed(double value, const char* format = "%.4f") {
  char b[64];
  std::snprintf(b, sizeof b, format, value);
  return b;
}

void FactorTable(const nlohmann::json& a, std::ostringstream& out) {
  out << "<h2>Modelling choices</h2>\n<table><tr><th>choice (controller key)</th><th>values</th><th>as configured"
         "</th></tr>\n";
  for (const auto& f : a.at("factors")) {
    std::string levels;
    for (const auto& l : f.at("levels")) levels += (levels.empty() ? "" : ", ") + l.get<std::string>();
    out << "<tr><td>" << HtmlEscape(f.at("key").get<std::string>()) << "</td><td>" << HtmlEscape(levels)
        << "</td><td>" << HtmlEscape(f.at("configured").get<std::string>()) << "</td></tr>\n";
  }
  out << "</table>\n";
}

void VariantTable(const nlohmann::json& a, std::ostringstream& out) {
  out << "<h2>Variants</h2>\n<p>Every variant ran on the same " << a.at("samples").get<long long>()
      << " samples (common random numbers); the first row is the variant as the study configures it. p: McNemar's "
         "exact two-sided test on the paired outcomes against that row.</p>\n"
         "<table><tr><th>variant</th><th>changed</th><th>successes / valid</th><th>rate</th><th>Wilson 95 %</th>"
         "<th>change</th><th>McNemar p</th><th>criterion changing most (configured &rarr; variant)</th></tr>\n";
  for (const auto& v : a.at("variants")) {
    std::string changed;
    for (const auto& c : v.at("changed")) changed += (changed.empty() ? "" : ", ") + c.get<std::string>();
    std::string p = "&ndash;", criterion = "&ndash;";
    if (v.contains("mcnemar")) {
      const auto& m = v.at("mcnemar");
      p = HtmlEscape(PValueText(m.at("p_two_sided").get<double>(), m.at("log10_p_two_sided").get<double>(), "%.3g"));
      const auto& c = v.at("most_changed");
      criterion = HtmlEscape(c.at("criterion").get<std::string>());
      if (c.at("criterion").get<std::string>() != "none") {
        criterion += " " + std::to_string(c.at("configured_failures").get<long long>()) + " &rarr; " +
                     std::to_string(c.at("failures").get<long long>());
      }
    }
    out << "<tr><td>" << HtmlEscape(v.at("name").get<std::string>()) << "</td><td>"
        << (changed.empty() ? std::string("(configured)") : HtmlEscape(changed)) << "</td><td>"
        << v.at("successes").get<long long>() << " / " << v.at("valid_samples").get<long long>() << "</td><td>"
        << Fixed(v.at("success_rate").get<double>()) << "</td><td>[" << Fixed(v.at("wilson_95").at(0).get<double>())
        << ", " << Fixed(v.at("wilson_95").at(1).get<double>()) << "]</td><td>"
        << Fixed(v.at("rate_change").get<double>(), "%+.4f") << "</td><td>" << p << "</td><td>" << criterion
        << "</td></tr>\n";
  }
  out << "</table>\n";
}

void MainEffectTable(const nlohmann::json& a, std::ostringstream& out) {
  if (!a.contains("main_effects")) return;
  out << "<h2>Main effects</h2>\n<p>Per choice: the mean success rate over the variants at the value minus the "
         "mean over those at the configured value (each mean over every combination of the other choices).</p>\n"
         "<table><tr><th>choice</th><th>from</th><th>to</th><th>mean rate change</th></tr>\n";
  for (const auto& e : a.at("main_effects")) {
    out << "<tr><td>" << HtmlEscape(e.at("factor").get<std::string>()) << "</td><td>"
        << HtmlEscape(e.at("from").get<std::string>()) << "</td><td>" << HtmlEscape(e.at("to").get<std::string>())
        << "</td><td>" << Fixed(e.at("mean_rate_change").get<double>(), "%+.4f") << "</td></tr>\n";
  }
  out << "</table>\n";
}

}  // namespace

Status AblationHtml(const nlohmann::json& a, const std::string& resolved_yaml, std::string* html) {
  try {
    std::ostringstream out;
    const std::string title = a.at("study").get<std::string>() + ": ablation of " + a.at("controller").get<std::string>();
    out << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>perch report: "
        << HtmlEscape(title) << "</title>\n<style>" << ReportStyle() << "</style></head>\n<body>\n<h1>perch report: "
        << HtmlEscape(title) << "</h1>\n<p>Which modelling choice drives the verdict (" << HtmlEscape(a.at("mode").get<std::string>())
        << "). Every number comes from <a href=\"ablation.json\">ablation.json</a> beside this page.</p>\n";
    if (!a.at("complete").get<bool>()) {
      out << "<p class=\"note\">Incomplete: interrupted after " << a.at("samples").get<long long>() << " of "
          << a.at("planned_samples").get<long long>() << " samples.</p>\n";
    }
    FactorTable(a, out);
    VariantTable(a, out);
    MainEffectTable(a, out);
    out << "<h2>Resolved configuration</h2>\n<p>The study the ablation ran, its variants as controllers "
           "(<a href=\"study.resolved.yaml\">study.resolved.yaml</a>, runnable by perch mc):</p>\n<pre>"
        << HtmlEscape(resolved_yaml) << "</pre>\n</body></html>\n";
    *html = out.str();
    return Status::Ok();
  } catch (const nlohmann::json::exception& e) {
    return Status::BadInput(std::string("ablation.json: ") + e.what() + ". Expected the file as perch ablate writes it");
  }
}

}  // namespace perch
