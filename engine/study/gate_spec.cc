#include "engine/study/gate_spec.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "engine/contact_quantities.h"
#include "engine/core/format.h"

namespace perch {

const std::vector<std::string>& GateEnvelopeQuantities() {
  static const std::vector<std::string> names = EnumNames<ContactQuantity>();
  return names;
}

bool ParseQuantileKey(const std::string& key, double* probability) {
  if (key.size() != 3 || key[0] != 'q' || key[1] < '0' || key[1] > '9' || key[2] < '0' || key[2] > '9') return false;
  const int percent = (key[1] - '0') * 10 + (key[2] - '0');
  if (percent < 1) return false;
  *probability = percent / 100.0;
  return true;
}

double EnvelopeWorsening(const EnvelopeBounds& bounds, const std::string& quantity, double before, double now) {
  ContactQuantity q;
  if (!FromString(quantity, &q)) throw std::logic_error("EnvelopeWorsening: unknown quantity " + quantity);
  const auto away_from = [&](double centre) { return std::fabs(now - centre) - std::fabs(before - centre); };
  switch (q) {
    case ContactQuantity::kU: {
      const auto margin = [&](double u) {
        return std::min(u - bounds.min_normal_speed_mps, bounds.max_normal_speed_mps - u);
      };
      return margin(before) - margin(now);
    }
    case ContactQuantity::kW:
    case ContactQuantity::kQ:
      return away_from(0.0);
    case ContactQuantity::kPitch:
      return away_from(std::numbers::pi / 2.0);
    case ContactQuantity::kZ:
      return away_from(bounds.target_z_m);
    case ContactQuantity::kTime:
      return now - before;
  }
  throw std::logic_error("EnvelopeWorsening: unhandled quantity " + quantity);
}

std::string EnvelopeWorseDirection(const EnvelopeBounds& bounds, const std::string& quantity) {
  ContactQuantity q;
  if (!FromString(quantity, &q)) throw std::logic_error("EnvelopeWorseDirection: unknown quantity " + quantity);
  switch (q) {
    case ContactQuantity::kU:
      return "toward the nearer of U_min " + FormatDouble(bounds.min_normal_speed_mps) + ", U_max " +
             FormatDouble(bounds.max_normal_speed_mps);
    case ContactQuantity::kW:
      return "|W| larger";
    case ContactQuantity::kQ:
      return "|q| larger";
    case ContactQuantity::kPitch:
      return "|pitch - pi/2| larger";
    case ContactQuantity::kZ:
      return "|z - " + FormatDouble(bounds.target_z_m) + "| larger";
    case ContactQuantity::kTime:
      return "later";
  }
  throw std::logic_error("EnvelopeWorseDirection: unhandled quantity " + quantity);
}

}  // namespace perch
