// The contact quantities: the contact state's U, W, pitch, q and z and the contact time, in the one
// order and with the one name ("u_mps", ...) that the Monte Carlo envelope, summary.json, the gate's
// records and envelope checks and the rows of the contact Jacobian all use.
#pragma once

#include <array>
#include <cstddef>
#include <iterator>
#include <span>

#include "engine/core/enum_names.h"
#include "engine/outcome.h"

namespace perch {

enum class ContactQuantity : std::size_t { kU = 0, kW, kPitch, kQ, kZ, kTime };
inline constexpr EnumName<ContactQuantity> kContactQuantityNames[] = {
    {ContactQuantity::kU, "u_mps"},   {ContactQuantity::kW, "w_mps"}, {ContactQuantity::kPitch, "pitch_rad"},
    {ContactQuantity::kQ, "q_radps"}, {ContactQuantity::kZ, "z_m"},   {ContactQuantity::kTime, "time_s"}};
constexpr std::span<const EnumName<ContactQuantity>> NamesOf(ContactQuantity) { return kContactQuantityNames; }

inline constexpr std::size_t kContactQuantityCount = std::size(kContactQuantityNames);

// One value per contact quantity, indexed by static_cast<std::size_t>(ContactQuantity).
using ContactValues = std::array<double, kContactQuantityCount>;

// The contact quantities of a finished run (its final state and time).
ContactValues ContactQuantities(const Outcome& outcome);

}  // namespace perch
