#include "engine/study/field_binding.h"

namespace perch {

bool InRange(const FieldSpec& spec, double value) {
  const FieldBound& lo = spec.lower;
  const FieldBound& hi = spec.upper;
  const bool lower_ok = !lo.present || (lo.inclusive ? value >= lo.value : value > lo.value);
  const bool upper_ok = !hi.present || (hi.inclusive ? value <= hi.value : value < hi.value);
  return lower_ok && upper_ok;
}

}  // namespace perch
