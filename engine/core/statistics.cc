// Binomial intervals, McNemar's exact test, order-statistic quantile intervals and the
// two-proportion bounds declared in statistics.h.
#include "engine/core/statistics.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <boost/math/distributions/normal.hpp>
#include <boost/math/policies/policy.hpp>
#include <boost/math/special_functions/beta.hpp>
#include <boost/math/special_functions/erf.hpp>

namespace perch {
namespace {

// Boost promotes double arithmetic to long double by default. long double is 80-bit on x86-64,
// 128-bit (software) on aarch64 and 64-bit with MSVC, so promotion would make reported
// statistics depend on the machine; computing in double keeps them identical everywhere at a
// cost of a few ulps. Errors still throw: after our own checks they would be bugs.
using BoostPolicy = boost::math::policies::policy<boost::math::policies::promote_double<false>,
                                                  boost::math::policies::promote_float<false>>;

std::string ToString(double value) {
  // Shortest text that round-trips, so a message shows the value that was actually passed.
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  if (result.ec != std::errc()) return "?";
  return std::string(buffer, result.ptr);
}

std::string ToString(std::int64_t value) { return std::to_string(value); }

// Ceres-style message: "<function>: invalid argument. <name> = <value>. Violated constraint:
// <constraint>".
[[noreturn]] void ThrowInvalid(std::string_view function, const std::string& name_and_value,
                               std::string_view constraint) {
  std::string message(function);
  message += ": invalid argument. ";
  message += name_and_value;
  message += ". Violated constraint: ";
  message += constraint;
  throw std::invalid_argument(message);
}

void CheckConfidence(std::string_view function, double confidence) {
  // Written so that NaN fails too.
  if (!(confidence > 0.0 && confidence < 1.0)) {
    ThrowInvalid(function, "confidence = " + ToString(confidence), "0 < confidence < 1");
  }
}

void CheckProbability(std::string_view function, std::string_view name, double probability) {
  if (!(probability >= 0.0 && probability <= 1.0)) {
    ThrowInvalid(function, std::string(name) + " = " + ToString(probability),
                 std::string("0 <= ") + std::string(name) + " <= 1");
  }
}

void CheckCounts(std::string_view function, std::string_view successes_name,
                 std::int64_t successes, std::string_view trials_name, std::int64_t trials) {
  if (successes < 0 || successes > trials) {
    ThrowInvalid(function,
                 std::string(successes_name) + " = " + ToString(successes) + ", " +
                     std::string(trials_name) + " = " + ToString(trials),
                 "0 <= " + std::string(successes_name) + " <= " + std::string(trials_name));
  }
}

void CheckPositiveTrials(std::string_view function, std::string_view trials_name,
                         std::int64_t trials) {
  if (trials <= 0) {
    ThrowInvalid(function, std::string(trials_name) + " = " + ToString(trials),
                 std::string(trials_name) + " > 0");
  }
}

void CheckFinite(std::string_view function, std::string_view name,
                 std::span<const double> values) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      ThrowInvalid(function,
                   std::string(name) + "[" + std::to_string(i) + "] = " + ToString(values[i]),
                   "every value is finite");
    }
  }
}

void CheckSortedFinite(std::string_view function, std::string_view name,
                       std::span<const double> values) {
  CheckFinite(function, name, values);
  for (std::size_t i = 1; i < values.size(); ++i) {
    if (values[i] < values[i - 1]) {
      const std::string element = std::string(name) + "[" + std::to_string(i) + "]";
      const std::string previous = std::string(name) + "[" + std::to_string(i - 1) + "]";
      ThrowInvalid(function,
                   element + " = " + ToString(values[i]) + " < " + previous + " = " +
                       ToString(values[i - 1]),
                   std::string(name) + " is sorted ascending");
    }
  }
}

// Standard normal quantile for an upper-tail probability: z with P(Z > z) = tail.
double NormalUpperQuantile(double tail) {
  return std::sqrt(2.0) * boost::math::erfc_inv(2.0 * tail, BoostPolicy());
}

// Wilson score interval for a given z, shared by WilsonInterval (two-sided z) and the Newcombe
// bound (one-sided z). Requires trials > 0.
Interval WilsonWithZ(std::int64_t successes, std::int64_t trials, double z) {
  const double k = static_cast<double>(successes);
  const double n = static_cast<double>(trials);
  const double z2 = z * z;
  const double denominator = n + z2;
  const double center = (k + 0.5 * z2) / denominator;
  const double half_width = z / denominator * std::sqrt(k * (n - k) / n + 0.25 * z2);
  Interval interval{std::max(0.0, center - half_width), std::min(1.0, center + half_width)};
  // At the edges the two terms cancel exactly in real arithmetic but not always in floating
  // point; pin them so 0/n and n/n report the exact limits.
  if (successes == 0) interval.lower = 0.0;
  if (successes == trials) interval.upper = 1.0;
  return interval;
}

// P(X >= k) for X ~ Binomial(n, q), 0 <= k <= n, through the identity
// P(X >= k) = I_q(k, n - k + 1) (regularised incomplete beta), accurate for large n.
double BinomialUpperTail(std::int64_t k, std::int64_t n, double q) {
  if (k <= 0) return 1.0;
  return boost::math::ibeta(static_cast<double>(k), static_cast<double>(n - k + 1), q,
                            BoostPolicy());
}

// Below this a tail is summed in log space: log10 of a subnormal has lost digits, and 0 has none.
constexpr double kSmallestDirectTail = 1e-290;

// ln P(X >= k), X ~ Binomial(n, 1/2), for n / 2 < k <= n, as the log-sum-exp of the terms
// ln C(n, j) - n ln 2, j = k .. n. They fall off by (n - j) / (j + 1) < 1 from the first, so the
// sum stops once a term is below 1e-18 of the first (or at j = n).
double LogBinomialUpperTailHalfBySum(std::int64_t k, std::int64_t n) {
  const double nd = static_cast<double>(n);
  const double kd = static_cast<double>(k);
  const double log_first = std::lgamma(nd + 1.0) - std::lgamma(kd + 1.0) - std::lgamma(nd - kd + 1.0) -
                           nd * std::log(2.0);
  constexpr double kNegligible = -41.5;  // ln 1e-18
  double sum = 1.0;                      // the terms over the first one
  double log_ratio = 0.0;
  for (std::int64_t j = k; j < n; ++j) {
    log_ratio += std::log(static_cast<double>(n - j) / static_cast<double>(j + 1));
    if (log_ratio < kNegligible) break;
    sum += std::exp(log_ratio);
  }
  return log_first + std::log(sum);
}

// P(X <= k - 1) = P(X < k) for 1 <= k <= n: the complement of the above, evaluated directly so
// that small lower tails keep their relative accuracy.
double BinomialLowerTailBelow(std::int64_t k, std::int64_t n, double q) {
  if (k <= 0) return 0.0;
  return boost::math::ibetac(static_cast<double>(k), static_cast<double>(n - k + 1), q,
                             BoostPolicy());
}

// The boundary of a predicate that holds at `holds_at`, fails at `fails_at` (a sentinel, never
// evaluated) and changes once between them, from either side: the rank nearest `fails_at` at which
// it holds, by bisection. Both rank searches below are this one, mirrored.
template <class Predicate>
std::int64_t BisectRankBoundary(std::int64_t holds_at, std::int64_t fails_at, const Predicate& holds) {
  while (std::max(holds_at, fails_at) - std::min(holds_at, fails_at) > 1) {
    const std::int64_t low = std::min(holds_at, fails_at);
    const std::int64_t middle = low + (std::max(holds_at, fails_at) - low) / 2;
    if (holds(middle)) {
      holds_at = middle;
    } else {
      fails_at = middle;
    }
  }
  return holds_at;
}

// Largest rank l in [1, n] with P(B < l) <= budget, B ~ Binomial(n, p); nullopt when even
// l = 1 (P(B = 0) = (1 - p)^n) exceeds the budget. P(B < l) increases with l.
std::optional<std::int64_t> LargestLowerRank(std::int64_t n, double p, double budget) {
  if (budget < 0.0 || BinomialLowerTailBelow(1, n, p) > budget) return std::nullopt;
  // Sentinel n + 1: P(B < n + 1) = 1 > budget since budget < 1.
  return BisectRankBoundary(1, n + 1, [&](std::int64_t l) { return BinomialLowerTailBelow(l, n, p) <= budget; });
}

// Smallest rank u in [1, n] with P(B >= u) <= budget; nullopt when even u = n (P(B = n) = p^n)
// exceeds the budget. P(B >= u) decreases with u.
std::optional<std::int64_t> SmallestUpperRank(std::int64_t n, double p, double budget) {
  if (budget < 0.0 || BinomialUpperTail(n, n, p) > budget) return std::nullopt;
  // Sentinel 0: P(B >= 0) = 1 > budget.
  return BisectRankBoundary(n, 0, [&](std::int64_t u) { return BinomialUpperTail(u, n, p) <= budget; });
}

// Hyndman-Fan type 7 on n >= 1 sorted, finite values, the i-th (0-based) of which is at(i),
// evaluated as numpy does (numpy/lib/function_base.py, _quantile and _lerp): interpolate from the
// nearer end point so that gamma = 1 returns the upper value exactly.
template <class OrderStatistic>
double Type7Quantile(std::size_t n, const OrderStatistic& at, double probability) {
  const double virtual_index = static_cast<double>(n - 1) * probability;
  if (virtual_index >= static_cast<double>(n - 1)) return at(n - 1);
  const double previous_index = std::floor(virtual_index);
  const auto j = static_cast<std::size_t>(previous_index);
  const double gamma = virtual_index - previous_index;
  const double a = at(j);
  const double b = at(j + 1);
  const double difference = b - a;
  if (gamma >= 0.5) return b - difference * (1.0 - gamma);
  return a + difference * gamma;
}

// The estimate from n >= 1 order statistics, the i-th (0-based) of which is at(i): the same code
// for values in memory (at = sorted[i]) and for values selected from a scan (SummarizeEnvelopes),
// which first runs it with an `at` that records the ranks it asks for.
template <class OrderStatistic>
QuantileEstimate EstimateQuantileFrom(std::size_t size, const OrderStatistic& at, double probability,
                                      double confidence) {
  const auto n = static_cast<std::int64_t>(size);
  const double alpha = 1.0 - confidence;
  QuantileEstimate estimate{probability, Type7Quantile(size, at, probability), at(0), at(size - 1), false};

  std::optional<std::int64_t> lower_rank = LargestLowerRank(n, probability, 0.5 * alpha);
  std::optional<std::int64_t> upper_rank = SmallestUpperRank(n, probability, 0.5 * alpha);
  bool exact = lower_rank.has_value() && upper_rank.has_value();
  if (lower_rank && !upper_rank) {
    // The upper end is the sample max, whose tail P(B = n) exceeds alpha / 2; give the lower
    // tail whatever remains, if anything does.
    const std::optional<std::int64_t> rebalanced =
        LargestLowerRank(n, probability, alpha - BinomialUpperTail(n, n, probability));
    if (rebalanced) {
      lower_rank = rebalanced;
      exact = true;
    }
  } else if (upper_rank && !lower_rank) {
    const std::optional<std::int64_t> rebalanced =
        SmallestUpperRank(n, probability, alpha - BinomialLowerTailBelow(1, n, probability));
    if (rebalanced) {
      upper_rank = rebalanced;
      exact = true;
    }
  }
  if (lower_rank) estimate.lower = at(static_cast<std::size_t>(*lower_rank - 1));
  if (upper_rank) estimate.upper = at(static_cast<std::size_t>(*upper_rank - 1));
  estimate.interval_exact = exact;
  return estimate;
}

QuantileEstimate EstimateQuantileUnchecked(std::span<const double> sorted, double probability,
                                           double confidence) {
  return EstimateQuantileFrom(sorted.size(), [&](std::size_t i) { return sorted[i]; }, probability, confidence);
}

}  // namespace

Interval WilsonInterval(std::int64_t successes, std::int64_t trials, double confidence) {
  constexpr std::string_view kFunction = "WilsonInterval";
  CheckConfidence(kFunction, confidence);
  CheckCounts(kFunction, "successes", successes, "trials", trials);
  if (trials == 0) return {0.0, 1.0};
  return WilsonWithZ(successes, trials, NormalUpperQuantile(0.5 * (1.0 - confidence)));
}

Interval ClopperPearsonInterval(std::int64_t successes, std::int64_t trials,
                                double confidence) {
  constexpr std::string_view kFunction = "ClopperPearsonInterval";
  CheckConfidence(kFunction, confidence);
  CheckCounts(kFunction, "successes", successes, "trials", trials);
  const double half_alpha = 0.5 * (1.0 - confidence);
  const double k = static_cast<double>(successes);
  const double n = static_cast<double>(trials);
  Interval interval{0.0, 1.0};
  // lower: I_lower(k, n - k + 1) = alpha / 2, i.e. P(X >= k | lower) = alpha / 2.
  if (successes > 0) {
    interval.lower = boost::math::ibeta_inv(k, n - k + 1.0, half_alpha, BoostPolicy());
  }
  // upper: I_upper(k + 1, n - k) = 1 - alpha / 2, i.e. P(X <= k | upper) = alpha / 2. The
  // complement form avoids forming 1 - alpha / 2.
  if (successes < trials) {
    interval.upper = boost::math::ibetac_inv(k + 1.0, n - k, half_alpha, BoostPolicy());
  }
  return interval;
}

McNemarResult McNemarExact(std::int64_t only_a, std::int64_t only_b) {
  constexpr std::string_view kFunction = "McNemarExact";
  if (only_a < 0) ThrowInvalid(kFunction, "only_a = " + ToString(only_a), "only_a >= 0");
  if (only_b < 0) ThrowInvalid(kFunction, "only_b = " + ToString(only_b), "only_b >= 0");
  if (only_a > std::numeric_limits<std::int64_t>::max() - only_b) {
    ThrowInvalid(kFunction, "only_a = " + ToString(only_a) + ", only_b = " + ToString(only_b),
                 "only_a + only_b fits in std::int64_t");
  }
  McNemarResult result{only_a, only_b, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0};
  const std::int64_t discordant = only_a + only_b;
  if (discordant == 0) return result;
  result.p_a_better = BinomialUpperTail(only_a, discordant, 0.5);
  result.p_b_better = BinomialUpperTail(only_b, discordant, 0.5);
  result.p_two_sided = std::min(1.0, 2.0 * std::min(result.p_a_better, result.p_b_better));
  result.log10_p_a_better = Log10BinomialUpperTailHalf(only_a, discordant);
  result.log10_p_b_better = Log10BinomialUpperTailHalf(only_b, discordant);
  result.log10_p_two_sided =
      std::min(0.0, std::log10(2.0) + std::min(result.log10_p_a_better, result.log10_p_b_better));
  return result;
}

double Log10BinomialUpperTailHalf(std::int64_t k, std::int64_t n) {
  constexpr std::string_view kFunction = "Log10BinomialUpperTailHalf";
  CheckCounts(kFunction, "k", k, "n", n);
  const double p = BinomialUpperTail(k, n, 0.5);
  if (p >= kSmallestDirectTail) return std::log10(p);
  // Only a tail far beyond the mean gets here (P(X >= k) >= 1/2 for k <= n / 2).
  return LogBinomialUpperTailHalfBySum(k, n) / std::log(10.0);
}

PairedTable Tabulate(std::span<const bool> a, std::span<const bool> b) {
  if (a.size() != b.size()) {
    ThrowInvalid("Tabulate",
                 "a.size() = " + std::to_string(a.size()) +
                     ", b.size() = " + std::to_string(b.size()),
                 "a.size() == b.size()");
  }
  PairedTable table{0, 0, 0, 0};
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] && b[i]) {
      ++table.both;
    } else if (a[i]) {
      ++table.only_a;
    } else if (b[i]) {
      ++table.only_b;
    } else {
      ++table.neither;
    }
  }
  return table;
}

QuantileEstimate EstimateQuantile(std::span<const double> sorted_values, double probability,
                                  double confidence) {
  constexpr std::string_view kFunction = "EstimateQuantile";
  CheckConfidence(kFunction, confidence);
  CheckProbability(kFunction, "probability", probability);
  if (sorted_values.empty()) {
    ThrowInvalid(kFunction, "sorted_values.size() = 0", "sorted_values is not empty");
  }
  CheckSortedFinite(kFunction, "sorted_values", sorted_values);
  return EstimateQuantileUnchecked(sorted_values, probability, confidence);
}

Envelope SummarizeEnvelope(std::vector<double> values, std::span<const double> probabilities,
                           double confidence) {
  constexpr std::string_view kFunction = "SummarizeEnvelope";
  CheckConfidence(kFunction, confidence);
  for (std::size_t i = 0; i < probabilities.size(); ++i) {
    CheckProbability(kFunction, "probabilities[" + std::to_string(i) + "]", probabilities[i]);
  }
  // Checked before sorting: NaN breaks std::sort's strict weak ordering.
  CheckFinite(kFunction, "values", values);

  Envelope envelope{static_cast<std::int64_t>(values.size()),
                    std::numeric_limits<double>::quiet_NaN(),
                    std::numeric_limits<double>::quiet_NaN(),
                    {}};
  if (values.empty()) return envelope;
  std::sort(values.begin(), values.end());
  envelope.min = values.front();
  envelope.max = values.back();
  envelope.quantiles.reserve(probabilities.size());
  for (const double probability : probabilities) {
    envelope.quantiles.push_back(EstimateQuantileUnchecked(values, probability, confidence));
  }
  return envelope;
}

namespace {

// A 64-bit key whose unsigned order is the order of the doubles (finite ones; -0.0 as +0.0).
std::uint64_t OrderedKey(double value) {
  if (value == 0.0) value = 0.0;
  const auto bits = std::bit_cast<std::uint64_t>(value);
  return (bits >> 63) != 0 ? ~bits : bits | (std::uint64_t{1} << 63);
}

double FromOrderedKey(std::uint64_t key) {
  return std::bit_cast<double>((key >> 63) != 0 ? key & ~(std::uint64_t{1} << 63) : ~key);
}

constexpr int kDigitBits = 12;
constexpr std::uint64_t kCollectAtMost = 4096;

// The values of one stream whose keys share their top `depth` bits (`prefix`): a histogram of the
// next digit, or (few values) the values themselves.
struct SelectionCell {
  std::size_t stream = 0;
  int depth = 0;
  std::uint64_t prefix = 0;
  bool collect = false;
  std::uint64_t lo = 0, hi = ~std::uint64_t{0};  // the key range
  std::vector<std::uint64_t> histogram;
  std::vector<double> values;
  int Width() const { return std::min(kDigitBits, 64 - depth); }
};

// One wanted order statistic: rank_in_cell among the values of its current cell.
struct SelectionTarget {
  std::size_t stream = 0;
  std::uint64_t rank = 0;  // 0-based among all of the stream's values
  std::uint64_t rank_in_cell = 0;
  std::uint64_t cell_count = 0;
  int depth = 0;
  std::uint64_t prefix = 0;
  bool done = false;
  double value = 0.0;
};

SelectionCell MakeCell(std::size_t stream, int depth, std::uint64_t prefix, std::uint64_t count) {
  SelectionCell cell;
  cell.stream = stream;
  cell.depth = depth;
  cell.prefix = prefix;
  if (depth > 0) {
    cell.lo = prefix << (64 - depth);
    cell.hi = depth == 64 ? cell.lo : cell.lo | ((std::uint64_t{1} << (64 - depth)) - 1);
  }
  cell.collect = count <= kCollectAtMost;
  if (!cell.collect) cell.histogram.assign(std::size_t{1} << cell.Width(), 0);
  return cell;
}

struct StreamTotals {
  std::uint64_t count = 0;
  double min = 0.0, max = 0.0;
  bool finite = true;
};

// One scan into the cells (per stream, sorted by key range and disjoint); with totals, counts too.
Status FillCells(const RepeatableScan& scan, std::vector<std::vector<SelectionCell>>* by_stream,
                 std::vector<StreamTotals>* totals) {
  const StreamChunkVisitor visit = [&](std::size_t stream, std::span<const double> values) {
    std::vector<SelectionCell>& cells = (*by_stream)[stream];
    StreamTotals& t = (*totals)[stream];
    for (double v : values) {
      if (!std::isfinite(v)) {
        t.finite = false;
        continue;
      }
      if (v == 0.0) v = 0.0;
      if (t.count == 0 || v < t.min) t.min = v;
      if (t.count == 0 || v > t.max) t.max = v;
      ++t.count;
      if (cells.empty()) continue;
      const std::uint64_t key = OrderedKey(v);
      auto it = std::upper_bound(cells.begin(), cells.end(), key,
                                 [](std::uint64_t k, const SelectionCell& c) { return k < c.lo; });
      if (it == cells.begin()) continue;
      SelectionCell& cell = *--it;
      if (key > cell.hi) continue;
      if (cell.collect) {
        cell.values.push_back(v);
      } else {
        ++cell.histogram[(key >> (64 - cell.depth - cell.Width())) & ((std::uint64_t{1} << cell.Width()) - 1)];
      }
    }
  };
  return scan(visit);
}

// Moves each target one digit down its cell's histogram, or takes its value from the collected ones.
void AdvanceTargets(std::vector<std::vector<SelectionCell>>* by_stream, std::vector<SelectionTarget>* targets) {
  for (SelectionTarget& target : *targets) {
    if (target.done) continue;
    std::vector<SelectionCell>& cells = (*by_stream)[target.stream];
    SelectionCell* cell = nullptr;
    for (SelectionCell& c : cells) {
      if (c.depth == target.depth && c.prefix == target.prefix) cell = &c;
    }
    if (cell->collect) {
      std::sort(cell->values.begin(), cell->values.end());  // sorted once: the others find it sorted
      target.value = cell->values[target.rank_in_cell];
      target.done = true;
      continue;
    }
    std::uint64_t below = 0;
    std::size_t digit = 0;
    while (below + cell->histogram[digit] <= target.rank_in_cell) below += cell->histogram[digit++];
    target.rank_in_cell -= below;
    target.cell_count = cell->histogram[digit];
    target.prefix = (target.prefix << cell->Width()) | digit;
    target.depth += cell->Width();
    if (target.depth == 64) {
      target.value = FromOrderedKey(target.prefix);
      target.done = true;
    }
  }
}

// The cells the unfinished targets are in, per stream, sorted by key range.
std::vector<std::vector<SelectionCell>> CellsOf(std::size_t streams, const std::vector<SelectionTarget>& targets) {
  std::vector<std::vector<SelectionCell>> by_stream(streams);
  for (const SelectionTarget& t : targets) {
    if (t.done) continue;
    std::vector<SelectionCell>& cells = by_stream[t.stream];
    const bool known = std::any_of(cells.begin(), cells.end(), [&](const SelectionCell& c) {
      return c.depth == t.depth && c.prefix == t.prefix;
    });
    if (!known) cells.push_back(MakeCell(t.stream, t.depth, t.prefix, t.cell_count));
  }
  for (auto& cells : by_stream) {
    std::sort(cells.begin(), cells.end(), [](const SelectionCell& a, const SelectionCell& b) { return a.lo < b.lo; });
  }
  return by_stream;
}

// The 0-based ranks the estimates of `probabilities` read from n order statistics.
std::vector<std::uint64_t> WantedRanks(std::uint64_t n, std::span<const double> probabilities, double confidence) {
  std::vector<std::uint64_t> ranks;
  const auto record = [&](std::size_t i) {
    ranks.push_back(i);
    return 0.0;
  };
  for (double p : probabilities) EstimateQuantileFrom(n, record, p, confidence);
  std::sort(ranks.begin(), ranks.end());
  ranks.erase(std::unique(ranks.begin(), ranks.end()), ranks.end());
  return ranks;
}

}  // namespace

Status SummarizeEnvelopes(std::size_t streams, const RepeatableScan& scan, std::span<const double> probabilities,
                          std::vector<Envelope>* envelopes, double confidence) {
  constexpr std::string_view kFunction = "SummarizeEnvelopes";
  CheckConfidence(kFunction, confidence);
  for (std::size_t i = 0; i < probabilities.size(); ++i) {
    CheckProbability(kFunction, "probabilities[" + std::to_string(i) + "]", probabilities[i]);
  }
  // First scan: counts, extremes and the top digit of every stream.
  std::vector<std::vector<SelectionCell>> cells(streams);
  for (std::size_t s = 0; s < streams; ++s) cells[s].push_back(MakeCell(s, 0, 0, kCollectAtMost + 1));
  std::vector<StreamTotals> totals(streams);
  if (Status scanned = FillCells(scan, &cells, &totals); !scanned.ok()) return scanned;
  std::vector<SelectionTarget> targets;
  for (std::size_t s = 0; s < streams; ++s) {
    if (!totals[s].finite) {
      return Status::BadInput("stream " + std::to_string(s) +
                              " holds a value that is not finite (expected finite values only)");
    }
    if (totals[s].count == 0) continue;
    for (std::uint64_t rank : WantedRanks(totals[s].count, probabilities, confidence)) {
      SelectionTarget t;
      t.stream = s;
      t.rank = rank;
      t.rank_in_cell = rank;
      targets.push_back(t);
    }
  }
  AdvanceTargets(&cells, &targets);
  while (std::any_of(targets.begin(), targets.end(), [](const SelectionTarget& t) { return !t.done; })) {
    cells = CellsOf(streams, targets);
    std::vector<StreamTotals> again(streams);
    if (Status scanned = FillCells(scan, &cells, &again); !scanned.ok()) return scanned;
    for (std::size_t s = 0; s < streams; ++s) {
      if (again[s].count != totals[s].count) {
        // The values changed under the scan (a file rewritten while it was read): not the input's fault.
        return Status::Failure("stream " + std::to_string(s) + " passed " + std::to_string(again[s].count) +
                               " values, " + std::to_string(totals[s].count) +
                               " the first time (expected the same values on every scan)");
      }
    }
    AdvanceTargets(&cells, &targets);
  }
  envelopes->assign(streams, Envelope{0, std::numeric_limits<double>::quiet_NaN(),
                                      std::numeric_limits<double>::quiet_NaN(), {}});
  for (std::size_t s = 0; s < streams; ++s) {
    Envelope& e = (*envelopes)[s];
    e.count = static_cast<std::int64_t>(totals[s].count);
    if (e.count == 0) continue;
    e.min = totals[s].min;
    e.max = totals[s].max;
    const auto at = [&](std::size_t rank) {
      for (const SelectionTarget& t : targets) {
        if (t.stream == s && t.rank == rank) return t.value;
      }
      throw std::logic_error("SummarizeEnvelopes: internal error: rank " + std::to_string(rank) + " not selected");
    };
    for (double p : probabilities) e.quantiles.push_back(EstimateQuantileFrom(totals[s].count, at, p, confidence));
  }
  return Status::Ok();
}

double TwoProportionUpperBoundOnDrop(std::int64_t successes_baseline,
                                     std::int64_t trials_baseline,
                                     std::int64_t successes_candidate,
                                     std::int64_t trials_candidate, double confidence) {
  constexpr std::string_view kFunction = "TwoProportionUpperBoundOnDrop";
  CheckConfidence(kFunction, confidence);
  CheckPositiveTrials(kFunction, "trials_baseline", trials_baseline);
  CheckPositiveTrials(kFunction, "trials_candidate", trials_candidate);
  CheckCounts(kFunction, "successes_baseline", successes_baseline, "trials_baseline",
              trials_baseline);
  CheckCounts(kFunction, "successes_candidate", successes_candidate, "trials_candidate",
              trials_candidate);
  // One-sided bound at `confidence`: each Wilson interval uses the one-sided z, i.e. it is the
  // two-sided Wilson interval at level 2 * confidence - 1 (Newcombe 1998, method 10).
  const double z = NormalUpperQuantile(1.0 - confidence);
  const double p_baseline =
      static_cast<double>(successes_baseline) / static_cast<double>(trials_baseline);
  const double p_candidate =
      static_cast<double>(successes_candidate) / static_cast<double>(trials_candidate);
  const Interval baseline = WilsonWithZ(successes_baseline, trials_baseline, z);
  const Interval candidate = WilsonWithZ(successes_candidate, trials_candidate, z);
  const double baseline_up = baseline.upper - p_baseline;
  const double candidate_down = p_candidate - candidate.lower;
  return (p_baseline - p_candidate) +
         std::sqrt(baseline_up * baseline_up + candidate_down * candidate_down);
}

double OneSidedPValueDrop(std::int64_t successes_baseline, std::int64_t trials_baseline,
                          std::int64_t successes_candidate, std::int64_t trials_candidate) {
  constexpr std::string_view kFunction = "OneSidedPValueDrop";
  CheckPositiveTrials(kFunction, "trials_baseline", trials_baseline);
  CheckPositiveTrials(kFunction, "trials_candidate", trials_candidate);
  CheckCounts(kFunction, "successes_baseline", successes_baseline, "trials_baseline",
              trials_baseline);
  CheckCounts(kFunction, "successes_candidate", successes_candidate, "trials_candidate",
              trials_candidate);
  const double n_baseline = static_cast<double>(trials_baseline);
  const double n_candidate = static_cast<double>(trials_candidate);
  const double pooled = static_cast<double>(successes_baseline + successes_candidate) /
                        (n_baseline + n_candidate);
  // Pooled rate 0 or 1: every outcome agrees, the difference is exactly 0 and z is 0 / 0.
  if (successes_baseline + successes_candidate == 0 ||
      successes_baseline + successes_candidate == trials_baseline + trials_candidate) {
    return 1.0;
  }
  const double drop = static_cast<double>(successes_baseline) / n_baseline -
                      static_cast<double>(successes_candidate) / n_candidate;
  const double standard_error =
      std::sqrt(pooled * (1.0 - pooled) * (1.0 / n_baseline + 1.0 / n_candidate));
  const double z = drop / standard_error;
  // Upper tail 1 - Phi(z) through erfc, which keeps its relative accuracy for large z.
  return 0.5 * boost::math::erfc(z / std::sqrt(2.0), BoostPolicy());
}

double StandardNormalQuantile(double p) {
  // The same policy as the samplers' distributions (engine/sampling/distribution.cc): double only.
  using DoublePolicy = boost::math::policies::policy<boost::math::policies::promote_double<false>>;
  return boost::math::quantile(boost::math::normal_distribution<double, DoublePolicy>(), p);
}

}  // namespace perch
