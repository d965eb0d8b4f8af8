// Statistics for Monte Carlo outcomes: binomial confidence intervals, McNemar's exact test for
// paired outcomes, distribution-free quantile intervals and the two-proportion bounds the gate uses.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "engine/core/status.h"

namespace perch {

// Every function here is pure and deterministic. Bad arguments (negative counts, successes >
// trials, confidence outside (0, 1), unsorted or non-finite values, ...) are programmer errors:
// they are checked always and throw std::invalid_argument with a message that names the
// function, the argument, its value and the violated constraint.
//
// `confidence` is always the coverage probability of the interval or bound, e.g. 0.95.

// A closed interval [lower, upper].
struct Interval {
  double lower;
  double upper;
};

// Wilson score interval for a binomial proportion, without continuity correction (Wilson 1927;
// method 3 of Newcombe 1998, "Two-sided confidence intervals for the single proportion").
// Two-sided. trials == 0 gives [0, 1]. successes == 0 gives lower == 0 exactly and
// successes == trials gives upper == 1 exactly.
Interval WilsonInterval(std::int64_t successes, std::int64_t trials, double confidence = 0.95);

// Clopper-Pearson "exact" interval: the beta quantiles that invert the two binomial tails, each
// tail holding at most (1 - confidence) / 2. Conservative: coverage >= confidence for every true
// proportion. successes == 0 gives lower == 0 and successes == trials gives upper == 1 exactly;
// trials == 0 gives [0, 1].
Interval ClopperPearsonInterval(std::int64_t successes, std::int64_t trials,
                                double confidence = 0.95);

// McNemar's exact test on paired binary outcomes of two variants A and B run on the same
// samples. Only the discordant pairs carry information: under H0 (A and B equally good) each of
// the only_a + only_b discordant pairs favours A with probability 1/2.
struct McNemarResult {
  std::int64_t only_a;  // Pairs where A succeeded and B failed.
  std::int64_t only_b;  // Pairs where B succeeded and A failed.
  double p_two_sided;   // min(1, 2 * min(p_a_better, p_b_better)).
  double p_a_better;    // One-sided, H1: A better. P(X >= only_a | H0), X ~ Binomial(n, 1/2).
  double p_b_better;    // One-sided, H1: B better. P(X >= only_b | H0).
  // The same three as log10, finite where the p-values underflow to 0 (a million discordant
  // pairs one way: log10 p = -301030.0); print them with PValueText (engine/core/format.h).
  double log10_p_two_sided;
  double log10_p_a_better;
  double log10_p_b_better;
};

// Exact binomial tail sums through the regularised incomplete beta function, which stays
// accurate for counts in the millions (no factorials, no term-by-term sums). No discordant
// pairs gives every p-value == 1. The log10 p-values are log10 of those while the tail is a
// normal double (>= 1e-290), and below that the exact tail summed in log space (lgamma and
// log-sum-exp over its terms, which then fall off geometrically).
McNemarResult McNemarExact(std::int64_t only_a, std::int64_t only_b);

// log10 P(X >= k), X ~ Binomial(n, 1/2), for 0 <= k <= n, computed as McNemarExact does.
double Log10BinomialUpperTailHalf(std::int64_t k, std::int64_t n);

// Counts of a 2x2 table of paired binary outcomes.
struct PairedTable {
  std::int64_t both;     // a[i] && b[i]
  std::int64_t only_a;   // a[i] && !b[i]
  std::int64_t only_b;   // !a[i] && b[i]
  std::int64_t neither;  // !a[i] && !b[i]
};

// Pairs a[i] with b[i]; a and b must have the same length. std::vector<bool> is bit-packed and
// cannot be viewed as a span: keep outcomes in contiguous bools (std::array<bool, N>,
// std::unique_ptr<bool[]>, a C array).
PairedTable Tabulate(std::span<const bool> a, std::span<const bool> b);

// A quantile point estimate with a distribution-free confidence interval.
struct QuantileEstimate {
  double probability;   // p in [0, 1].
  double value;         // Hyndman-Fan type 7 estimate (see EstimateQuantile).
  double lower;         // Order statistic x_(l).
  double upper;         // Order statistic x_(u).
  bool interval_exact;  // False when n is too small for the requested coverage (see below).
};

// Estimates the p-quantile of the distribution that produced `sorted_values` (ascending,
// finite, non-empty; checked in O(n)).
//
// Point estimate: Hyndman & Fan (1996) type 7, the default of numpy.quantile, R's quantile and
// Excel's PERCENTILE.INC: with h = (n - 1) p and j = floor(h), value = x[j] + (h - j)(x[j+1] -
// x[j]) (0-based). The interpolation is evaluated exactly as numpy >= 1.22 does it (from the
// nearer end point), so results match numpy bit for bit.
//
// Interval: the binomial method (Hahn & Meeker, "Statistical Intervals", 1991, ch. 5; Conover,
// "Practical Nonparametric Statistics", 3rd ed., 1999, ch. 3). With B ~ Binomial(n, p),
// the interval [x_(l), x_(u)] (1-based order statistics) covers the true quantile of a
// continuous distribution with probability P(l <= B <= u - 1) (more for a discrete one).
// Each tail gets (1 - confidence) / 2: l is the largest rank with P(B <= l - 1) <= alpha / 2 and
// u the smallest with P(B >= u) <= alpha / 2, which keeps the tails as equal as the discreteness
// allows (n = 100, p = 0.5, 95% gives x_(40), x_(61)). When one tail cannot get below alpha / 2
// even at the sample extreme, that end is the sample min or max and the other tail gets what is
// left of alpha; if the coverage is still short of `confidence` (n too small, p near 0 or 1),
// the unreachable end stays at the sample min or max, the other keeps its alpha / 2 rank and
// interval_exact is false.
QuantileEstimate EstimateQuantile(std::span<const double> sorted_values, double probability,
                                  double confidence = 0.95);

// Summary of a scalar outcome over a batch: extremes and quantiles with intervals.
struct Envelope {
  std::int64_t count;
  double min;  // NaN when count == 0.
  double max;  // NaN when count == 0.
  std::vector<QuantileEstimate> quantiles;  // One per requested probability; empty if count == 0.
};

// Sorts its own copy of `values` (finite; checked) and estimates each quantile in
// `probabilities` (each in [0, 1]; checked even when `values` is empty, so a bad report
// configuration fails on every batch).
Envelope SummarizeEnvelope(std::vector<double> values, std::span<const double> probabilities,
                           double confidence = 0.95);

// Values too many to hold (the contact quantities of 10^7 runs), read in chunks by a scan that can
// be repeated: each call of the scan passes every value of every stream once, as spans of one
// stream's values, and returns a Status saying why when it cannot (a file that went bad).
using StreamChunkVisitor = std::function<void(std::size_t stream, std::span<const double> values)>;
using RepeatableScan = std::function<Status(const StreamChunkVisitor& visit)>;

// SummarizeEnvelope of each of `streams` streams, with exact order statistics, in memory bounded
// independently of the count: the first scan counts each stream and takes its min and max and a
// histogram of the top 12 bits of an order-preserving 64-bit key of each value; each further scan
// narrows every wanted order statistic to the next 12 bits of its key within its bucket, and once a
// bucket holds at most 4096 values it collects and sorts them. About four scans; at most about
// 64 KiB per wanted order statistic (5 quantiles: at most 20 per stream). The results are those of
// SummarizeEnvelope on all of a stream's values, bit for bit, except that -0.0 counts as +0.0 (which
// std::sort leaves in either order). A non-finite value is kBadInput naming the stream, a failed
// scan returns the scan's Status, and a scan that passes a different count the second time is kFailure.
// Bad probabilities or confidence throw as in SummarizeEnvelope.
Status SummarizeEnvelopes(std::size_t streams, const RepeatableScan& scan, std::span<const double> probabilities,
                          std::vector<Envelope>* envelopes, double confidence = 0.95);

// One-sided upper confidence bound on p_baseline - p_candidate (the drop in success rate),
// by Newcombe's hybrid score method (Newcombe 1998, "Interval estimation for the difference
// between independent proportions", method 10) built from Wilson intervals with
// z = z_confidence (the one-sided quantile):
//   upper = (p_b - p_c) + sqrt((u_b - p_b)^2 + (p_c - l_c)^2),
// where [l, u] are those Wilson limits. The two-sided 95% limits of the paper are this bound at
// confidence = 0.975 (upper) and minus the bound with the arms swapped (lower). Both trials > 0.
double TwoProportionUpperBoundOnDrop(std::int64_t successes_baseline,
                                     std::int64_t trials_baseline,
                                     std::int64_t successes_candidate,
                                     std::int64_t trials_candidate, double confidence = 0.95);

// One-sided p-value of the pooled two-proportion z test, H0: p_candidate == p_baseline,
// H1: p_candidate < p_baseline. With the pooled rate p = (s_b + s_c) / (n_b + n_c),
//   z = (p_b - p_c) / sqrt(p (1 - p) (1 / n_b + 1 / n_c)),   p-value = 1 - Phi(z).
// z^2 is Pearson's chi-squared statistic for the 2x2 table (no continuity correction). When the
// pooled rate is 0 or 1 the rates are equal and there is no evidence of a drop: returns 1.
// Both trials > 0. A large-sample approximation; prefer the Newcombe bound for small counts.
double OneSidedPValueDrop(std::int64_t successes_baseline, std::int64_t trials_baseline,
                          std::int64_t successes_candidate, std::int64_t trials_candidate);

// The standard normal quantile, computed in double (no long-double promotion) so that sampled
// values are the same bits on every IEEE machine. 0 < p < 1.
double StandardNormalQuantile(double p);

}  // namespace perch

