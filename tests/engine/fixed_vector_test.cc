// Tests for engine/fixed_vector.h: each operation against NVECTOR_SERIAL on the same inputs (bits,
// special cases of the linear sum included), and whole closed-loop runs with the fixed vector
// against the same runs with the serial vector (steps, evaluations, time and state bit for bit) on
// the nominal case and on sampled perturbations, for Adams, BDF-dense and BDF-KLU.
#include "engine/fixed_vector.h"

#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.hpp>

#include "engine/simulator.h"
#include "engine/study/study_reader.h"
#include "engine/sampling/perturbation_design.h"
#include "tests/status_testing.h"

namespace perch {
namespace {

constexpr int N = kFixedVectorLength;

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// A fixed and a serial vector holding the same values.
struct Pair {
  Pair(sundials::Context& context, double seed) : fixed(NewFixedVector(context)), serial(N_VNew_Serial(N, context)) {
    for (int i = 0; i < N; ++i) {
      // Mixed signs and magnitudes, one exact zero.
      const double v = i == 3 ? 0.0 : std::sin(seed + 1.7 * i) * std::pow(10.0, (i % 5) - 2);
      N_VGetArrayPointer(fixed)[i] = v;
      N_VGetArrayPointer(serial)[i] = v;
    }
  }
  ~Pair() {
    N_VDestroy(fixed);
    N_VDestroy(serial);
  }
  N_Vector fixed, serial;
};

void ExpectSame(N_Vector fixed, N_Vector serial, const std::string& what) {
  for (int i = 0; i < N; ++i) {
    EXPECT_TRUE(SameBits(N_VGetArrayPointer(fixed)[i], N_VGetArrayPointer(serial)[i]))
        << what << " entry " << i << ": " << N_VGetArrayPointer(fixed)[i] << " vs " << N_VGetArrayPointer(serial)[i];
  }
}

TEST(FixedVectorTest, EveryOperationMatchesTheSerialVectorBitForBit) {
  sundials::Context context;
  Pair x(context, 0.3), y(context, 1.1), z(context, 2.9), w(context, 4.2);
  N_VAbs(w.fixed, w.fixed);  // weights and masks are positive
  N_VAbs(w.serial, w.serial);
  EXPECT_TRUE(IsFixedVector(x.fixed));
  EXPECT_FALSE(IsFixedVector(x.serial));
  EXPECT_EQ(N_VGetLength(x.fixed), N);
  // Linear sums through every special case of the serial vector (a, b = +-1, equal, opposite,
  // general; output aliasing either input).
  const double coefficients[][2] = {{1, 1}, {1, -1}, {-1, 1}, {1, 0.37}, {0.37, 1}, {-1, 0.37},
                                    {0.37, -1}, {0.37, 0.37}, {0.37, -0.37}, {0.37, -2.5}, {-1, -1}};
  for (const auto& c : coefficients) {
    const std::string what = "linear sum " + std::to_string(c[0]) + ", " + std::to_string(c[1]);
    N_VLinearSum(c[0], x.fixed, c[1], y.fixed, z.fixed);
    N_VLinearSum(c[0], x.serial, c[1], y.serial, z.serial);
    ExpectSame(z.fixed, z.serial, what);
    N_VLinearSum(c[0], x.fixed, c[1], z.fixed, z.fixed);  // z <- a x + b z
    N_VLinearSum(c[0], x.serial, c[1], z.serial, z.serial);
    ExpectSame(z.fixed, z.serial, what + " into y");
    N_VLinearSum(c[0], z.fixed, c[1], y.fixed, z.fixed);  // z <- a z + b y
    N_VLinearSum(c[0], z.serial, c[1], y.serial, z.serial);
    ExpectSame(z.fixed, z.serial, what + " into x");
  }
  for (double c : {1.0, -1.0, 0.37}) {
    N_VScale(c, x.fixed, z.fixed);
    N_VScale(c, x.serial, z.serial);
    ExpectSame(z.fixed, z.serial, "scale");
    N_VScale(c, z.fixed, z.fixed);
    N_VScale(c, z.serial, z.serial);
    ExpectSame(z.fixed, z.serial, "scale in place");
  }
  N_VProd(x.fixed, y.fixed, z.fixed);
  N_VProd(x.serial, y.serial, z.serial);
  ExpectSame(z.fixed, z.serial, "prod");
  N_VDiv(x.fixed, w.fixed, z.fixed);
  N_VDiv(x.serial, w.serial, z.serial);
  ExpectSame(z.fixed, z.serial, "div");
  N_VAbs(x.fixed, z.fixed);
  N_VAbs(x.serial, z.serial);
  ExpectSame(z.fixed, z.serial, "abs");
  N_VInv(w.fixed, z.fixed);
  N_VInv(w.serial, z.serial);
  ExpectSame(z.fixed, z.serial, "inv");
  N_VAddConst(x.fixed, 0.25, z.fixed);
  N_VAddConst(x.serial, 0.25, z.serial);
  ExpectSame(z.fixed, z.serial, "add const");
  N_VCompare(0.05, x.fixed, z.fixed);
  N_VCompare(0.05, x.serial, z.serial);
  ExpectSame(z.fixed, z.serial, "compare");
  EXPECT_EQ(N_VInvTest(x.fixed, z.fixed), N_VInvTest(x.serial, z.serial));
  ExpectSame(z.fixed, z.serial, "inv test");
  N_VConst(0.0, y.fixed);
  N_VConst(0.0, y.serial);
  N_VGetArrayPointer(y.fixed)[1] = N_VGetArrayPointer(y.serial)[1] = 2.0;
  N_VGetArrayPointer(y.fixed)[4] = N_VGetArrayPointer(y.serial)[4] = -1.0;
  EXPECT_EQ(N_VConstrMask(y.fixed, x.fixed, z.fixed), N_VConstrMask(y.serial, x.serial, z.serial));
  ExpectSame(z.fixed, z.serial, "constraint mask");
  N_VConst(0.7, z.fixed);
  N_VConst(0.7, z.serial);
  ExpectSame(z.fixed, z.serial, "const");
  const struct { const char* name; double fixed, serial; } reductions[] = {
      {"dot", N_VDotProd(x.fixed, w.fixed), N_VDotProd(x.serial, w.serial)},
      {"max norm", N_VMaxNorm(x.fixed), N_VMaxNorm(x.serial)},
      {"wrms", N_VWrmsNorm(x.fixed, w.fixed), N_VWrmsNorm(x.serial, w.serial)},
      {"wrms mask", N_VWrmsNormMask(x.fixed, w.fixed, y.fixed), N_VWrmsNormMask(x.serial, w.serial, y.serial)},
      {"min", N_VMin(x.fixed), N_VMin(x.serial)},
      {"wl2", N_VWL2Norm(x.fixed, w.fixed), N_VWL2Norm(x.serial, w.serial)},
      {"l1", N_VL1Norm(x.fixed), N_VL1Norm(x.serial)},
      {"min quotient", N_VMinQuotient(x.fixed, y.fixed), N_VMinQuotient(x.serial, y.serial)},
      {"wsqrsum", N_VWSqrSumLocal(x.fixed, w.fixed), N_VWSqrSumLocal(x.serial, w.serial)},
  };
  for (const auto& r : reductions) EXPECT_TRUE(SameBits(r.fixed, r.serial)) << r.name << ": " << r.fixed << " vs " << r.serial;
  // Clones are fixed vectors with their own storage; SetArrayPointer redirects a vector's data
  // (CVODE's dense difference quotients point a vector at a matrix column).
  N_Vector clone = N_VClone(x.fixed);
  ASSERT_NE(clone, nullptr);
  EXPECT_TRUE(IsFixedVector(clone));
  EXPECT_NE(N_VGetArrayPointer(clone), N_VGetArrayPointer(x.fixed));
  double outside[N] = {};
  N_VSetArrayPointer(outside, clone);
  N_VConst(3.0, clone);
  EXPECT_EQ(outside[N - 1], 3.0);
  N_VDestroy(clone);
}

// Sets of Pair, one per vector of a fused operation's array argument.
struct Pairs {
  Pairs(sundials::Context& context, int count, double seed) {
    for (int i = 0; i < count; ++i) pairs.push_back(std::make_unique<Pair>(context, seed + 0.61 * i));
  }
  std::vector<N_Vector> Fixed() const {
    std::vector<N_Vector> v;
    for (const auto& p : pairs) v.push_back(p->fixed);
    return v;
  }
  std::vector<N_Vector> Serial() const {
    std::vector<N_Vector> v;
    for (const auto& p : pairs) v.push_back(p->serial);
    return v;
  }
  std::vector<std::unique_ptr<Pair>> pairs;
};

// The fixed vector's fused operations against SUNDIALS' generic fallbacks, which the serial vector
// uses (its own fused operations are disabled by default): bit for bit, through every special
// case of the linear sum and scale they call (coefficients +-1, general) and with the output
// aliasing an input, as CVODES calls them (N_VScaleAddMulti on zn in place, N_VScaleVectorArray
// in place in cvRescale, N_VLinearCombination into a fresh vector in CVodeGetDky).
TEST(FixedVectorTest, FusedOperationsMatchTheSerialFallbacksBitForBit) {
  sundials::Context context;
  Pair probe(context, 0.0);
  ASSERT_NE(probe.fixed->ops->nvlinearcombination, nullptr);
  ASSERT_NE(probe.fixed->ops->nvscaleaddmulti, nullptr);
  ASSERT_NE(probe.fixed->ops->nvscalevectorarray, nullptr);
  ASSERT_EQ(probe.serial->ops->nvlinearcombination, nullptr);  // the serial vector runs the fallbacks
  const std::vector<std::vector<double>> coefficient_sets = {
      {1.0}, {-1.0}, {0.37}, {1.0, -1.0, 0.37, 2.5, -0.8}, {0.5, 1.0, 1.0, -1.0, 1.0e-3}, {-1.0, 0.25, -1.0, 1.0, 3.0}};
  for (const std::vector<double>& set : coefficient_sets) {
    std::vector<double> c = set;
    const int n = static_cast<int>(c.size());
    const std::string tag = "nvec " + std::to_string(n) + ", c0 " + std::to_string(c[0]);
    {  // N_VLinearCombination into a separate vector, into X[0] and into the last X
      for (int alias : {-1, 0, n - 1}) {
        Pairs x(context, n, 0.9);
        Pair z(context, 7.3);
        std::vector<N_Vector> xf = x.Fixed(), xs = x.Serial();
        N_Vector zf = alias < 0 ? z.fixed : xf[alias], zs = alias < 0 ? z.serial : xs[alias];
        ASSERT_EQ(N_VLinearCombination(n, c.data(), xf.data(), zf), 0);
        ASSERT_EQ(N_VLinearCombination(n, c.data(), xs.data(), zs), 0);
        ExpectSame(zf, zs, "linear combination, " + tag + ", output alias " + std::to_string(alias));
      }
    }
    for (bool in_place : {false, true}) {  // N_VScaleAddMulti: Z[i] = c[i] x + Y[i]
      Pair x(context, 0.2);
      Pairs y(context, n, 1.4), z(context, n, 5.1);
      std::vector<N_Vector> yf = y.Fixed(), ys = y.Serial();
      std::vector<N_Vector> zf = in_place ? yf : z.Fixed(), zs = in_place ? ys : z.Serial();
      ASSERT_EQ(N_VScaleAddMulti(n, c.data(), x.fixed, yf.data(), zf.data()), 0);
      ASSERT_EQ(N_VScaleAddMulti(n, c.data(), x.serial, ys.data(), zs.data()), 0);
      for (int i = 0; i < n; ++i) ExpectSame(zf[i], zs[i], "scale add multi, " + tag + ", vector " + std::to_string(i));
    }
    for (bool in_place : {false, true}) {  // N_VScaleVectorArray: Z[i] = c[i] X[i]
      Pairs x(context, n, 2.2), z(context, n, 3.3);
      std::vector<N_Vector> xf = x.Fixed(), xs = x.Serial();
      std::vector<N_Vector> zf = in_place ? xf : z.Fixed(), zs = in_place ? xs : z.Serial();
      ASSERT_EQ(N_VScaleVectorArray(n, c.data(), xf.data(), zf.data()), 0);
      ASSERT_EQ(N_VScaleVectorArray(n, c.data(), xs.data(), zs.data()), 0);
      for (int i = 0; i < n; ++i) ExpectSame(zf[i], zs[i], "scale vector array, " + tag + ", vector " + std::to_string(i));
    }
  }
}

bool SameOutcome(const Outcome& a, const Outcome& b) {
  if (a.kind != b.kind || a.steps != b.steps || a.rhs_evaluations != b.rhs_evaluations) return false;
  if (!SameBits(a.time_s, b.time_s)) return false;
  for (std::size_t i = 0; i < kStateSize; ++i) {
    if (!SameBits(a.state[i], b.state[i])) return false;
  }
  return true;
}

TEST(FixedVectorTest, ClosedLoopRunsMatchTheSerialVectorBitForBit) {
  Study study;
  ASSERT_TRUE(IsOk(LoadStudyFromFile(std::string(PERCH_SOURCE_DIR) + "/configs/paper_mc.yaml", &study)));
  const std::uint64_t samples = 24;
  const PerturbationDesign design(study.monte_carlo, samples, study.monte_carlo.seed);
  std::vector<Perturbation> perturbations = {Perturbation{}};  // the nominal case first
  for (std::uint64_t i = 0; i < samples; ++i) perturbations.push_back(design.Draw(i));

  SolverOptions adams = study.simulation.solver, bdf_dense = adams, bdf_klu = adams;
  bdf_dense.method = bdf_klu.method = IntegrationMethod::kBdf;
  bdf_klu.linear_solver = LinearSolverKind::kKlu;
  for (const SolverOptions& base : {adams, bdf_dense, bdf_klu}) {
    SolverOptions serial = base;
    serial.state_vector = StateVectorKind::kSerial;
    ASSERT_EQ(base.state_vector, StateVectorKind::kFixed);  // the default
    Simulator fixed_sim(base), serial_sim(serial);
    for (std::size_t k = 0; k < study.controllers.size(); ++k) {
      for (std::size_t i = 0; i < perturbations.size(); ++i) {
        const ClosedLoop loop = MakeClosedLoop(study, k, perturbations[i]);
        const State initial = MakeInitialState(study, k, perturbations[i]);
        const Outcome a = fixed_sim.Run(loop, initial, study.simulation.max_time_s);
        const Outcome b = serial_sim.Run(loop, initial, study.simulation.max_time_s);
        EXPECT_TRUE(SameOutcome(a, b)) << ToString(base.method) << "/" << ToString(base.linear_solver) << " "
                                       << study.controllers[k].name << " sample " << i << ": steps " << a.steps
                                       << " vs " << b.steps << ", t " << a.time_s << " vs " << b.time_s;
      }
    }
  }
}

}  // namespace
}  // namespace perch
