// Importance sampling: unbiasedness of the likelihood ratio and a tail probability with a closed form.
#include "engine/sampling/importance_sampling.h"

#include <cmath>

#include <gtest/gtest.h>

namespace perch {
namespace {

MonteCarloSpec OneNormal() {
  MonteCarloSpec spec;
  spec.perturbations.push_back({PerturbationTarget::kU0, Distribution::Normal(0.0, 0.1)});
  spec.perturbations.push_back({PerturbationTarget::kZ0, Distribution::Fixed(0.01)});
  return spec;
}

TEST(ImportanceSamplingTest, TailProbabilityOfANormalMatchesTheClosedForm) {
  // P(u0 > 0.35) for u0 ~ N(0, 0.1) is 1 - Phi(3.5) = 2.326290790355e-4 (closed form). Shifting the
  // proposal to the design point z = 3.5 estimates it from 4000 samples.
  const ImportanceDesign design(OneNormal(), {{3.5}}, 0.0, 11);
  std::vector<double> weights;
  std::vector<bool> fail;
  for (std::uint64_t i = 0; i < 4000; ++i) {
    double w = 0.0;
    const Perturbation p = design.Draw(i, &w);
    EXPECT_EQ(p[static_cast<std::size_t>(PerturbationTarget::kZ0)], 0.01);  // fixed targets untouched
    weights.push_back(w);
    fail.push_back(p[static_cast<std::size_t>(PerturbationTarget::kU0)] > 0.35);
  }
  const WeightedEstimate e = EstimateWeighted(weights, fail);
  const double exact = 2.326290790355e-4;
  EXPECT_GT(e.hits, 1000);
  EXPECT_LT(e.lower, exact);
  EXPECT_GT(e.upper, exact);
  EXPECT_NEAR(e.probability, exact, 0.05 * exact);  // relative SE at this N is about 1.5 %
}

TEST(ImportanceSamplingTest, LikelihoodRatioHasUnitMeanUnderTheProposal) {
  // E_q[w] = 1 for any mixture: the estimate of P(anything) = 1; the defensive share bounds w by 1 / a0.
  const ImportanceDesign design(OneNormal(), {{1.0}, {-2.0}}, 0.2, 5);
  std::vector<double> weights;
  std::vector<bool> all;
  for (std::uint64_t i = 0; i < 20000; ++i) {
    double w = 0.0;
    design.Draw(i, &w);
    EXPECT_LE(w, 1.0 / 0.2 + 1e-12);
    weights.push_back(w);
    all.push_back(true);
  }
  const WeightedEstimate e = EstimateWeighted(weights, all);
  EXPECT_NEAR(e.probability, 1.0, 4 * e.standard_error);
  EXPECT_LT(e.effective_sample_size, 20000.0);
}

TEST(ImportanceSamplingTest, NoShiftIsPlainMonteCarloWithUnitWeights) {
  const ImportanceDesign design(OneNormal(), {}, 0.3, 5);
  double w = 0.0;
  design.Draw(3, &w);
  EXPECT_EQ(w, 1.0);
}

TEST(ImportanceSamplingTest, RejectsAShiftOfTheWrongSize) {
  EXPECT_THROW(ImportanceDesign(OneNormal(), {{1.0, 2.0}}, 0.1, 1), std::invalid_argument);
  EXPECT_THROW(ImportanceDesign(OneNormal(), {{1.0}}, 1.0, 1), std::invalid_argument);
}

}  // namespace
}  // namespace perch
