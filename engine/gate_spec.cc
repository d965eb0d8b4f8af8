#include "engine/gate_spec.h"

#include <algorithm>

#include <yaml-cpp/yaml.h>

namespace perch {

const std::vector<std::string>& GateEnvelopeQuantities() {
  static const std::vector<std::string> names = {"u_mps", "w_mps", "pitch_rad", "q_radps", "z_m", "time_s"};
  return names;
}

bool ParseQuantileKey(const std::string& key, double* probability) {
  if (key.size() != 3 || key[0] != 'q' || key[1] < '0' || key[1] > '9' || key[2] < '0' || key[2] > '9') return false;
  const int percent = (key[1] - '0') * 10 + (key[2] - '0');
  if (percent < 1) return false;
  *probability = percent / 100.0;
  return true;
}

void ReadGate(ConfigMap map, const std::vector<std::string>& controller_names, GateSpec* gate) {
  map.Read("significance", &gate->significance);
  map.Require("significance", gate->significance > 0.0 && gate->significance <= 0.5, gate->significance,
              "0 < significance <= 0.5");
  map.Read("max_success_rate_drop", &gate->max_success_rate_drop);
  map.Require("max_success_rate_drop", gate->max_success_rate_drop >= 0.0 && gate->max_success_rate_drop < 1.0,
              gate->max_success_rate_drop, "0 <= max_success_rate_drop < 1");
  map.Read("max_solver_failure_increase", &gate->max_solver_failure_increase);
  map.Require("max_solver_failure_increase", gate->max_solver_failure_increase >= 0,
              static_cast<double>(gate->max_solver_failure_increase), "max_solver_failure_increase >= 0");

  // envelope_tolerances: {u_mps: {q05: 0.03, q95: 0.03}, ...}: quantities in the order of
  // GateEnvelopeQuantities(), quantiles in file order.
  ConfigMap envelope = map.Child("envelope_tolerances");
  for (const std::string& quantity : GateEnvelopeQuantities()) {
    if (!envelope.Has(quantity)) continue;
    const YAML::Node node = envelope.Raw(quantity);
    if (!node.IsMap() || node.size() == 0) {
      envelope.Fail(quantity, envelope.KeyPath(quantity) +
                                  " is not a map of quantiles to tolerances. Expected e.g. {q05: 0.03, q95: 0.03}");
    }
    YAML::Node resolved(YAML::NodeType::Map);
    ConfigMap quantiles(node, envelope.KeyPath(quantity), std::make_shared<const std::string>(envelope.file()),
                        resolved);
    for (const auto& entry : node) {
      const std::string key = entry.first.Scalar();
      EnvelopeTolerance t;
      t.quantity = quantity;
      t.quantile = key;
      if (!ParseQuantileKey(key, &t.probability)) {
        quantiles.Fail(key, "unknown key " + quantiles.KeyPath(key) +
                                ". Expected a quantile q01 .. q99 (two digits: q05 is the 5 % quantile)");
      }
      quantiles.Read(key, &t.tolerance);
      quantiles.Require(key, t.tolerance >= 0.0, t.tolerance, key + " >= 0");
      gate->envelope.push_back(t);
    }
    envelope.RecordResolved(quantity, resolved);
  }
  envelope.RejectUnknownKeys();

  map.Read("reference", &gate->reference);
  map.Read("candidate", &gate->candidate);
  if (gate->reference.empty() != gate->candidate.empty()) {
    const std::string given = gate->reference.empty() ? "candidate" : "reference";
    const std::string missing = gate->reference.empty() ? "reference" : "candidate";
    map.Fail(given, map.KeyPath(given) + " is given without " + map.KeyPath(missing) +
                        ". Expected both (A/B gating) or neither");
  }
  for (const char* key : {"reference", "candidate"}) {
    const std::string& name = std::string(key) == "reference" ? gate->reference : gate->candidate;
    if (name.empty()) continue;
    if (std::find(controller_names.begin(), controller_names.end(), name) == controller_names.end()) {
      std::string known;
      for (const std::string& n : controller_names) known += (known.empty() ? "" : ", ") + n;
      map.Fail(key, map.KeyPath(key) + " = " + name + ". Violated constraint: one of the study's controllers (" +
                        known + ")");
    }
  }
  if (gate->has_ab() && gate->reference == gate->candidate) {
    map.Fail("candidate", map.KeyPath("candidate") + " = " + gate->candidate +
                              ". Violated constraint: candidate != reference");
  }
  map.RejectUnknownKeys();
}

}  // namespace perch
