#include "engine/sampling/distribution.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include <boost/math/distributions/normal.hpp>
#include <boost/math/quadrature/gauss.hpp>

#include "engine/core/format.h"
#include "engine/core/statistics.h"

namespace perch {
namespace {

// Boost.Math promotes double arithmetic to long double by default. long double is 80-bit on
// x86-64 and 128-bit software arithmetic on aarch64, so the default would make sampled values
// depend on the machine; computing in double keeps them bit-identical wherever IEEE double is.
using DoublePolicy =
    boost::math::policies::policy<boost::math::policies::promote_double<false>>;
using StandardNormal = boost::math::normal_distribution<double, DoublePolicy>;

double Phi(double x) { return boost::math::cdf(StandardNormal(), x); }
// Upper tail 1 - Phi(x), computed directly (erfc) so it keeps full relative precision for x > 0.
double PhiComplement(double x) { return boost::math::cdf(boost::math::complement(StandardNormal(), x)); }
double PhiInverse(double p) { return StandardNormalQuantile(p); }
double PhiDensity(double x) { return boost::math::pdf(StandardNormal(), x); }
double PhiErf(double x) { return boost::math::erf(x, DoublePolicy()); }

// x * phi(x), with the limit 0 where x is infinite (standardised bounds can overflow when stddev
// is tiny against the bounds) instead of inf * 0 = nan.
double XTimesDensity(double x) { return std::isfinite(x) ? x * PhiDensity(x) : 0.0; }

Status CheckFinite(const char* name, double value) {
  if (std::isfinite(value)) return Status::Ok();
  return Status::BadInput(std::string(name) + " = " + FormatDouble(value) + ". Violated constraint: " + name +
                          " is finite");
}

// Standardised bounds of a truncated normal.
struct StandardBounds {
  double alpha;  // (min - mean) / stddev
  double beta;   // (max - mean) / stddev
};

StandardBounds Standardise(const Distribution& d) {
  return {(d.min - d.mean) / d.stddev, (d.max - d.mean) / d.stddev};
}

// Phi(beta) - Phi(alpha) without cancellation against 1: both bounds in the upper tail use the
// complements, both in the lower tail the CDF itself, and an interval around 0 adds two
// positive erf terms.
double NormalMass(StandardBounds b) {
  if (b.alpha >= 0.0) return PhiComplement(b.alpha) - PhiComplement(b.beta);
  if (b.beta <= 0.0) return Phi(b.beta) - Phi(b.alpha);
  return 0.5 * (PhiErf(b.beta / std::sqrt(2.0)) + PhiErf(-b.alpha / std::sqrt(2.0)));
}

// phi(alpha) - phi(beta) as (larger density) * expm1(...): the naive difference loses every
// digit when the bounds are close together.
double DensityDifference(StandardBounds b) {
  const double width = b.beta - b.alpha;
  const double sum = b.beta + b.alpha;
  if (sum >= 0.0) {  // |alpha| <= |beta|: phi(alpha) is the larger; the exponent is <= 0.
    return -PhiDensity(b.alpha) * std::expm1(-0.5 * width * sum);
  }
  return PhiDensity(b.beta) * std::expm1(0.5 * width * sum);
}

// Below this standardised width the closed-form variance 1 + (a phi(a) - b phi(b)) / Z - lambda^2
// subtracts numbers near 1 to get one near width^2 / 12; at 0.05 that still leaves ~12 digits.
constexpr double kNarrowTruncationWidth = 0.05;

// Mean and variance of the standard normal restricted to [alpha, beta].
struct StandardMoments {
  double mean;
  double variance;
};

StandardMoments TruncatedStandardMoments(StandardBounds b) {
  const double width = b.beta - b.alpha;
  if (width < kNarrowTruncationWidth) {
    // Narrow: integrate around the midpoint m, where the density is proportional to
    // exp(-m t - t^2 / 2) for t in [-w/2, w/2]. IsValid's mass limit keeps |m| below ~7, so
    // |m| w < 0.4 and a 20-point Gauss-Legendre rule (exact to degree 39) is at round-off.
    const double mid = b.alpha + 0.5 * width;
    const double half = 0.5 * width;
    using Rule = boost::math::quadrature::gauss<double, 20>;
    const auto weight = [mid](double t) { return std::exp(-mid * t - 0.5 * t * t); };
    const double z0 = Rule::integrate(weight, -half, half);
    const double t_mean = Rule::integrate([&](double t) { return t * weight(t); }, -half, half) / z0;
    const double t_var =
        Rule::integrate([&](double t) { return (t - t_mean) * (t - t_mean) * weight(t); }, -half,
                        half) / z0;
    return {mid + t_mean, t_var};
  }
  const double mass = NormalMass(b);
  const double lambda = DensityDifference(b) / mass;
  const double second = 1.0 + (XTimesDensity(b.alpha) - XTimesDensity(b.beta)) / mass;
  return {lambda, second - lambda * lambda};
}

}  // namespace


Distribution Distribution::Fixed(double value) {
  Distribution d;
  d.kind = DistributionKind::kFixed;
  d.value = value;
  return d;
}

Distribution Distribution::Uniform(double min, double max) {
  Distribution d;
  d.kind = DistributionKind::kUniform;
  d.min = min;
  d.max = max;
  return d;
}

Distribution Distribution::Normal(double mean, double stddev) {
  Distribution d;
  d.kind = DistributionKind::kNormal;
  d.mean = mean;
  d.stddev = stddev;
  return d;
}

Distribution Distribution::TruncatedNormal(double mean, double stddev, double min, double max) {
  Distribution d;
  d.kind = DistributionKind::kTruncatedNormal;
  d.mean = mean;
  d.stddev = stddev;
  d.min = min;
  d.max = max;
  return d;
}

double Distribution::Quantile(double u) const {
  if (kind == DistributionKind::kFixed) return value;
  if (!(u > 0.0 && u < 1.0)) {  // also rejects nan
    throw std::domain_error("Distribution::Quantile: u = " + FormatDouble(u) +
                            ". Violated constraint: 0 < u < 1");
  }
  switch (kind) {
    case DistributionKind::kFixed: return value;
    case DistributionKind::kUniform:
      // std::lerp is exact at the ends and monotone, so the result stays in [min, max] even
      // where min + u * (max - min) would round past max.
      return std::lerp(min, max, u);
    case DistributionKind::kNormal: return mean + stddev * PhiInverse(u);
    case DistributionKind::kTruncatedNormal: {
      // The answer x has Phi(x) = Phi(alpha) + u Z. Form both p = Phi(x) and q = 1 - Phi(x)
      // from the end of the interval that u is close to (so neither loses u's digits by
      // cancellation; 1 - u is exact for u >= 0.5), then invert whichever is below 1/2:
      // near 1, p itself would round to 1 and the upper tail would be lost.
      const StandardBounds b = Standardise(*this);
      const double mass = NormalMass(b);
      double p, q;
      if (u <= 0.5) {
        p = Phi(b.alpha) + u * mass;
        q = PhiComplement(b.alpha) - u * mass;
      } else {
        p = Phi(b.beta) - (1.0 - u) * mass;
        q = PhiComplement(b.beta) + (1.0 - u) * mass;
      }
      double x = p <= q ? PhiInverse(p) : -PhiInverse(q);
      x = std::clamp(x, b.alpha, b.beta);  // round-off can step an ulp outside
      return std::clamp(mean + stddev * x, min, max);
    }
  }
  throw std::logic_error("Distribution::Quantile: unknown DistributionKind");
}

double Distribution::ProbabilityBelow(double x, bool inclusive) const {
  switch (kind) {
    case DistributionKind::kFixed: return (inclusive ? value <= x : value < x) ? 1.0 : 0.0;
    case DistributionKind::kUniform: return std::clamp((x - min) / (max - min), 0.0, 1.0);
    case DistributionKind::kNormal: return Phi((x - mean) / stddev);
    case DistributionKind::kTruncatedNormal: {
      if (x <= min) return 0.0;
      if (x >= max) return 1.0;
      const StandardBounds b = Standardise(*this);
      return std::clamp(NormalMass({b.alpha, (x - mean) / stddev}) / NormalMass(b), 0.0, 1.0);
    }
  }
  throw std::logic_error("Distribution::ProbabilityBelow: unknown DistributionKind");
}

double Distribution::ProbabilityAbove(double x, bool inclusive) const {
  switch (kind) {
    case DistributionKind::kFixed: return (inclusive ? value >= x : value > x) ? 1.0 : 0.0;
    case DistributionKind::kUniform: return std::clamp((max - x) / (max - min), 0.0, 1.0);
    case DistributionKind::kNormal: return PhiComplement((x - mean) / stddev);
    case DistributionKind::kTruncatedNormal: {
      if (x <= min) return 1.0;
      if (x >= max) return 0.0;
      const StandardBounds b = Standardise(*this);
      return std::clamp(NormalMass({(x - mean) / stddev, b.beta}) / NormalMass(b), 0.0, 1.0);
    }
  }
  throw std::logic_error("Distribution::ProbabilityAbove: unknown DistributionKind");
}

double Distribution::SupportMin() const {
  switch (kind) {
    case DistributionKind::kFixed: return value;
    case DistributionKind::kNormal: return -std::numeric_limits<double>::infinity();
    default: return min;
  }
}

double Distribution::SupportMax() const {
  switch (kind) {
    case DistributionKind::kFixed: return value;
    case DistributionKind::kNormal: return std::numeric_limits<double>::infinity();
    default: return max;
  }
}

double Distribution::Mean() const {
  switch (kind) {
    case DistributionKind::kFixed: return value;
    case DistributionKind::kUniform: return std::midpoint(min, max);
    case DistributionKind::kNormal: return mean;
    case DistributionKind::kTruncatedNormal: {
      const StandardMoments m = TruncatedStandardMoments(Standardise(*this));
      return std::clamp(mean + stddev * m.mean, min, max);  // clamp: a guard, not a correction
    }
  }
  throw std::logic_error("Distribution::Mean: unknown DistributionKind");
}

double Distribution::StdDev() const {
  switch (kind) {
    case DistributionKind::kFixed: return 0.0;
    case DistributionKind::kUniform: return (max - min) / std::sqrt(12.0);
    case DistributionKind::kNormal: return stddev;
    case DistributionKind::kTruncatedNormal: {
      const StandardMoments m = TruncatedStandardMoments(Standardise(*this));
      // Guard to [0, (max - min) / 2] (Popoviciu's bound), not a correction.
      return std::clamp(stddev * std::sqrt(std::max(m.variance, 0.0)), 0.0, 0.5 * (max - min));
    }
  }
  throw std::logic_error("Distribution::StdDev: unknown DistributionKind");
}

Status Distribution::IsValid() const {
  const auto check_stddev = [&]() {
    if (Status status = CheckFinite("mean", mean); !status.ok()) return status;
    if (Status status = CheckFinite("stddev", stddev); !status.ok()) return status;
    if (stddev > 0.0) return Status::Ok();
    return Status::BadInput("stddev = " + FormatDouble(stddev) + ". Violated constraint: stddev > 0");
  };
  const auto check_bounds = [&]() {
    if (Status status = CheckFinite("min", min); !status.ok()) return status;
    if (Status status = CheckFinite("max", max); !status.ok()) return status;
    if (!(min < max)) {
      return Status::BadInput("min = " + FormatDouble(min) + ", max = " + FormatDouble(max) +
                              ". Violated constraint: min < max");
    }
    if (!std::isfinite(max - min)) {
      return Status::BadInput("max - min = " + FormatDouble(max - min) + ". Violated constraint: max - min is finite");
    }
    return Status::Ok();
  };
  switch (kind) {
    case DistributionKind::kFixed: return CheckFinite("value", value);
    case DistributionKind::kUniform: return check_bounds();
    case DistributionKind::kNormal: return check_stddev();
    case DistributionKind::kTruncatedNormal: {
      if (Status status = check_stddev(); !status.ok()) return status;
      if (Status status = check_bounds(); !status.ok()) return status;
      const double mass = NormalMass(Standardise(*this));
      if (mass >= kMinTruncatedMass) return Status::Ok();
      return Status::BadInput("probability mass of Normal{mean: " + FormatDouble(mean) +
                              ", stddev: " + FormatDouble(stddev) + "} in [min, max] = " + FormatDouble(mass) +
                              ". Violated constraint: mass >= " + FormatDouble(kMinTruncatedMass));
    }
  }
  return Status::BadInput("kind = " + std::to_string(static_cast<int>(kind)) +
                          ". Violated constraint: kind is a DistributionKind");
}

Distribution Distribution::Scaled(double factor) const {
  Distribution d = *this;
  for (const std::string_view name : ParameterNames(kind)) *ParameterOf(&d, name) *= factor;
  return d;
}

std::span<const std::string_view> ParameterNames(DistributionKind kind) {
  static constexpr std::string_view kFixedNames[] = {"value"};
  static constexpr std::string_view kUniformNames[] = {"min", "max"};
  static constexpr std::string_view kNormalNames[] = {"mean", "stddev"};
  static constexpr std::string_view kTruncatedNames[] = {"mean", "stddev", "min", "max"};
  switch (kind) {
    case DistributionKind::kFixed: return kFixedNames;
    case DistributionKind::kUniform: return kUniformNames;
    case DistributionKind::kNormal: return kNormalNames;
    case DistributionKind::kTruncatedNormal: return kTruncatedNames;
  }
  throw std::logic_error("ParameterNames: unknown DistributionKind");
}

double* ParameterOf(Distribution* d, std::string_view name) {
  for (const std::string_view known : ParameterNames(d->kind)) {
    if (known != name) continue;
    if (name == "value") return &d->value;
    if (name == "mean") return &d->mean;
    if (name == "stddev") return &d->stddev;
    if (name == "min") return &d->min;
    return &d->max;
  }
  return nullptr;
}

std::string Distribution::ToString() const {
  switch (kind) {
    case DistributionKind::kFixed: return "Fixed{value: " + FormatDouble(value) + "}";
    case DistributionKind::kUniform:
      return "Uniform{min: " + FormatDouble(min) + ", max: " + FormatDouble(max) + "}";
    case DistributionKind::kNormal:
      return "Normal{mean: " + FormatDouble(mean) + ", stddev: " + FormatDouble(stddev) + "}";
    case DistributionKind::kTruncatedNormal:
      return "TruncatedNormal{mean: " + FormatDouble(mean) + ", stddev: " + FormatDouble(stddev) +
             ", min: " + FormatDouble(min) + ", max: " + FormatDouble(max) + "}";
  }
  return "Unknown{kind: " + std::to_string(static_cast<int>(kind)) + "}";
}

}  // namespace perch
