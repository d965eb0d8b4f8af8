#include "engine/contact_quantities.h"

namespace perch {
namespace {

// Code indexes ContactValues by the enum and names rows by the table: they must agree.
constexpr bool TableIsInEnumOrder() {
  for (std::size_t i = 0; i < kContactQuantityCount; ++i) {
    if (static_cast<std::size_t>(kContactQuantityNames[i].value) != i) return false;
  }
  return true;
}
static_assert(TableIsInEnumOrder(), "kContactQuantityNames must list ContactQuantity in enum order");

}  // namespace

ContactValues ContactQuantities(const Outcome& outcome) {
  const State& s = outcome.state;
  return {s[kU], s[kW], s[kPitch], s[kQ], s[kZ], outcome.time_s};
}

}  // namespace perch
