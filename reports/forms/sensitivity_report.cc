#include "reports/forms/sensitivity_report.h"

#include <cstdarg>
#include <cstdio>

namespace perch {
namespace {

// printf onto the end of *out.
[[gnu::format(printf, 2, 3)]] void Appendf(std::string* out, const char* format, ...) {
  char line[1024];
  va_list args;
  va_start(args, format);
  std::vsnprintf(line, sizeof(line), format, args);
  va_end(args);
  *out += line;
}

void AppendJacobian(const SensitivityAnalysis& a, std::string* out) {
  const ContactSensitivity& sens = a.sensitivity;
  const ContactValues& y = a.nominal;
  using Q = ContactQuantity;
  auto at = [&y](Q q) { return y[static_cast<std::size_t>(q)]; };
  Appendf(out, "%s: nominal contact t = %.4f s, U = %.4f m/s, W = %.4f m/s, theta = %.4f rad, q = %.4f rad/s, "
          "z = %.4f m\n", sens.controller.c_str(), at(Q::kTime), at(Q::kU), at(Q::kW), at(Q::kPitch), at(Q::kQ),
          at(Q::kZ));
  Appendf(out, "  %-10s", "d(row)/d");
  for (PerturbationTarget p : sens.parameters) Appendf(out, " %14s", ToString(p).c_str());
  *out += "\n";
  for (std::size_t i = 0; i < kContactQuantityCount; ++i) {
    Appendf(out, "  %-10s", ToString(ContactQuantity(i)).c_str());
    for (std::size_t j = 0; j < sens.parameters.size(); ++j) Appendf(out, " %14.6g", sens.columns[j][i]);
    *out += "\n";
  }
  if (sens.rotor_saturation) {
    Appendf(out, "  NOTE: rotor commands sit at a limit during %.1f %% of the nominal run; the right-hand side has "
            "kinks there and the sensitivities are those of the saturated branch\n",
            100.0 * sens.saturated_fraction);
  } else {
    *out += "  rotor commands stay inside their limits: the right-hand side is smooth along the nominal run\n";
  }
}

void AppendEnvelope(const SensitivityAnalysis& a, std::string* out) {
  Appendf(out, "  linearised envelope (normal approximation) beside Monte Carlo (%llu samples, contacts only):\n",
          static_cast<unsigned long long>(a.mc_samples));
  Appendf(out, "  %-10s %10s %10s %10s %10s | %10s %10s %10s %10s\n", "", "lin mean", "lin std", "lin q05", "lin q95",
          "MC mean", "MC std", "MC q05", "MC q95");
  for (std::size_t i = 0; i < kContactQuantityCount; ++i) {
    const QuantityEnvelope& e = a.envelope[i];
    Appendf(out, "  %-10s %10.4f %10.4f %10.4f %10.4f | %10.4f %10.4f %10.4f %10.4f\n",
            ToString(ContactQuantity(i)).c_str(), e.linear_mean, e.linear_std, e.linear_q05, e.linear_q95, e.mc_mean,
            e.mc_std, e.mc_q05, e.mc_q95);
  }
}

void AppendWorstCases(const SensitivityAnalysis& a, std::string* out) {
  *out += "  worst-case direction of error per criterion (unit vector in std units of the perturbed "
          "parameters; margin after a 1-std step that way, linearised):\n";
  for (const WorstCaseDirection& w : a.worst_cases) {
    Appendf(out, "    %-18s margin %+9.4f  after 1 std %+9.4f  direction", ToString(w.criterion).c_str(), w.margin,
            w.margin_after_1_std);
    for (const auto& [target, component] : w.direction) Appendf(out, " %s %+.3f", ToString(target).c_str(), component);
    *out += "\n";
  }
}

nlohmann::json ControllerJson(const SensitivityAnalysis& a) {
  const ContactSensitivity& sens = a.sensitivity;
  nlohmann::json entry = {{"name", sens.controller},
                          {"rotor_saturation", sens.rotor_saturation},
                          {"saturated_fraction", sens.saturated_fraction}};
  for (std::size_t j = 0; j < sens.parameters.size(); ++j) {
    entry["jacobian"][ToString(sens.parameters[j])] = ContactValuesJson(sens.columns[j]);
  }
  for (std::size_t i = 0; a.has_monte_carlo && i < kContactQuantityCount; ++i) {
    const QuantityEnvelope& e = a.envelope[i];
    entry["envelope"][ToString(ContactQuantity(i))] = {
        {"linear_mean", e.linear_mean}, {"linear_std", e.linear_std}, {"mc_mean", e.mc_mean}, {"mc_std", e.mc_std},
        {"mc_q05", e.mc_q05},           {"mc_q95", e.mc_q95},         {"mc_contacts", e.mc_contacts}};
  }
  for (const WorstCaseDirection& w : a.worst_cases) {
    nlohmann::json direction = nlohmann::json::object();
    for (const auto& [target, component] : w.direction) direction[ToString(target)] = component;
    entry["worst_case"][ToString(w.criterion)] = {
        {"margin", w.margin}, {"margin_after_1_std", w.margin_after_1_std}, {"direction", direction}};
  }
  return entry;
}

}  // namespace

nlohmann::json ContactValuesJson(const ContactValues& values) {
  nlohmann::json json = nlohmann::json::object();
  for (std::size_t i = 0; i < kContactQuantityCount; ++i) json[ToString(ContactQuantity(i))] = values[i];
  return json;
}

std::string SensitivityText(const SensitivityAnalysis& analysis) {
  std::string text;
  AppendJacobian(analysis, &text);
  if (analysis.has_monte_carlo) AppendEnvelope(analysis, &text);
  AppendWorstCases(analysis, &text);
  return text;
}

nlohmann::json SensitivityJson(const std::string& study_name, const std::vector<SensitivityAnalysis>& analyses) {
  nlohmann::json doc = {{"study", study_name}, {"controllers", nlohmann::json::array()}};
  for (const SensitivityAnalysis& a : analyses) doc["controllers"].push_back(ControllerJson(a));
  return doc;
}

}  // namespace perch
