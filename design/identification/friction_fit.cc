#include "design/identification/friction_fit.h"

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>

#include <ceres/ceres.h>

#include "design/identification/option_checks.h"
#include "design/identification/parametric_friction.h"
#include "design/identification/robust_statistics.h"
#include "observer/format.h"
#include "observer/friction.h"
#include "observer/io/input_error.h"
#include "observer/math/constants.h"

namespace wg2 {
namespace {

// Standard errors from the Jacobian at the solution: a dense SVD that tolerates the rank-deficient
// directions of a piece with few points (their variances come out as NaN instead of failing).
ceres::Covariance::Options CovarianceOptions() {
  ceres::Covariance::Options options;
  options.algorithm_type = ceres::DENSE_SVD;
  options.null_space_rank = -1;
  options.min_reciprocal_condition_number = 1e-14;
  return options;
}


struct LineResidual {
  double v, f;
  template <typename T>
  bool operator()(const T* line, T* r) const {
    r[0] = PieceTorque(line[0], line[1], v) - T(f);
    return true;
  }
};

struct SmoothResidual {
  double v, f;
  template <typename T>
  bool operator()(const T* coulomb, const T* stiction, const T* stribeck, const T* smoothing,
                  const T* viscous, T* r) const {
    r[0] = SmoothTorque(coulomb[0], stiction[0], stribeck[0], smoothing[0], viscous[0], v) - T(f);
    return true;
  }
};

ceres::Solver::Options SolverOptions(const FrictionFitOptions& options) {
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::DENSE_QR;
  o.max_num_iterations = options.max_iterations;
  o.max_solver_time_in_seconds = options.time_limit_seconds;
  o.function_tolerance = 1e-14;
  o.gradient_tolerance = 1e-16;
  o.parameter_tolerance = 1e-14;
  o.logging_type = ceres::SILENT;
  o.minimizer_progress_to_stdout = false;
  o.num_threads = 1;
  return o;
}

bool Converged(const ceres::Solver::Summary& s) {
  return s.termination_type == ceres::CONVERGENCE || s.termination_type == ceres::USER_SUCCESS;
}

double MaxAbsFriction(const std::vector<FrictionPoint>& points) {
  double m = 0.0;
  for (const FrictionPoint& p : points) m = std::max(m, std::abs(p.friction));
  return m;
}

// Huber delta from least-squares residuals r with p parameters (see the header).
double AutoLossScale(const std::vector<double>& r, int p, double floor) {
  std::vector<double> a(r.size());
  for (size_t i = 0; i < r.size(); ++i) a[i] = std::abs(r[i]);
  const double n = static_cast<double>(r.size());
  const double correction = n > p ? std::sqrt(n / (n - p)) : 1.0;
  return kHuberEfficiency * std::max(kMadToSigma * Median(a) * correction, floor);
}

// s^2 = sum w_i r_i^2 / (n - p) with the Huber weights (delta 0: least squares); NaN if n <= p.
double ResidualVariance(const std::vector<double>& r, int p, double delta) {
  const int n = static_cast<int>(r.size());
  if (n <= p) return kNaN;
  double sum = 0.0;
  for (double x : r) {
    const double w = (delta > 0.0 && std::abs(x) > delta) ? delta / std::abs(x) : 1.0;
    sum += w * x * x;
  }
  return sum / (n - p);
}

std::string PieceRange(const std::vector<double>& b, size_t k) {
  if (b.empty()) return "all dq";
  if (k == 0) return "dq < " + FormatNumber(b[0], 4);
  if (k == b.size()) return "dq > " + FormatNumber(b.back(), 4);
  return FormatNumber(b[k - 1], 4) + " < dq < " + FormatNumber(b[k], 4);
}

// ---- piecewise ----------------------------------------------------------------------------------

struct PieceSolve {
  bool ok = false;  // every piece has enough points
  std::vector<std::array<double, 2>> lines;
  std::vector<Eigen::Matrix2d> covariance;  // unscaled (J^T J)^-1 blocks
  bool covariance_ok = false;
  std::vector<double> residuals;
  double cost = 0.0;
  int iterations = 0;
  bool converged = true;
};

int ZeroPiece(const std::vector<double>& breakpoints) {
  for (double b : breakpoints) {
    if (b == 0.0) return -1;
  }
  PiecewiseLinearFriction f;
  f.breakpoints = breakpoints;
  return static_cast<int>(FrictionPieceIndex(f, 0.0));
}

std::vector<int> AssignPieces(const std::vector<FrictionPoint>& points,
                              const std::vector<double>& breakpoints) {
  PiecewiseLinearFriction f;
  f.breakpoints = breakpoints;
  std::vector<int> piece(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    piece[i] = static_cast<int>(FrictionPieceIndex(f, points[i].velocity));
  }
  return piece;
}

// Points per piece, and whether every piece can determine its line.
bool EnoughPoints(const std::vector<int>& piece, size_t pieces, int zero_piece,
                  std::vector<int>* counts) {
  counts->assign(pieces, 0);
  for (int k : piece) ++(*counts)[k];
  for (size_t k = 0; k < pieces; ++k) {
    const int need = static_cast<int>(k) == zero_piece ? 1 : 2;
    if ((*counts)[k] < need) return false;
  }
  return true;
}

PieceSolve SolvePieces(const std::vector<FrictionPoint>& points,
                       const std::vector<double>& breakpoints, double delta,
                       const FrictionFitOptions& options, bool covariance,
                       const std::vector<std::array<double, 2>>* start = nullptr) {
  PieceSolve out;
  const size_t pieces = breakpoints.size() + 1;
  const int zero_piece = ZeroPiece(breakpoints);
  const std::vector<int> piece = AssignPieces(points, breakpoints);
  std::vector<int> counts;
  if (!EnoughPoints(piece, pieces, zero_piece, &counts)) return out;
  out.ok = true;
  out.lines.assign(pieces, {0.0, 0.0});
  if (start != nullptr && start->size() == pieces) out.lines = *start;
  if (zero_piece >= 0) out.lines[zero_piece][1] = 0.0;

  ceres::Problem::Options problem_options;
  ceres::Problem problem(problem_options);
  for (size_t k = 0; k < pieces; ++k) {
    problem.AddParameterBlock(out.lines[k].data(), 2);
    if (static_cast<int>(k) == zero_piece) {
      problem.SetManifold(out.lines[k].data(), new ceres::SubsetManifold(2, {1}));
    }
  }
  for (size_t i = 0; i < points.size(); ++i) {
    auto* cost = new ceres::AutoDiffCostFunction<LineResidual, 1, 2>(
        new LineResidual{points[i].velocity, points[i].friction});
    ceres::LossFunction* loss = delta > 0.0 ? new ceres::HuberLoss(delta) : nullptr;
    problem.AddResidualBlock(cost, loss, out.lines[piece[i]].data());
  }
  ceres::Solver::Summary summary;
  ceres::Solve(SolverOptions(options), &problem, &summary);
  out.cost = summary.final_cost;
  out.iterations = summary.iterations.size();
  out.converged = Converged(summary);
  out.residuals.resize(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const auto& l = out.lines[piece[i]];
    out.residuals[i] = l[0] * points[i].velocity + l[1] - points[i].friction;
  }
  if (covariance) {
    ceres::Covariance cov(CovarianceOptions());
    std::vector<std::pair<const double*, const double*>> blocks;
    for (size_t k = 0; k < pieces; ++k) blocks.emplace_back(out.lines[k].data(), out.lines[k].data());
    out.covariance.assign(pieces, Eigen::Matrix2d::Constant(kNaN));
    if (cov.Compute(blocks, &problem)) {
      out.covariance_ok = true;
      for (size_t k = 0; k < pieces; ++k) {
        Eigen::Matrix<double, 2, 2, Eigen::RowMajor> c;
        cov.GetCovarianceBlock(out.lines[k].data(), out.lines[k].data(), c.data());
        out.covariance[k] = c;
      }
    }
  }
  return out;
}

std::vector<double> SortedVelocities(const std::vector<FrictionPoint>& points) {
  std::vector<double> v;
  for (const FrictionPoint& p : points) v.push_back(p.velocity);
  std::sort(v.begin(), v.end());
  return v;
}

// Midpoints of the gaps between consecutive distinct point velocities.
std::vector<double> GapMidpoints(const std::vector<double>& sorted) {
  std::vector<double> g;
  for (size_t i = 0; i + 1 < sorted.size(); ++i) {
    if (sorted[i + 1] > sorted[i]) g.push_back(0.5 * (sorted[i] + sorted[i + 1]));
  }
  return g;
}

void RequireIncreasing(const std::vector<double>& b) {
  for (size_t i = 0; i < b.size(); ++i) {
    if (!std::isfinite(b[i])) throw InputError("", 0, "--breakpoints", "must be finite numbers");
    if (i > 0 && !(b[i] > b[i - 1])) {
      throw InputError("", 0, "--breakpoints",
                       "must increase strictly, got " + FormatNumber(b[i - 1]) + " then " + FormatNumber(b[i]));
    }
  }
}

[[noreturn]] void TooFewPoints(const std::vector<FrictionPoint>& points,
                               const std::vector<double>& breakpoints, const std::string& what) {
  const std::vector<int> piece = AssignPieces(points, breakpoints);
  std::vector<int> counts;
  const int zero_piece = ZeroPiece(breakpoints);
  EnoughPoints(piece, breakpoints.size() + 1, zero_piece, &counts);
  std::string detail;
  bool negative_short = false;  // a piece of negative velocities lacks points
  for (size_t k = 0; k < counts.size(); ++k) {
    detail += (k ? ", " : "") + PieceRange(breakpoints, k) + ": " + std::to_string(counts[k]);
    const int needed = static_cast<int>(k) == zero_piece ? 1 : 2;
    if (counts[k] < needed && k < breakpoints.size() && breakpoints[k] <= 0.0) negative_short = true;
  }
  throw InputError("", 0, "--breakpoints",
                   what + ": every piece needs 2 friction points (1 for the piece through the "
                          "origin); points per piece: " + detail +
                       ". Add runs at those velocities or change the breakpoints" +
                       (negative_short ? " (a constant-velocity run's negative plateau is its way back: "
                                         "its duration must cover it, design/identification/README.md)"
                                       : ""));
}

// The fit's quality on its points, and the progress line.
void FinishFit(const std::vector<FrictionPoint>& points, const FrictionFitOptions& options,
               const char* form, FrictionFit* fit) {
  const FitQuality q = EvaluateFit(points, [fit](double v) { return fit->Evaluate(v); },
                                   options.near_zero_speed);
  fit->rms = q.rms;
  fit->rms_near_zero = q.rms_near_zero;
  fit->points_near_zero = q.points_near_zero;
  if (options.progress) {
    std::fprintf(stderr, "[identify] %s fit: %d points, %d Ceres iterations, rms %.3g N*m\n", form,
                 fit->points, fit->iterations, fit->rms);
  }
}

// ---- the piecewise fit --------------------------------------------------------------------------

void CheckPiecewiseInputs(const std::vector<FrictionPoint>& points, FrictionForm form,
                          const PiecewiseStructure& structure, const FrictionFitOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("", 0, "", why);
  if (form == FrictionForm::kSmooth) {
    throw std::invalid_argument("FitPiecewiseFriction: the smooth form is not piecewise-linear");
  }
  RequireIncreasing(structure.breakpoints);
  for (const FrictionPoint& p : points) {
    if (!std::isfinite(p.velocity) || !std::isfinite(p.friction)) {
      throw InputError(p.source, p.line_begin, "", "non-finite friction point");
    }
  }
}

// Every breakpoint other than 0 is free, and starts in the gap nearest its initial guess; which
// are free.
std::vector<bool> SnapToGaps(const std::vector<double>& gaps, std::vector<double>* breakpoints) {
  std::vector<double>& bps = *breakpoints;
  std::vector<bool> free(bps.size(), false);
  for (size_t i = 0; i < bps.size(); ++i) {
    if (bps[i] == 0.0) continue;
    free[i] = true;
    // Snap to the gap nearest the initial guess, on the guess's side of zero.
    double best = kNaN, distance = kInf;
    for (double g : gaps) {
      if ((g > 0.0) != (bps[i] > 0.0) || g == 0.0) continue;
      if (std::abs(g - bps[i]) < distance) distance = std::abs(g - bps[i]), best = g;
    }
    if (std::isnan(best)) {
      throw InputError("", 0, "--breakpoints",
                       "cannot fit the breakpoint near " + FormatNumber(bps[i]) +
                           ": no friction points on its side of zero");
    }
    bps[i] = best;
  }
  return free;
}

// Each free breakpoint in turn moves to the gap (between its neighbours, on its side of zero) with
// the lowest cost, until a sweep moves none; the Ceres iterations it took.
int DescendOverGaps(const std::vector<FrictionPoint>& points, const std::vector<double>& gaps,
                    const std::vector<bool>& free, double delta, const FrictionFitOptions& options,
                    const std::vector<std::array<double, 2>>& start, std::vector<double>* breakpoints) {
  std::vector<double>& bps = *breakpoints;
  int iterations = 0;
  double current = SolvePieces(points, bps, delta, options, false, &start).cost;
  for (int sweep = 0; sweep < 20; ++sweep) {
    bool moved = false;
    for (size_t i = 0; i < bps.size(); ++i) {
      if (!free[i]) continue;
      const double lo = i > 0 ? bps[i - 1] : -kInf;
      const double hi = i + 1 < bps.size() ? bps[i + 1] : kInf;
      double best_g = bps[i], best_cost = current;
      for (double g : gaps) {
        if (!(g > lo && g < hi) || (g > 0.0) != (bps[i] > 0.0) || g == bps[i]) continue;
        std::vector<double> trial = bps;
        trial[i] = g;
        const PieceSolve s = SolvePieces(points, trial, delta, options, false);
        iterations += s.iterations;
        if (s.ok && s.cost < best_cost * (1.0 - 1e-12)) best_cost = s.cost, best_g = g;
      }
      if (best_g != bps[i]) {
        bps[i] = best_g;
        current = best_cost;
        moved = true;
      }
    }
    if (!moved) break;
  }
  return iterations;
}

// Each free breakpoint at its estimate: where the adjacent lines cross when that is inside its gap
// between point velocities, else where the descent left it; the fitted breakpoints with their gaps.
std::vector<FittedBreakpoint> PlaceInGaps(const std::vector<FrictionPoint>& points,
                                          const std::vector<double>& sorted,
                                          const std::vector<bool>& free, double delta,
                                          const FrictionFitOptions& options,
                                          std::vector<double>* breakpoints) {
  std::vector<double>& bps = *breakpoints;
  std::vector<FittedBreakpoint> fitted;
  const PieceSolve s = SolvePieces(points, bps, delta, options, false);
  for (size_t i = 0; i < bps.size(); ++i) {
    if (!free[i]) continue;
    const double g = bps[i];
    double a = -kInf, b = kInf;
    for (double v : sorted) {
      if (v < g) a = v;
      if (v > g && b == kInf) b = v;
    }
    const auto& left = s.lines[i];
    const auto& right = s.lines[i + 1];
    double value = g;
    if (left[0] != right[0]) {
      const double cross = (right[1] - left[1]) / (left[0] - right[0]);
      if (cross > a && cross < b) value = cross;
    }
    bps[i] = value;
    FittedBreakpoint fb;
    fb.value = value;
    fb.fitted = true;
    fb.low = a;
    fb.high = b;
    fitted.push_back(fb);
  }
  return fitted;
}

// The fitted breakpoints (in order) merged with the given ones.
std::vector<FittedBreakpoint> AllBreakpoints(const std::vector<double>& bps,
                                             const std::vector<bool>& free,
                                             const std::vector<FittedBreakpoint>& fitted) {
  std::vector<FittedBreakpoint> all;
  size_t next_fitted = 0;
  for (size_t i = 0; i < bps.size(); ++i) {
    if (free[i]) {
      all.push_back(fitted[next_fitted++]);
    } else {
      FittedBreakpoint fb;
      fb.value = bps[i];
      fb.low = fb.high = bps[i];
      all.push_back(fb);
    }
  }
  return all;
}

// The law and its coefficients with standard errors sqrt(s^2 (J^T J)^-1); the intercept of the
// piece through the origin is held.
void SetPiecewiseLaw(const PieceSolve& final_solve, const std::vector<double>& bps, double s2,
                     FrictionFit* fit) {
  const size_t pieces = bps.size() + 1;
  const int zero_piece = ZeroPiece(bps);
  fit->piecewise.breakpoints = bps;
  for (size_t k = 0; k < pieces; ++k) {
    const auto& line = final_solve.lines[k];
    fit->piecewise.slopes.push_back(line[0]);
    fit->piecewise.intercepts.push_back(line[1]);
    const Eigen::Matrix2d& c = final_solve.covariance[k];
    FittedCoefficient slope, intercept;
    slope.name = "slope (" + PieceRange(bps, k) + ")";
    slope.value = line[0];
    slope.std_error = final_solve.covariance_ok ? std::sqrt(s2 * c(0, 0)) : kNaN;
    intercept.name = "intercept (" + PieceRange(bps, k) + ")";
    intercept.value = line[1];
    if (static_cast<int>(k) == zero_piece) {
      intercept.held = true;
      intercept.std_error = kNaN;
    } else {
      intercept.std_error = final_solve.covariance_ok ? std::sqrt(s2 * c(1, 1)) : kNaN;
    }
    fit->coefficients.push_back(slope);
    fit->coefficients.push_back(intercept);
  }
}

// ---- the smooth fit -----------------------------------------------------------------------------

// p = {coulomb, stiction, stribeck, smoothing, viscous}.
using SmoothParameters = std::array<double, 5>;
constexpr const char* kSmoothNames[5] = {"coulomb", "stiction", "stribeck_velocity",
                                         "smoothing_velocity", "viscous"};

struct SmoothBounds {
  std::array<double, 5> lower{}, upper{};
  std::array<bool, 5> held{};  // held constant at its value
};

struct SmoothSolve {
  double cost = 0.0;
  bool converged = false;
  int iterations = 0;
  // With covariance: the unscaled variances of the parameters not held (NaN for the others).
  std::array<double, 5> cov_diag{};
  bool cov_ok = false;
};

void RequireSmoothPoints(const std::vector<FrictionPoint>& points) {
  int positive = 0, negative = 0;
  for (const FrictionPoint& p : points) {
    positive += p.velocity > 0.0;
    negative += p.velocity < 0.0;
  }
  if (points.size() < 5 || positive == 0 || negative == 0) {
    throw InputError("", 0, "--form",
                     "the smooth form needs at least 5 friction points with both signs of velocity; "
                     "got " + std::to_string(positive) + " positive and " + std::to_string(negative) +
                         " negative");
  }
}

struct SmoothStart {
  double coulomb = 0.0, viscous = 0.0, stiction = 0.0;
  double min_speed = kInf;  // of the points
};

SmoothStart SmoothStartingValues(const std::vector<FrictionPoint>& points, double floor) {
  // Start: f = F sign(dq) + b dq by linear least squares (Eigen) over the points.
  Eigen::MatrixXd A(points.size(), 2);
  Eigen::VectorXd y(points.size());
  SmoothStart s;
  for (size_t i = 0; i < points.size(); ++i) {
    A(i, 0) = points[i].velocity > 0.0 ? 1.0 : -1.0;
    A(i, 1) = points[i].velocity;
    y(i) = points[i].friction;
    s.min_speed = std::min(s.min_speed, std::abs(points[i].velocity));
  }
  const Eigen::Vector2d start = A.colPivHouseholderQr().solve(y);
  s.coulomb = std::max(std::abs(start(0)), floor);
  s.viscous = start(1);
  s.stiction = s.coulomb;
  {
    // The friction of the slowest points, for the stiction level.
    double best = kInf;
    for (const FrictionPoint& p : points) {
      if (std::abs(p.velocity) < best) best = std::abs(p.velocity), s.stiction = std::abs(p.friction);
    }
  }
  return s;
}

// One Ceres solve of the smooth law from *p (Huber with delta > 0), within the bounds.
SmoothSolve SolveSmooth(const std::vector<FrictionPoint>& points, const SmoothBounds& bounds,
                        const FrictionFitOptions& options, double delta, bool covariance,
                        SmoothParameters* p) {
  const std::array<double, 5>& lower = bounds.lower;
  const std::array<double, 5>& upper = bounds.upper;
  const std::array<bool, 5>& held = bounds.held;
  ceres::Problem problem;
  for (int j = 0; j < 5; ++j) {
    problem.AddParameterBlock(&(*p)[j], 1);
    if (std::isfinite(lower[j])) problem.SetParameterLowerBound(&(*p)[j], 0, lower[j]);
    if (std::isfinite(upper[j])) problem.SetParameterUpperBound(&(*p)[j], 0, upper[j]);
    if (held[j]) problem.SetParameterBlockConstant(&(*p)[j]);
  }
  for (const FrictionPoint& pt : points) {
    auto* cost = new ceres::AutoDiffCostFunction<SmoothResidual, 1, 1, 1, 1, 1, 1>(
        new SmoothResidual{pt.velocity, pt.friction});
    problem.AddResidualBlock(cost, delta > 0.0 ? new ceres::HuberLoss(delta) : nullptr, &(*p)[0],
                             &(*p)[1], &(*p)[2], &(*p)[3], &(*p)[4]);
  }
  ceres::Solver::Summary summary;
  ceres::Solve(SolverOptions(options), &problem, &summary);
  SmoothSolve out;
  out.iterations = static_cast<int>(summary.iterations.size());
  if (covariance) {
    ceres::Covariance cov(CovarianceOptions());
    std::vector<std::pair<const double*, const double*>> blocks;
    for (int j = 0; j < 5; ++j) {
      if (!held[j]) blocks.emplace_back(&(*p)[j], &(*p)[j]);
    }
    out.cov_ok = cov.Compute(blocks, &problem);
    for (int j = 0; j < 5; ++j) {
      out.cov_diag[j] = kNaN;
      if (out.cov_ok && !held[j]) cov.GetCovarianceBlock(&(*p)[j], &(*p)[j], &out.cov_diag[j]);
    }
  }
  out.cost = summary.final_cost;
  out.converged = Converged(summary);
  return out;
}

std::vector<double> SmoothResiduals(const std::vector<FrictionPoint>& points, const SmoothParameters& p) {
  std::vector<double> r;
  for (const FrictionPoint& pt : points) {
    r.push_back(SmoothTorque(p[0], p[1], p[2], p[3], p[4], pt.velocity) - pt.friction);
  }
  return r;
}

// The least-squares solve from each start (v_s, v_e) with the lowest cost; adds the Ceres
// iterations to *iterations.
SmoothParameters BestSmoothStart(const std::vector<FrictionPoint>& points, const SmoothBounds& bounds,
                                 const FrictionFitOptions& options, const SmoothStart& start,
                                 int* iterations) {
  const double ve_min = options.min_smoothing_velocity;
  const std::vector<double> stribeck_starts = {0.05, 0.2, 0.8};
  std::vector<double> smoothing_starts = {std::max(ve_min, 0.25 * start.min_speed), 0.05};
  if (options.smoothing_velocity > 0.0) smoothing_starts = {options.smoothing_velocity};
  SmoothParameters best{};
  double best_cost = kInf;
  for (double vs : stribeck_starts) {
    for (double ve : smoothing_starts) {
      SmoothParameters p = {start.coulomb, start.stiction, vs, ve, start.viscous};
      const SmoothSolve s = SolveSmooth(points, bounds, options, 0.0, false, &p);
      *iterations += s.iterations;
      const double cost = s.cost;
      if (cost < best_cost) best_cost = cost, best = p;
    }
  }
  return best;
}

// Holds each free parameter that ended on a bound (noted in *message); how many it held.
int HoldAtBounds(const SmoothParameters& p, SmoothBounds* bounds, std::string* message) {
  const std::array<double, 5>& lower = bounds->lower;
  const std::array<double, 5>& upper = bounds->upper;
  int held = 0;
  for (int j = 0; j < 5; ++j) {
    if (bounds->held[j]) continue;
    const double tol = 1e-6 * std::max(1.0, std::abs(p[j]));
    if ((std::isfinite(lower[j]) && p[j] - lower[j] <= tol) ||
        (std::isfinite(upper[j]) && upper[j] - p[j] <= tol)) {
      bounds->held[j] = true;
      ++held;
      *message += std::string(kSmoothNames[j]) + " held at its bound " + FormatNumber(p[j]) + "; ";
    }
  }
  return held;
}

// The law and its coefficients with standard errors sqrt(s^2 cov_jj).
void SetSmoothLaw(const SmoothParameters& p, const std::array<bool, 5>& held,
                  const SmoothSolve& final_solve, double s2, FrictionFit* fit) {
  fit->smooth.coulomb = p[0];
  fit->smooth.stiction = p[1];
  fit->smooth.stribeck_velocity = p[2];
  fit->smooth.smoothing_velocity = p[3];
  fit->smooth.viscous = p[4];
  for (int j = 0; j < 5; ++j) {
    FittedCoefficient c;
    c.name = kSmoothNames[j];
    c.value = p[j];
    c.held = held[j];
    c.std_error = (final_solve.cov_ok && !held[j]) ? std::sqrt(s2 * final_solve.cov_diag[j]) : kNaN;
    fit->coefficients.push_back(c);
  }
}

}  // namespace

bool FrictionFitOptions::IsValid(std::string* why) const {
  const OptionChecks check(why);
  if (!check.NonNegative(loss_scale, "--loss-scale") || !check.Positive(near_zero_speed, "--near-zero")) {
    return false;
  }
  if (!(min_smoothing_velocity > 0.0 && min_smoothing_velocity < 1.0)) {
    return check.Fail("--min-smoothing-velocity", "must lie in (0, 1) rad/s");
  }
  if (!(std::isfinite(smoothing_velocity) && smoothing_velocity >= 0.0)) {
    return check.Fail("--smoothing-velocity", "must not be negative");
  }
  if (max_iterations < 1) return check.Fail("--max-iterations", "must be at least 1");
  if (!(time_limit_seconds > 0.0)) return check.Fail("--time-limit", "must be positive");
  return true;
}

double FrictionFit::Evaluate(double dq) const {
  if (form == FrictionForm::kSmooth) return SmoothFrictionTorque(smooth, dq);
  return PiecewiseFrictionTorque(piecewise, dq);
}

FrictionFit FitPiecewiseFriction(const std::vector<FrictionPoint>& points, FrictionForm form,
                                 const PiecewiseStructure& structure,
                                 const FrictionFitOptions& options) {
  CheckPiecewiseInputs(points, form, structure, options);
  FrictionFit fit;
  fit.form = form;
  fit.points = static_cast<int>(points.size());
  const double floor = 1e-12 + 1e-6 * MaxAbsFriction(points);
  std::vector<double> bps = structure.breakpoints;
  const size_t pieces = bps.size() + 1;

  const std::vector<double> sorted = SortedVelocities(points);
  const std::vector<double> gaps = GapMidpoints(sorted);
  std::vector<bool> free(bps.size(), false);
  if (structure.fit_breakpoints) {
    free = SnapToGaps(gaps, &bps);
    RequireIncreasing(bps);
  }
  PieceSolve ls = SolvePieces(points, bps, 0.0, options, false);
  if (!ls.ok) {
    TooFewPoints(points, bps, structure.fit_breakpoints ? "the initial breakpoints" : "the breakpoints");
  }
  fit.iterations += ls.iterations;
  double delta = 0.0;
  const int params = static_cast<int>(2 * pieces) - (ZeroPiece(bps) >= 0 ? 1 : 0);
  if (options.robust) {
    delta = options.loss_scale > 0.0 ? options.loss_scale : AutoLossScale(ls.residuals, params, floor);
  }

  if (structure.fit_breakpoints) {
    // Coordinate descent over the gaps (see the header), robust cost at a fixed delta.
    fit.iterations += DescendOverGaps(points, gaps, free, delta, options, ls.lines, &bps);
    // Report each fitted breakpoint inside its gap (where the adjacent lines cross, if inside).
    fit.breakpoints = PlaceInGaps(points, sorted, free, delta, options, &bps);
  }
  // Breakpoints in order, given ones included.
  fit.breakpoints = AllBreakpoints(bps, free, fit.breakpoints);

  // Final fit at the final breakpoints: delta from its own least-squares residuals.
  ls = SolvePieces(points, bps, 0.0, options, false);
  if (!ls.ok) TooFewPoints(points, bps, "the fitted breakpoints");
  fit.iterations += ls.iterations;
  if (options.robust) {
    delta = options.loss_scale > 0.0 ? options.loss_scale : AutoLossScale(ls.residuals, params, floor);
  }
  const PieceSolve final_solve = SolvePieces(points, bps, delta, options, true, &ls.lines);
  fit.iterations += final_solve.iterations;
  fit.converged = final_solve.converged && ls.converged;
  fit.loss_scale = delta;
  const double s2 = ResidualVariance(final_solve.residuals, params, delta);
  fit.sigma = std::sqrt(s2);
  SetPiecewiseLaw(final_solve, bps, s2, &fit);
  if (!final_solve.covariance_ok) fit.message += "covariance not available; ";
  if (!fit.converged) fit.message += "Ceres did not converge within the iteration/time limit; ";
  FinishFit(points, options, ToString(form), &fit);
  return fit;
}

FrictionFit FitSmoothFriction(const std::vector<FrictionPoint>& points,
                              const FrictionFitOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("", 0, "", why);
  RequireSmoothPoints(points);
  FrictionFit fit;
  fit.form = FrictionForm::kSmooth;
  fit.points = static_cast<int>(points.size());
  const double floor = 1e-12 + 1e-6 * MaxAbsFriction(points);
  const SmoothStart start = SmoothStartingValues(points, floor);
  const bool fixed_smoothing = options.smoothing_velocity > 0.0;

  // p = {coulomb, stiction, stribeck, smoothing, viscous}; lower/upper bounds.
  SmoothBounds bounds;
  bounds.lower = {0.0, 0.0, 1e-3, options.min_smoothing_velocity, -kInf};
  bounds.upper = {kInf, kInf, 100.0, 1.0, kInf};
  bounds.held = {false, false, false, fixed_smoothing, false};

  // Least squares from several starts; the best one continues.
  const SmoothParameters best = BestSmoothStart(points, bounds, options, start, &fit.iterations);
  int params = 5 - (fixed_smoothing ? 1 : 0);
  double delta = 0.0;
  if (options.robust) {
    delta = options.loss_scale > 0.0 ? options.loss_scale
                                     : AutoLossScale(SmoothResiduals(points, best), params, floor);
  }
  SmoothParameters p = best;
  const SmoothSolve robust = SolveSmooth(points, bounds, options, delta, false, &p);
  fit.iterations += robust.iterations;
  bool converged = robust.converged;
  // Hold what ended on a bound, and solve again for the covariance of the rest.
  params -= HoldAtBounds(p, &bounds, &fit.message);
  const SmoothSolve final_solve = SolveSmooth(points, bounds, options, delta, true, &p);
  fit.iterations += final_solve.iterations;
  converged = converged && final_solve.converged;
  const std::vector<double> r = SmoothResiduals(points, p);
  const double s2 = ResidualVariance(r, params, delta);
  fit.sigma = std::sqrt(s2);
  fit.loss_scale = delta;
  fit.converged = converged;
  SetSmoothLaw(p, bounds.held, final_solve, s2, &fit);
  if (!final_solve.cov_ok) fit.message += "covariance not available; ";
  if (!converged) fit.message += "Ceres did not converge within the iteration/time limit; ";
  FinishFit(points, options, "smooth", &fit);
  return fit;
}

std::string DescribeFit(const FrictionFit& fit) {
  std::ostringstream out;
  out << ToString(fit.form);
  if (fit.form != FrictionForm::kSmooth) {
    out << " (breakpoints";
    for (const FittedBreakpoint& b : fit.breakpoints) {
      out << " " << FormatNumber(b.value, 5);
      if (b.fitted) out << " [fitted, in gap " << FormatNumber(b.low, 4) << ".." << FormatNumber(b.high, 4) << "]";
    }
    if (fit.breakpoints.empty()) out << " none";
    out << ")";
  }
  out << ": " << fit.points << " points, rms " << FormatNumber(fit.rms, 4) << " N*m, near zero (" 
      << fit.points_near_zero << " points) " << FormatNumber(fit.rms_near_zero, 4) << " N*m, sigma "
      << FormatNumber(fit.sigma, 4) << " N*m, Huber delta " << FormatNumber(fit.loss_scale, 4) << " N*m\n";
  for (const FittedCoefficient& c : fit.coefficients) {
    out << "  " << c.name << " = " << FormatNumber(c.value, 6);
    if (c.held) {
      out << " (held)";
    } else {
      out << " +- " << FormatNumber(c.std_error, 3);
    }
    out << "\n";
  }
  if (!fit.message.empty()) out << "  note: " << fit.message << "\n";
  return out.str();
}

}  // namespace wg2
