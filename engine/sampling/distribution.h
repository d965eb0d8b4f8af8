// Distribution: the value type for one uncertain scalar of a study (Fixed, Uniform, Normal,
// TruncatedNormal) and its inverse CDF, which is how every sampler turns unit draws into values.
#pragma once

#include <string>
#include <string_view>

#include "engine/core/enum_names.h"
#include "engine/core/status.h"

namespace perch {

enum class DistributionKind {
  kFixed,            // value
  kUniform,          // min, max
  kNormal,           // mean, stddev
  kTruncatedNormal,  // mean, stddev, min, max: Normal(mean, stddev) conditioned on [min, max]
};

// snake_case like every perch enum. FromString is an exact (case-sensitive) match: a mistyped kind
// in a config is an error, never a silent default.
inline constexpr EnumName<DistributionKind> kDistributionKindNames[] = {
    {DistributionKind::kFixed, "fixed"},
    {DistributionKind::kUniform, "uniform"},
    {DistributionKind::kNormal, "normal"},
    {DistributionKind::kTruncatedNormal, "truncated_normal"}};
constexpr std::span<const EnumName<DistributionKind>> NamesOf(DistributionKind) { return kDistributionKindNames; }

// How a study's numbers of one dispersion are read: as the delta itself, added to the nominal value
// (additive, the default), or as fractions of the nominal value (relative: `stddev: 0.05` is 5 % of
// it). The loader turns a relative dispersion into the additive one it resolves to, once.
enum class DispersionScale { kAdditive, kRelative };
inline constexpr EnumName<DispersionScale> kDispersionScaleNames[] = {{DispersionScale::kAdditive, "additive"},
                                                                       {DispersionScale::kRelative, "relative"}};
constexpr std::span<const EnumName<DispersionScale>> NamesOf(DispersionScale) { return kDispersionScaleNames; }

// A plain struct so a config loader can fill it field by field; the named factories are the
// normal way to build one. Only the fields of `kind` are meaningful, the others are ignored.
// Nothing is validated on construction: call IsValid() once at load time (Ceres style); the other
// members assume it returned true.
//
// Values carry the unit of the parameter they describe; the distribution itself is unit-free.
struct Distribution {
  static Distribution Fixed(double value);
  static Distribution Uniform(double min, double max);
  static Distribution Normal(double mean, double stddev);
  static Distribution TruncatedNormal(double mean, double stddev, double min, double max);

  // Inverse CDF: maps u in (0, 1) to a value. Samplers draw unit values (pseudo-random, Sobol,
  // Latin hypercube) and map them through this, because the inverse transform is monotone and
  // so preserves the stratification of quasi-Monte Carlo and Latin hypercube points.
  // Throws std::domain_error unless 0 < u < 1, except for Fixed, which draws no random number:
  // Quantile(u) == value for every u. Results always lie in [min, max] for Uniform and
  // TruncatedNormal, including u within 1e-16 of 0 or 1.
  double Quantile(double u) const;

  // Closed forms. TruncatedNormal uses the standard moment formulas with the pdf difference
  // written through expm1 (no cancellation), and a 20-point Gauss-Legendre rule on intervals
  // narrower than 0.05 stddev, where those formulas cancel catastrophically. Measured against
  // long-double quadrature: Mean to 1e-14 relative, StdDev to 3e-12 relative (the worst cases
  // are tail intervals near the kMinTruncatedMass limit, where 1 + ... - lambda^2 cancels).
  double Mean() const;
  double StdDev() const;  // 0 for Fixed.

  // Checks: parameters finite, stddev > 0, min < max, max - min finite, and for TruncatedNormal
  // a probability mass of at least kMinTruncatedMass inside [min, max] (less than that means the
  // bounds are a typo, e.g. a unit error, and no sample would be representative). On failure
  // kBadInput with e.g. "stddev = -1. Violated constraint: stddev > 0"; the message names fields
  // relative to the distribution so the caller can prefix the parameter's path ("wind.speed_mps.").
  Status IsValid() const;

  // P(X <= x) (inclusive) or P(X < x), and P(X >= x) or P(X > x): the two differ for Fixed only.
  // Each comes from its own tail (complements for the upper one), so a small probability keeps
  // its digits; exactly 0 or 1 outside the support of Uniform, TruncatedNormal and Fixed.
  double ProbabilityBelow(double x, bool inclusive) const;
  double ProbabilityAbove(double x, bool inclusive) const;
  // The smallest and largest value a draw can take (-inf and inf for Normal).
  double SupportMin() const;
  double SupportMax() const;

  bool IsFixed() const { return kind == DistributionKind::kFixed; }

  // The same distribution of `factor` times the variable (factor > 0): every parameter times factor.
  Distribution Scaled(double factor) const;

  // E.g. "Uniform{min: -0.3, max: 0.3}". Numbers use the shortest representation that parses
  // back to the same double (std::to_chars), so the resolved config written with results
  // reproduces the run exactly.
  std::string ToString() const;

  DistributionKind kind = DistributionKind::kFixed;
  double value = 0.0;   // Fixed.
  double mean = 0.0;    // Normal, TruncatedNormal.
  double stddev = 0.0;  // Normal, TruncatedNormal (of the untruncated normal).
  double min = 0.0;     // Uniform, TruncatedNormal.
  double max = 0.0;     // Uniform, TruncatedNormal.
};

// The parameters of each kind, in the order a config reader reads and the resolved study writes
// them ("min", "max" for kUniform), and the member each names (null for a name `kind` lacks).
std::span<const std::string_view> ParameterNames(DistributionKind kind);
double* ParameterOf(Distribution* d, std::string_view name);

// Smallest probability mass of the parent normal that TruncatedNormal bounds may enclose.
inline constexpr double kMinTruncatedMass = 1e-12;

}  // namespace perch
