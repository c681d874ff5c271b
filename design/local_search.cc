// Lower bounds by real evaluations (branch_and_bound.h): a grid, then Ceres' gradient solver.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <utility>

#include <ceres/gradient_problem.h>
#include <ceres/gradient_problem_solver.h>
#include <Eigen/Eigenvalues>

#include "design/box_samples.h"
#include "design/branch_and_bound.h"
#include "observer/math/constants.h"
#include "observer/math/dense_eigen.h"

namespace wg2 {
namespace {

constexpr int kMaxGridPoints = 2500;
constexpr int kCeresIterations = 100;
// Starting points are pulled this far inside the box: q = c + h sin(t) has a zero derivative at
// the faces, where a start would not move.
constexpr double kInsideFraction = 1.0 - 1e-6;

// -lambda_max(A_l(q)) with q_k = c_k + h_k sin(t_k) for the split coordinates: an unconstrained
// smooth problem whose minima are the maxima of lambda_max over the box. Gradient by
// Hellmann-Feynman: d lambda / dq_k = u^T (dA/dq_k) u for a simple eigenvalue with unit vector u.
class NegativeLambdaMax : public ceres::FirstOrderFunction {
 public:
  NegativeLambdaMax(MatrixFamily* family, int member, Eigen::VectorXd q, std::vector<int> split,
                    Eigen::VectorXd c, Eigen::VectorXd h, Eigen::VectorXd lo, Eigen::VectorXd hi)
      : family_(family),
        member_(member),
        q_(std::move(q)),
        split_(std::move(split)),
        c_(std::move(c)),
        h_(std::move(h)),
        lo_(std::move(lo)),
        hi_(std::move(hi)) {}

  Eigen::VectorXd PointOf(const double* t) const {
    Eigen::VectorXd q = q_;
    for (std::size_t s = 0; s < split_.size(); ++s) {
      // Clamped: c + h sin(t) can round one ulp beyond the box.
      q(split_[s]) = std::clamp(c_(s) + h_(s) * std::sin(t[s]), lo_(split_[s]), hi_(split_[s]));
    }
    return q;
  }

  bool Evaluate(const double* t, double* cost, double* gradient) const override {
    const Eigen::VectorXd q = PointOf(t);
    const FamilyValues at_q = family_->Evaluate(q, split_, gradient != nullptr);
    const Eigen::MatrixXd& a = at_q.values[member_];
    if (!a.allFinite()) return false;
    SymmetricEigenSolver eig = SymmetricEigen(a);
    const Eigen::Index top = a.rows() - 1;
    *cost = -eig.eigenvalues()(top);
    if (gradient != nullptr) {
      const Eigen::VectorXd u = eig.eigenvectors().col(top);
      for (std::size_t s = 0; s < split_.size(); ++s) {
        const double dlambda = u.dot(at_q.gradients[member_][s] * u);
        gradient[s] = -dlambda * h_(s) * std::cos(t[s]);
      }
    }
    return true;
  }

  int NumParameters() const override { return static_cast<int>(split_.size()); }

 private:
  MatrixFamily* family_;
  int member_;
  Eigen::VectorXd q_;
  std::vector<int> split_;
  Eigen::VectorXd c_, h_;
  Eigen::VectorXd lo_, hi_;  // the box, all coordinates
};

struct Candidate {
  double value;
  int member;
  Eigen::VectorXd q;
};

}  // namespace

double EvaluateMaximum(MatrixFamily& family, const Eigen::VectorXd& q,
                       const std::vector<int>& split, int* member) {
  const std::vector<Eigen::MatrixXd> values = family.Evaluate(q, split, false).values;
  double best = -kInf;
  for (std::size_t l = 0; l < values.size(); ++l) {
    const double v = LambdaMax(values[l]);
    if (v > best) {
      best = v;
      if (member != nullptr) *member = static_cast<int>(l);
    }
  }
  return best;
}

LocalSearchResult SearchMaximum(MatrixFamily& family, const Eigen::VectorXd& lo,
                                const Eigen::VectorXd& hi, const std::vector<int>& split,
                                int starts) {
  const int d = static_cast<int>(split.size());
  const Eigen::VectorXd centre = 0.5 * (lo + hi);
  Eigen::VectorXd c(d), h(d);
  for (int s = 0; s < d; ++s) {
    c(s) = centre(split[s]);
    h(s) = 0.5 * (hi(split[s]) - lo(split[s]));
  }
  // Grid: g points per split coordinate (faces included), or random points beyond kMaxGridPoints.
  int g = 1;
  if (d > 0) {
    g = static_cast<int>(std::floor(std::pow(static_cast<double>(kMaxGridPoints), 1.0 / d)));
    g = std::min(g, 65);
  }
  const std::vector<Eigen::VectorXd> points =
      d == 0 || g >= 2 ? BoxGrid(lo, hi, split, g) : BoxRandomPoints(lo, hi, split, kMaxGridPoints, 20150901);
  std::vector<Candidate> candidates;
  candidates.reserve(points.size());
  for (const Eigen::VectorXd& q : points) {
    int member = 0;
    const double v = EvaluateMaximum(family, q, split, &member);
    if (std::isfinite(v)) candidates.push_back({v, member, q});
  }
  LocalSearchResult result;
  if (candidates.empty()) {
    result.q = centre;
    return result;
  }
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& a, const Candidate& b) { return a.value > b.value; });
  result.value = candidates[0].value;
  result.q = candidates[0].q;
  result.member = candidates[0].member;
  const int refinements = std::min<int>(starts, static_cast<int>(candidates.size()));
  if (d == 0) return result;
  ceres::GradientProblemSolver::Options solver_options;
  solver_options.max_num_iterations = kCeresIterations;
  solver_options.function_tolerance = 1e-15;
  solver_options.gradient_tolerance = 1e-15;
  solver_options.parameter_tolerance = 1e-15;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  for (int r = 0; r < refinements; ++r) {
    const Candidate& start = candidates[r];
    std::vector<double> t(d);
    for (int s = 0; s < d; ++s) {
      const double x = h(s) > 0.0 ? (start.q(split[s]) - c(s)) / h(s) : 0.0;
      t[s] = std::asin(std::clamp(x, -kInsideFraction, kInsideFraction));
    }
    auto* function = new NegativeLambdaMax(&family, start.member, start.q, split, c, h, lo, hi);
    ceres::GradientProblem problem(function);  // takes ownership of function
    ceres::GradientProblemSolver::Summary summary;
    ceres::Solve(solver_options, problem, t.data(), &summary);
    const Eigen::VectorXd q = function->PointOf(t.data());
    int member = 0;
    const double v = EvaluateMaximum(family, q, split, &member);
    if (std::isfinite(v) && v > result.value) {
      result.value = v;
      result.q = q;
      result.member = member;
    }
  }
  return result;
}

}  // namespace wg2
