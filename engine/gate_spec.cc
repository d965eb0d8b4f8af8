#include "engine/gate_spec.h"

#include "engine/contact_quantities.h"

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

}  // namespace perch
