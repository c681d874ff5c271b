// Simulation falsification of what verify proves (issue 4): the continuous observer error dynamics
//   de/dt = d(tau_d)/dt - Y M(q)^-1 e                                   (docs/conventions.md section 6)
// integrated accurately (RK4, step 2e-4 s, h lambda_max ~ 0.004) along random trajectories inside
// the workspace must satisfy
//   - constant disturbances: V(t) <= V(0) exp(-2 alpha t) (1 + 1e-6), V = e^T X^T M(q) X e;
//   - |d(tau_d)/dt| <= kappa: |e(t)| <= b alpha |e(0)| exp(-alpha t) + b kappa at all times (the
//     envelope of the proof), so e enters the ultimate bound b kappa (within 1%) by a computable time
//     and stays there,
// and the same checks must fail for gains that break eq 8, at the state verify reports, so that
// these tests can fail.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>
#include <random>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "observer/chain.h"
#include "observer/dynamics.h"
#include "observer/io/builtin_models.h"
#include "tests/testing/test_certificates.h"
#include "tests/verify/verify_test_support.h"

namespace wg2::testing {
namespace {

constexpr int kTrajectories = 20;
constexpr double kStep = 2e-4;             // [s]
constexpr double kDecayTolerance = 1e-6;   // the (1 + 1e-6)
constexpr double kEnterTolerance = 0.01;   // "enters" the bound within 1%
constexpr double kKappa = 1.0;             // [N*m/s]; everything is linear in kappa

class MassMatrix2 {
 public:
  MassMatrix2() : chain_(MakeChain<double, 2>(BuiltinWg2Model())), data_(2) {}
  Eigen::Matrix2d operator()(const Eigen::Vector2d& q) {
    ComputeMassMatrix(chain_, q, &data_);
    return data_.M;
  }

 private:
  Chain2d chain_;
  DynamicsData<double, 2> data_;
};

// q_i(t) = c_i + sum_j a_ij sin(w_ij t + phi_ij), with sum_j a_ij <= half range and
// sum_j a_ij w_ij <= dq_max: inside the certified box at all times.
struct Trajectory {
  Eigen::Vector2d centre;
  Eigen::Matrix<double, 2, 2> amp, freq, phase;
  Eigen::Vector2d q(double t) const {
    Eigen::Vector2d out = centre;
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) out(i) += amp(i, j) * std::sin(freq(i, j) * t + phase(i, j));
    return out;
  }
};

Trajectory RandomTrajectory(const Certificate& c, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Trajectory tr;
  for (int i = 0; i < 2; ++i) {
    const double half = 0.5 * (c.q_max[i] - c.q_min[i]);
    tr.centre(i) = 0.5 * (c.q_max[i] + c.q_min[i]);
    const double share = unit(rng);
    for (int j = 0; j < 2; ++j) {
      const double part = j == 0 ? share : 1.0 - share;
      tr.amp(i, j) = 0.999 * half * part;
      // a w <= part dq_max, so the two terms together stay within dq_max.
      tr.freq(i, j) = tr.amp(i, j) > 0.0 ? 0.999 * part * c.dq_max[i] / tr.amp(i, j) * unit(rng) : 0.0;
      tr.phase(i, j) = 6.283185307179586 * unit(rng);
    }
  }
  return tr;
}

// d(tau_d)/dt = sum_j A_ij w_j cos(w_j t + phi_ij) with sum_j |A_ij| w_j <= kappa / sqrt(2), so
// |d(tau_d)/dt|_2 <= kappa.
struct Disturbance {
  Eigen::Matrix<double, 2, 3> amp, phase;
  Eigen::Vector3d freq;
  Eigen::Vector2d Rate(double t) const {
    Eigen::Vector2d out = Eigen::Vector2d::Zero();
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 3; ++j) out(i) += amp(i, j) * freq(j) * std::cos(freq(j) * t + phase(i, j));
    return out;
  }
};

Disturbance RandomDisturbance(std::mt19937_64& rng, double kappa) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Disturbance d;
  for (int j = 0; j < 3; ++j) d.freq(j) = 0.3 + 10.0 * unit(rng) * unit(rng);  // [rad/s]
  for (int i = 0; i < 2; ++i) {
    double total = 0.0;
    for (int j = 0; j < 3; ++j) {
      d.amp(i, j) = unit(rng) - 0.5;
      d.phase(i, j) = 6.283185307179586 * unit(rng);
      total += std::fabs(d.amp(i, j)) * d.freq(j);
    }
    d.amp.row(i) *= kappa / std::sqrt(2.0) / total;
  }
  return d;
}

using RateFunction = std::function<Eigen::Vector2d(double)>;
using PathFunction = std::function<Eigen::Vector2d(double)>;

// RK4 on de/dt = rate(t) - Y M(q(t))^-1 e; calls observe(t, e, M(q(t))) after every step.
void Integrate(const Eigen::Matrix2d& Y, const PathFunction& path, const RateFunction& rate,
               Eigen::Vector2d e, double duration,
               const std::function<void(double, const Eigen::Vector2d&, const Eigen::Matrix2d&)>& observe) {
  MassMatrix2 mass;
  auto f = [&](double t, const Eigen::Vector2d& x) -> Eigen::Vector2d {
    return rate(t) - Y * mass(path(t)).lu().solve(x);
  };
  const int steps = static_cast<int>(std::ceil(duration / kStep));
  for (int k = 0; k < steps; ++k) {
    const double t = k * kStep;
    const Eigen::Vector2d k1 = f(t, e);
    const Eigen::Vector2d k2 = f(t + 0.5 * kStep, e + 0.5 * kStep * k1);
    const Eigen::Vector2d k3 = f(t + 0.5 * kStep, e + 0.5 * kStep * k2);
    const Eigen::Vector2d k4 = f(t + kStep, e + kStep * k3);
    e += kStep / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    observe(t + kStep, e, mass(path(t + kStep)));
  }
}

double Lyapunov(const Eigen::Matrix2d& X, const Eigen::Matrix2d& M, const Eigen::Vector2d& e) {
  const Eigen::Vector2d u = X * e;
  return u.dot(M * u);
}

// The largest V(t) / (V(0) exp(-2 alpha t)) along the path, for a constant disturbance.
double WorstDecayRatio(const Eigen::Matrix2d& Y, double alpha, const PathFunction& path,
                       const Eigen::Vector2d& e0, double duration) {
  const Eigen::Matrix2d X = Y.inverse();
  MassMatrix2 mass;
  const double v0 = Lyapunov(X, mass(path(0.0)), e0);
  double worst = 0.0;
  Integrate(Y, path, [](double) { return Eigen::Vector2d::Zero(); }, e0, duration,
            [&](double t, const Eigen::Vector2d& e, const Eigen::Matrix2d& M) {
              worst = std::max(worst, Lyapunov(X, M, e) / (v0 * std::exp(-2.0 * alpha * t)));
            });
  return worst;
}

TEST(SimulationFalsification, VDecaysAtTheCertifiedRateForConstantDisturbances) {
  for (const NamedCertificate& c : Wg2Certificates()) {
    const VerifyReport report = Verify(BuiltinWg2Model(), c.certificate);
    ASSERT_TRUE(report.AllProven()) << report.Summary();
    const Eigen::Matrix2d Y = c.certificate.Y;
    std::mt19937_64 rng(101);
    std::normal_distribution<double> normal;
    double worst = 0.0;
    for (int k = 0; k < kTrajectories; ++k) {
      const Trajectory tr = RandomTrajectory(c.certificate, rng);
      // A constant disturbance tau_d and the observer started at 0: e(0) = tau_d.
      const Eigen::Vector2d e0(normal(rng), normal(rng));
      worst = std::max(worst, WorstDecayRatio(Y, c.certificate.alpha,
                                              [&](double t) { return tr.q(t); }, e0, 0.6));
    }
    std::cout << c.source << ": worst V(t) / (V(0) exp(-2 alpha t)) over " << kTrajectories
              << " trajectories = " << worst << " (alpha = " << c.certificate.alpha << ")\n";
    EXPECT_LE(worst, 1.0 + kDecayTolerance) << c.source;
  }
}

// Gains that break eq 8 for every Gamma > 0 (Y + Y^T - dM/dt is indefinite somewhere): verify
// refutes eq 8 at a state, and the decay check above fails when the error starts there along the
// bad direction.
TEST(SimulationFalsification, TheDecayCheckFailsForGainsThatBreakEq8) {
  const Certificate good = Wg2Certificates().back().certificate;
  Certificate bad = good;
  bad.Y *= 1e-3;
  RestateDerivedFields(BuiltinWg2Model(), &bad);
  const VerifyReport report = Verify(BuiltinWg2Model(), bad);
  const HypothesisResult h = Result(report, "eq8");
  ASSERT_EQ(h.status, HypothesisStatus::kRefuted) << h.reason;
  // A vertex velocity at the counterexample where Y + Y^T - dM/dt is indefinite and the path
  // q* + v t stays in the workspace for the 10 ms simulated.
  const double duration = 0.01;
  const Eigen::Vector2d q_star = h.counterexample_q;
  bool found = false;
  for (const Eigen::VectorXd& v : VelocityVertices(bad)) {
    const Eigen::Vector2d end = q_star + duration * v;
    if (!InBox(bad, end, v)) continue;
    const Eigen::Matrix2d s = bad.Y + bad.Y.transpose() - MassMatrixDot(BuiltinWg2Model(), q_star, v);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(s);
    if (!(eig.eigenvalues()(0) < 0.0)) continue;
    found = true;
    const Eigen::Vector2d e0 = bad.Y * eig.eigenvectors().col(0);  // u = X e0 is the bad direction
    const double worst = WorstDecayRatio(bad.Y, good.alpha, [&](double t) { return Eigen::Vector2d(q_star + t * v); },
                                         e0, duration);
    std::cout << "gains 1e-3 Y: V(t) / (V(0) exp(-2 alpha t)) reaches " << worst << " from "
              << q_star.transpose() << ", dq = " << v.transpose() << "\n";
    EXPECT_GT(worst, 1.0 + kDecayTolerance) << "the check can fail";
  }
  EXPECT_TRUE(found) << "no vertex velocity at the counterexample makes Y + Y^T - dM/dt indefinite";
}

struct BoundCheck {
  double worst_envelope = 0.0;  // max |e(t)| / (b alpha |e0| exp(-alpha t) + b kappa)
  double worst_after = 0.0;     // max |e(t)| / (b kappa) after the entry time
};

BoundCheck CheckUltimateBound(const Eigen::Matrix2d& Y, double alpha, double b, std::mt19937_64& rng,
                              const Certificate& c) {
  std::normal_distribution<double> normal;
  const Trajectory tr = RandomTrajectory(c, rng);
  const Disturbance d = RandomDisturbance(rng, kKappa);
  Eigen::Vector2d e0(normal(rng), normal(rng));
  e0 *= 5.0 * b * kKappa / e0.norm();  // outside the bound
  const double enter = std::log(alpha * e0.norm() / (kEnterTolerance * kKappa)) / alpha;
  BoundCheck out;
  Integrate(Y, [&](double t) { return tr.q(t); }, [&](double t) { return d.Rate(t); }, e0, enter + 1.0,
            [&](double t, const Eigen::Vector2d& e, const Eigen::Matrix2d&) {
              const double envelope = b * alpha * e0.norm() * std::exp(-alpha * t) + b * kKappa;
              out.worst_envelope = std::max(out.worst_envelope, e.norm() / envelope);
              if (t >= enter) out.worst_after = std::max(out.worst_after, e.norm() / (b * kKappa));
            });
  return out;
}

TEST(SimulationFalsification, TheErrorEntersAndStaysInTheUltimateBound) {
  for (const NamedCertificate& c : Wg2Certificates()) {
    const VerifyReport report = Verify(BuiltinWg2Model(), c.certificate);
    const double b = report.figures.ultimate_bound_per_kappa;
    ASSERT_LE(b, c.certificate.ultimate_bound_per_kappa);
    std::mt19937_64 rng(103);
    BoundCheck worst;
    for (int k = 0; k < kTrajectories; ++k) {
      const BoundCheck r = CheckUltimateBound(c.certificate.Y, report.alpha_proven, b, rng, c.certificate);
      worst.worst_envelope = std::max(worst.worst_envelope, r.worst_envelope);
      worst.worst_after = std::max(worst.worst_after, r.worst_after);
    }
    std::cout << c.source << ": ultimate bound " << b << " s x kappa; worst |e| / envelope "
              << worst.worst_envelope << ", worst |e| / (b kappa) after entry " << worst.worst_after << "\n";
    EXPECT_LE(worst.worst_envelope, 1.0) << c.source;
    EXPECT_LE(worst.worst_after, 1.0 + kEnterTolerance) << c.source;
  }
}

TEST(SimulationFalsification, TheBoundCheckFailsForGainsThatBreakEq8) {
  const Certificate good = Wg2Certificates().back().certificate;
  const VerifyReport report = Verify(BuiltinWg2Model(), good);
  Eigen::Matrix2d bad = 1e-3 * good.Y;
  std::mt19937_64 rng(105);
  double worst_after = 0.0;
  for (int k = 0; k < 5; ++k) {
    worst_after = std::max(worst_after, CheckUltimateBound(bad, report.alpha_proven,
                                                           report.figures.ultimate_bound_per_kappa,
                                                           rng, good).worst_after);
  }
  std::cout << "gains 1e-3 Y: worst |e| / (b kappa) after entry " << worst_after << "\n";
  EXPECT_GT(worst_after, 1.0 + kEnterTolerance) << "the check can fail";
}

}  // namespace
}  // namespace wg2::testing
