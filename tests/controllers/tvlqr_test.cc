// TVLQR: the Riccati solution against the closed form of a time-invariant case, gains along the
// plan, the infinite-horizon terminal cost against the algebraic Riccati equation solved here, the
// nominal closed loop landing at the planned contact, and the accuracy target at the default
// solver tolerance.
#include "controllers/tvlqr.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <memory>
#include <numbers>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "engine/monte_carlo.h"
#include "engine/run.h"
#include "engine/study/study_reader.h"
#include "tests/status_testing.h"

namespace perch {
namespace {

Study LoadOrDie(const std::string& yaml) {
  Study study;
  EXPECT_TRUE(IsOk(LoadStudyFromText(yaml, "tvlqr.yaml", &study)));
  return study;
}

TEST(TvlqrTest, TerminalGainIsTheClosedFormOfTheTerminalWeight) {
  // At t = T_est, S = Q_f = scale * Q exactly, so K = R^-1 B' Q_f. At theta = pi/2 the thrust acts
  // along -x: B's thrust column is -1/m in the U row, so K_thrust,U = -(dev_F^2 / m) * scale / u_err^2;
  // the moment column is 1/I in the q row: K_moment,q = (dev_M^2 / I) * scale / q_err^2.
  const Study study = LoadOrDie(
      "controllers: [{name: L, type: tvlqr, u_error_mps: 0.2, q_error_radps: 0.5, thrust_deviation_N: 1.0, "
      "moment_deviation_Nm: 0.05, terminal_cost: scaled_state_weight, terminal_weight_scale: 10}]");
  const auto* lqr = dynamic_cast<const TvlqrController*>(study.controllers[0].controller.get());
  ASSERT_NE(lqr, nullptr);
  const TvlqrController::Gain g = lqr->GainAt(study.plan.duration_s());
  const double m = study.vehicle.mass_kg, inertia = study.vehicle.inertia_kgm2;
  EXPECT_NEAR(g[3], -(1.0 / m) * 10.0 / (0.2 * 0.2), 1e-9 * (10.0 / (0.2 * 0.2) / m));
  EXPECT_NEAR(g[6 + 5], (0.05 * 0.05 / inertia) * 10.0 / (0.5 * 0.5), 1e-9 * (0.05 * 0.05 / inertia) * 40.0);
  EXPECT_NEAR(g[6 + 0], 0.0, 1e-12);  // no moment from an x error at the terminal weight
}

TEST(TvlqrTest, GainAtTheStartAgreesWithAnIndependentRk4RiccatiIntegration) {
  // The test's own fixed-step RK4 of -dS/dt = A'S + SA - S B R^-1 B' S + Q, with A and B derived here
  // from the plan (independently of the controller's code), 20000 steps backward from Q_f = 10 Q.
  const Study study = LoadOrDie("controllers: [{name: L, type: tvlqr, terminal_cost: scaled_state_weight}]");
  const auto* lqr = dynamic_cast<const TvlqrController*>(study.controllers[0].controller.get());
  ASSERT_NE(lqr, nullptr);
  const TvlqrOptions o;
  const double m = study.vehicle.mass_kg, inertia = study.vehicle.inertia_kgm2;
  using M6 = Eigen::Matrix<double, 6, 6>;
  const double err[6] = {o.x_error_m, o.z_error_m, o.pitch_error_rad, o.u_error_mps, o.w_error_mps, o.q_error_radps};
  M6 q = M6::Zero();
  for (int i = 0; i < 6; ++i) q(i, i) = 1.0 / (err[i] * err[i]);
  Eigen::Matrix2d r_inv = Eigen::Matrix2d::Zero();
  r_inv(0, 0) = o.thrust_deviation_N * o.thrust_deviation_N;
  r_inv(1, 1) = o.moment_deviation_Nm * o.moment_deviation_Nm;
  auto ab = [&](double t, M6* a, Eigen::Matrix<double, 6, 2>* b) {
    const ReferencePoint r = study.plan.AtTime(t);
    const double g = r.thrust_N / m;
    a->setZero();
    (*a)(0, 3) = (*a)(1, 4) = (*a)(2, 5) = 1.0;
    (*a)(3, 2) = -g * std::cos(r.pitch_rad);
    (*a)(4, 2) = -g * std::sin(r.pitch_rad);
    b->setZero();
    (*b)(3, 0) = -std::sin(r.pitch_rad) / m;
    (*b)(4, 0) = std::cos(r.pitch_rad) / m;
    (*b)(5, 1) = 1.0 / inertia;
  };
  auto minus_sdot = [&](double t, const M6& s) {
    M6 a;
    Eigen::Matrix<double, 6, 2> b;
    ab(t, &a, &b);
    return M6(a.transpose() * s + s * a - s * b * r_inv * b.transpose() * s + q);
  };
  const double T = study.plan.duration_s();
  const int steps = 20000;
  const double h = T / steps;
  M6 s = o.terminal_weight_scale * q;
  for (int k = 0; k < steps; ++k) {  // t goes from T down to 0: dS/d(-t) = minus_sdot
    const double t = T - k * h;
    const M6 k1 = minus_sdot(t, s);
    const M6 k2 = minus_sdot(t - h / 2, s + h / 2 * k1);
    const M6 k3 = minus_sdot(t - h / 2, s + h / 2 * k2);
    const M6 k4 = minus_sdot(t - h, s + h * k3);
    s += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  M6 a;
  Eigen::Matrix<double, 6, 2> b;
  ab(0.0, &a, &b);
  const Eigen::Matrix<double, 2, 6> k_ref = r_inv * b.transpose() * s;
  const TvlqrController::Gain g = lqr->GainAt(0.0);
  for (int row = 0; row < 2; ++row) {
    for (int col = 0; col < 6; ++col) {
      // CVODES runs at rtol 1e-9 against the RK4's ~1e-12: agreement to 1e-6 relative to the
      // row's largest entry.
      const double scale = k_ref.row(row).cwiseAbs().maxCoeff();
      EXPECT_NEAR(g[row * 6 + col], k_ref(row, col), 1e-6 * scale) << row << "," << col;
    }
  }
}

TEST(TvlqrTest, InfiniteHorizonTerminalGainSolvesTheAlgebraicRiccatiEquation) {
  // terminal_cost: infinite_horizon: S(T_est) = S_inf of A'S + SA - S B R^-1 B' S + Q = 0 at the
  // plan's end. Solved here independently from the stable invariant subspace of the Hamiltonian
  // [A, -B R^-1 B'; -Q, -A'] (S = X2 X1^-1), with A and B at theta = pi/2 written out by hand.
  const Study study = LoadOrDie("controllers: [{name: L, type: tvlqr, terminal_cost: infinite_horizon}]");
  const auto* lqr = dynamic_cast<const TvlqrController*>(study.controllers[0].controller.get());
  ASSERT_NE(lqr, nullptr);
  const TvlqrOptions o;  // the weights' defaults, as in the study
  const double m = study.vehicle.mass_kg, inertia = study.vehicle.inertia_kgm2;
  const ReferencePoint end = study.plan.AtTime(study.plan.duration_s());
  using M6 = Eigen::Matrix<double, 6, 6>;
  M6 a = M6::Zero(), q = M6::Zero();
  Eigen::Matrix<double, 6, 2> b = Eigen::Matrix<double, 6, 2>::Zero();
  a(0, 3) = a(1, 4) = a(2, 5) = 1.0;
  a(3, 2) = -end.thrust_N / m * std::cos(end.pitch_rad);
  a(4, 2) = -end.thrust_N / m * std::sin(end.pitch_rad);
  b(3, 0) = -std::sin(end.pitch_rad) / m;
  b(4, 0) = std::cos(end.pitch_rad) / m;
  b(5, 1) = 1.0 / inertia;
  const double err[6] = {o.x_error_m, o.z_error_m, o.pitch_error_rad, o.u_error_mps, o.w_error_mps, o.q_error_radps};
  for (int i = 0; i < 6; ++i) q(i, i) = 1.0 / (err[i] * err[i]);
  Eigen::Matrix2d r_inv = Eigen::Matrix2d::Zero();
  r_inv(0, 0) = o.thrust_deviation_N * o.thrust_deviation_N;
  r_inv(1, 1) = o.moment_deviation_Nm * o.moment_deviation_Nm;
  Eigen::Matrix<double, 12, 12> h;
  h << a, -b * r_inv * b.transpose(), -q, -a.transpose();
  const Eigen::EigenSolver<Eigen::Matrix<double, 12, 12>> eigen(h);
  Eigen::Matrix<std::complex<double>, 12, 6> stable;
  int count = 0;
  for (int i = 0; i < 12; ++i) {
    if (eigen.eigenvalues()[i].real() < 0.0 && count < 6) stable.col(count++) = eigen.eigenvectors().col(i);
  }
  ASSERT_EQ(count, 6);
  const Eigen::Matrix<std::complex<double>, 6, 6> x1 = stable.topRows(6), x2 = stable.bottomRows(6);
  const M6 s = (x2 * x1.inverse()).real();
  const Eigen::Matrix<double, 2, 6> k_ref = r_inv * b.transpose() * s;
  const TvlqrController::Gain g = lqr->GainAt(study.plan.duration_s());
  for (int row = 0; row < 2; ++row) {
    const double scale = k_ref.row(row).cwiseAbs().maxCoeff();
    for (int col = 0; col < 6; ++col) {
      // The controller's S_inf is a 60 s Riccati flow at rtol 1e-9: agreement to 1e-6 of the row.
      EXPECT_NEAR(g[row * 6 + col], k_ref(row, col), 1e-6 * scale) << row << "," << col;
    }
  }
}

// Worst contact-speed difference (m/s) between the default solver and an rtol 1e-10 run (the
// benchmark's reference, docs/performance.md) of configs/paper_mc.yaml's controller `name` at
// TvlqrOptions{} but for `indexing`, over `samples`; also checks that no outcome or success flips.
double WorstDefaultToleranceError(const std::string& name, ReferenceIndexing indexing,
                                  const std::vector<std::uint64_t>& samples, int* contacts) {
  Study study;
  EXPECT_TRUE(IsOk(LoadStudyFromFile(std::string(PERCH_SOURCE_DIR) + "/configs/paper_mc.yaml", &study)));
  std::size_t k = study.controllers.size();
  for (std::size_t i = 0; i < study.controllers.size(); ++i) {
    if (study.controllers[i].name == name) k = i;
  }
  EXPECT_LT(k, study.controllers.size());
  if (k == study.controllers.size()) return 1.0;
  TvlqrOptions options;  // the shipped defaults
  options.indexing = indexing;
  study.controllers[k].controller = std::make_shared<TvlqrController>(options, study.vehicle, study.plan);
  SampleSource draw;
  std::vector<PerturbationTarget> columns;
  EXPECT_TRUE(IsOk(MakeSampleSource(study, 256, &draw, &columns)));
  Study tight = study;
  tight.simulation.solver.relative_tolerance = 1e-10;
  tight.simulation.solver.absolute_tolerance = 1e-12;
  tight.simulation.solver.max_order = 0;
  tight.simulation.solver.nonlinear_convergence_coefficient = 0.0;
  tight.simulation.solver.max_steps = 10000000;
  Simulator default_sim(study.simulation.solver), tight_sim(tight.simulation.solver);
  double worst_mps = 0.0;
  *contacts = 0;
  for (const std::uint64_t i : samples) {
    const Perturbation p = draw(i);
    const RunResult run = RunOne(study, k, p, i, &default_sim);
    const RunResult ref = RunOne(tight, k, p, i, &tight_sim);
    EXPECT_EQ(run.outcome.kind, ref.outcome.kind) << name << " sample " << i;
    EXPECT_EQ(run.verdict.success, ref.verdict.success) << name << " sample " << i;
    if (run.outcome.kind == OutcomeKind::kContact && ref.outcome.kind == OutcomeKind::kContact) {
      ++*contacts;
      worst_mps = std::max(worst_mps, std::abs(run.outcome.state[kU] - ref.outcome.state[kU]));
    }
  }
  return worst_mps;
}

std::vector<std::uint64_t> FirstSamplesAnd(std::initializer_list<std::uint64_t> more) {
  std::vector<std::uint64_t> samples;
  for (std::uint64_t i = 0; i < 24; ++i) samples.push_back(i);
  samples.insert(samples.end(), more);
  return samples;
}

TEST(TvlqrTest, DefaultsMeetTheAccuracyTargetAtTheDefaultTolerance) {
  // docs/performance.md's accuracy target for both TVLQR variants of configs/paper_mc.yaml at their
  // defaults: worst contact-speed error <= 1e-4 m/s against an rtol 1e-10 run, no outcome or
  // success flipped, on the first 24 samples and the ones the old defaults missed most. With the
  // old terminal cost (Q_f = 10 Q) LQR is 8.7e-4 m/s off on the first 24 and 2.0e-3 on sample 152,
  // LQR-x 1.2e-4 and 4.8e-3 (sample 123); with S_inf but t(x) followed after T_est, LQR-x's sample
  // 181 tumbles and lands 4.2e-3 m/s off. Now: 9.2e-5 (LQR, sample 5) and 8.4e-5 (LQR-x).
  int contacts = 0;
  EXPECT_LE(WorstDefaultToleranceError("LQR", ReferenceIndexing::kTime, FirstSamplesAnd({152}), &contacts), 1e-4);
  EXPECT_GE(contacts, 20);
  EXPECT_LE(WorstDefaultToleranceError("LQR-x", ReferenceIndexing::kPosition, FirstSamplesAnd({123, 181}), &contacts),
            1e-4);
  EXPECT_GE(contacts, 15);
}

TEST(TvlqrTest, PositionIndexingHoldsTheGoalAfterThePlansEnd) {
  const Study study = LoadOrDie("controllers: [{name: L, type: tvlqr, indexing: position}]");
  const auto& lqr = dynamic_cast<const TvlqrController&>(*study.controllers[0].controller);
  const double t_end = study.plan.duration_s();
  State s = MakeInitialState(study, 0, Perturbation{});
  s[kX] = study.plan.AtTime(0.5 * t_end).x_m;  // a late vehicle: halfway in x
  EXPECT_NEAR(lqr.ReferenceTimeAt(0.9 * t_end, s, study.plan), 0.5 * t_end, 1e-6);  // before T_est: t(x)
  EXPECT_DOUBLE_EQ(lqr.ReferenceTimeAt(1.2 * t_end, s, study.plan), t_end);        // after: the goal
  s[kX] = study.plan.contact().x_m + 0.01;  // past the plan's end x: t(x) again
  EXPECT_GT(lqr.ReferenceTimeAt(1.2 * t_end, s, study.plan), t_end);
}

TEST(TvlqrTest, NominalCaseLandsAtThePlannedContactInBothIndexings) {
  const Study study = LoadOrDie(R"(
controllers:
  - {name: LQR-t, type: tvlqr, indexing: time}
  - {name: LQR-x, type: tvlqr, indexing: position}
)");
  Simulator simulator(study.simulation.solver);
  for (std::size_t k = 0; k < 2; ++k) {
    const RunResult r = RunOne(study, k, Perturbation{}, 0, &simulator);
    ASSERT_EQ(r.outcome.kind, OutcomeKind::kContact) << study.controllers[k].name;
    // Tolerances: the LQR model omits the 50 ms motor lag (compensated in feedforward only), so
    // the nominal run lands within a few ms and cm/s of the plan, not exactly on it.
    EXPECT_NEAR(r.outcome.time_s, study.plan.duration_s(), 0.01);
    EXPECT_NEAR(r.outcome.state[kU], study.plan.contact().u_mps, 0.05);
    EXPECT_NEAR(r.outcome.state[kW], 0.0, 0.05);
    EXPECT_NEAR(r.outcome.state[kPitch], std::numbers::pi / 2, 0.03);
    EXPECT_NEAR(r.outcome.state[kZ], study.plan_options.target_z_m, 0.01);
    EXPECT_TRUE(r.verdict.success) << study.controllers[k].name;
  }
}

TEST(TvlqrTest, PositionIndexingLooksUpThePlanAtTheCurrentX) {
  const Study study = LoadOrDie("controllers: [{name: L, type: tvlqr, indexing: position}]");
  State s = MakeInitialState(study, 0, Perturbation{});
  s[kX] += 0.1;  // ahead of the plan's start
  const ControlOutput out = study.controllers[0].controller->Compute(0.0, s, study.plan);
  EXPECT_NEAR(out.reference.x_m, s[kX], 1e-9);
  EXPECT_GT(out.reference.time_s, 0.0);
}

TEST(TvlqrTest, RejectsNonPositiveWeights) {
  Study study;
  std::string error;
  EXPECT_TRUE(IsBadInput(LoadStudyFromText("controllers: [{name: L, type: tvlqr, z_error_m: 0}]", "bad.yaml", &study), &error));
  EXPECT_NE(error.find("bad.yaml:1"), std::string::npos) << error;
  EXPECT_NE(error.find("z_error_m > 0"), std::string::npos) << error;
}

TEST(TvlqrTest, RejectsAnUnknownTerminalCost) {
  Study study;
  std::string error;
  EXPECT_TRUE(IsBadInput(LoadStudyFromText("controllers: [{name: L, type: tvlqr, terminal_cost: riccati}]", "bad.yaml", &study), &error));
  EXPECT_NE(error.find("terminal_cost"), std::string::npos) << error;
  EXPECT_NE(error.find("riccati"), std::string::npos) << error;
  EXPECT_NE(error.find("infinite_horizon"), std::string::npos) << error;  // the accepted values
}

}  // namespace
}  // namespace perch
