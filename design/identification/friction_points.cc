#include "design/identification/friction_points.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "design/identification/log_checks.h"
#include "design/identification/zero_phase_filter.h"
#include "observer/chain.h"
#include "observer/dynamics.h"
#include "observer/io/input_error.h"

namespace wg2 {
namespace {

std::string Num(double v) {
  std::ostringstream out;
  out.precision(6);
  out << v;
  return out.str();
}

// The velocity a run dwells at: the centre of the densest window of width 2 tol(v) over the run's
// sorted velocities (the plateau holds most samples near one value, however long the ramps are).
double PlateauLevel(std::vector<double> run, const SegmentOptions& options) {
  std::sort(run.begin(), run.end());
  size_t best_begin = 0, best_count = 0;
  size_t end = 0;
  for (size_t begin = 0; begin < run.size(); ++begin) {
    const double width = 2.0 * (options.velocity_tolerance * std::abs(run[begin]) +
                                options.velocity_tolerance_abs);
    end = std::max(end, begin);
    while (end < run.size() && run[end] - run[begin] <= width) ++end;
    if (end - begin > best_count) best_count = end - begin, best_begin = begin;
  }
  return run[best_begin + best_count / 2];
}

}  // namespace

void SegmentOptions::Validate() const {
  auto positive = [](double v, const char* name) {
    if (!(std::isfinite(v) && v > 0.0)) {
      throw InputError("", 0, name, "must be positive, got " + Num(v));
    }
  };
  auto non_negative = [](double v, const char* name) {
    if (!(std::isfinite(v) && v >= 0.0)) {
      throw InputError("", 0, name, "must not be negative, got " + Num(v));
    }
  };
  positive(filter_hz, "--filter-hz");
  positive(min_speed, "--min-speed");
  non_negative(velocity_tolerance, "--velocity-tolerance");
  non_negative(velocity_tolerance_abs, "--velocity-tolerance-abs");
  if (!(trim_fraction >= 0.0 && trim_fraction < 0.5)) {
    throw InputError("", 0, "--trim-fraction", "must lie in [0, 0.5), got " + Num(trim_fraction));
  }
  non_negative(trim_seconds, "--trim-seconds");
  non_negative(edge_seconds, "--edge-seconds");
  positive(min_duration, "--min-duration");
}

std::vector<FrictionPoint> ExtractFrictionPoints(const RobotModel& model, const RecordedLog& log,
                                                 int joint, const SegmentOptions& options) {
  options.Validate();
  const int n = model.dof();
  const std::string dq_column = "dq" + std::to_string(joint + 1);
  if (log.dof != n) {
    throw InputError(log.source, 0, "", "the log has " + std::to_string(log.dof) +
                                            " joints, the model " + std::to_string(n));
  }
  if (joint < 0 || joint >= n) {
    throw InputError("", 0, "--joint", "must lie in 1.." + std::to_string(n) + ", got " +
                                           std::to_string(joint + 1));
  }
  LogRequirements req;
  req.purpose = "friction identification";
  const double rate = CheckIdentificationLog(log, req);
  if (!(options.filter_hz < 0.5 * rate)) {
    throw InputError("", 0, "--filter-hz", "must be below half the log's rate " + Num(rate) + " Hz");
  }
  const int count = log.samples();
  const double h = 1.0 / rate;

  // Zero-phase states of every joint: the model term needs them all.
  Eigen::MatrixXd q(n, count), dq(n, count), ddq(n, count);
  for (int i = 0; i < n; ++i) {
    const ZeroPhaseStates s = ZeroPhaseDerivatives(log.q.row(i).transpose(), options.filter_hz, rate);
    q.row(i) = s.q.transpose();
    dq.row(i) = s.dq.transpose();
    ddq.row(i) = s.ddq.transpose();
  }
  const Eigen::VectorXd v = dq.row(joint).transpose();
  const double peak = v.cwiseAbs().maxCoeff();
  if (!(peak > options.min_speed)) {
    throw InputError(log.source, 0, dq_column,
                     "joint " + std::to_string(joint + 1) + " does not move: its peak speed " +
                         Num(peak) + " rad/s is below --min-speed " + Num(options.min_speed));
  }

  const ChainXd chain = MakeChain<double, Eigen::Dynamic>(model);
  DynamicsData<double, Eigen::Dynamic> data(n);
  const int edge = static_cast<int>(std::ceil(options.edge_seconds * rate));
  std::vector<FrictionPoint> points;
  int runs = 0, short_plateaus = 0;
  int k = 0;
  while (k < count) {
    if (!(std::abs(v(k)) > options.min_speed)) {
      ++k;
      continue;
    }
    const double sign = v(k) > 0.0 ? 1.0 : -1.0;
    const int run_begin = k;
    while (k < count && sign * v(k) > options.min_speed) ++k;
    const int run_end = k;  // exclusive
    ++runs;
    std::vector<double> run(v.data() + run_begin, v.data() + run_end);
    const double v_ref = PlateauLevel(run, options);
    const double tol = options.velocity_tolerance * std::abs(v_ref) + options.velocity_tolerance_abs;
    int best_begin = run_begin, best_len = 0;
    for (int j = run_begin; j < run_end;) {
      if (std::abs(v(j) - v_ref) > tol) {
        ++j;
        continue;
      }
      const int b = j;
      while (j < run_end && std::abs(v(j) - v_ref) <= tol) ++j;
      if (j - b > best_len) best_len = j - b, best_begin = b;
    }
    const int trim = std::max(static_cast<int>(std::ceil(options.trim_fraction * best_len)),
                              static_cast<int>(std::ceil(options.trim_seconds * rate)));
    const int seg_begin = std::max(best_begin + trim, edge);
    const int seg_end = std::min(best_begin + best_len - trim, count - edge);
    if (seg_end <= seg_begin || (seg_end - seg_begin) * h < options.min_duration) {
      ++short_plateaus;
      continue;
    }
    FrictionPoint p;
    p.samples = seg_end - seg_begin;
    double sum_v = 0.0, sum_f = 0.0, sum_f2 = 0.0, sum_rigid = 0.0, sum_inertial2 = 0.0;
    for (int s = seg_begin; s < seg_end; ++s) {
      ComputeDynamics(chain, Eigen::VectorXd(q.col(s)), Eigen::VectorXd(dq.col(s)), &data);
      const double inertial = data.M.row(joint).dot(ddq.col(s));
      const double rigid = inertial + data.C_dq(joint) + data.G(joint);
      const double f = log.tau(joint, s) - rigid;
      sum_v += v(s);
      sum_f += f;
      sum_f2 += f * f;
      sum_rigid += rigid;
      sum_inertial2 += inertial * inertial;
    }
    const double m = p.samples;
    p.velocity = sum_v / m;
    p.friction = sum_f / m;
    p.friction_sd = p.samples > 1 ? std::sqrt(std::max(0.0, (sum_f2 - m * p.friction * p.friction) / (m - 1)))
                                  : 0.0;
    p.rigid_mean = sum_rigid / m;
    p.inertial_rms = std::sqrt(sum_inertial2 / m);
    p.t_begin = log.t[seg_begin];
    p.t_end = log.t[seg_end - 1];
    p.source = log.source;
    p.line_begin = seg_begin < static_cast<int>(log.lines.size()) ? log.lines[seg_begin] : 0;
    p.line_end = seg_end - 1 < static_cast<int>(log.lines.size()) ? log.lines[seg_end - 1] : 0;
    points.push_back(p);
  }
  if (points.empty()) {
    throw InputError(log.source, 0, dq_column,
                     "no constant-velocity segment of joint " + std::to_string(joint + 1) +
                         " found: " + std::to_string(runs) + " runs above " +
                         Num(options.min_speed) + " rad/s, " + std::to_string(short_plateaus) +
                         " with a plateau shorter than " + Num(options.min_duration) +
                         " s after trimming (peak speed " + Num(peak) + " rad/s)");
  }
  return points;
}

}  // namespace wg2
