#include "drivers/analysis.h"

#include <cmath>
#include <cstdio>
#include <limits>

namespace wg2 {

double JointError::percent_of_peak() const {
  return peak_reference > 0.0 ? 100.0 * rms_error / peak_reference : 0.0;
}

std::vector<JointError> CompareToReference(const Eigen::MatrixXd& estimate,
                                           const Eigen::MatrixXd& reference,
                                           const std::vector<std::uint32_t>* status,
                                           std::uint32_t skip_mask) {
  std::vector<JointError> errors(static_cast<size_t>(estimate.rows()));
  for (Eigen::Index i = 0; i < estimate.rows(); ++i) {
    JointError& e = errors[static_cast<size_t>(i)];
    double sum_sq = 0.0, ref_sq = 0.0;
    for (Eigen::Index k = 0; k < estimate.cols(); ++k) {
      if (status != nullptr && ((*status)[static_cast<size_t>(k)] & skip_mask)) continue;
      const double d = estimate(i, k) - reference(i, k);
      sum_sq += d * d;
      ref_sq += reference(i, k) * reference(i, k);
      e.max_abs_error = std::max(e.max_abs_error, std::abs(d));
      e.peak_reference = std::max(e.peak_reference, std::abs(reference(i, k)));
      ++e.samples;
    }
    if (e.samples > 0) {
      e.rms_error = std::sqrt(sum_sq / e.samples);
      e.rms_reference = std::sqrt(ref_sq / e.samples);
    }
  }
  return errors;
}

std::vector<EstimateStatistics> EstimateStatisticsOf(const Eigen::MatrixXd& estimate,
                                                     const std::vector<std::uint32_t>* status,
                                                     std::uint32_t skip_mask) {
  // The comparison with a zero reference gives the rms and the peak of the estimate itself.
  const std::vector<JointError> size =
      CompareToReference(estimate, Eigen::MatrixXd::Zero(estimate.rows(), estimate.cols()), status, skip_mask);
  std::vector<EstimateStatistics> stats(size.size());
  for (Eigen::Index i = 0; i < estimate.rows(); ++i) {
    EstimateStatistics& s = stats[static_cast<size_t>(i)];
    s.joint = static_cast<int>(i);
    s.rms = size[static_cast<size_t>(i)].rms_error;
    s.peak = size[static_cast<size_t>(i)].max_abs_error;
    s.samples = size[static_cast<size_t>(i)].samples;
    double sum = 0.0;
    for (Eigen::Index k = 0; k < estimate.cols(); ++k) {
      if (status == nullptr || !((*status)[static_cast<size_t>(k)] & skip_mask)) sum += estimate(i, k);
    }
    if (s.samples > 0) s.mean = sum / s.samples;
  }
  return stats;
}

std::vector<StepResponse> StepResponses(const std::vector<double>& t, const Eigen::MatrixXd& reference,
                                        const Eigen::MatrixXd& estimate, double min_jump_fraction) {
  std::vector<StepResponse> steps;
  const Eigen::Index count = static_cast<Eigen::Index>(t.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (Eigen::Index i = 0; i < reference.rows(); ++i) {
    const double peak = reference.row(i).cwiseAbs().maxCoeff();
    if (!(peak > 0.0)) continue;
    const double fast_rate = 20.0 * peak;  // [N*m/s]
    // Edges: [start, end] sample ranges of fast change.
    std::vector<std::pair<Eigen::Index, Eigen::Index>> edges;
    for (Eigen::Index k = 1; k < count; ++k) {
      const double rate = std::abs(reference(i, k) - reference(i, k - 1)) / (t[k] - t[k - 1]);
      if (rate <= fast_rate) continue;
      if (!edges.empty() && edges.back().second == k - 1) {
        edges.back().second = k;
      } else {
        edges.push_back({k - 1, k});
      }
    }
    for (size_t e = 0; e < edges.size(); ++e) {
      const Eigen::Index start = edges[e].first, end = edges[e].second;
      StepResponse s;
      s.joint = static_cast<int>(i);
      s.t_step = t[start];
      s.from = reference(i, start);
      s.to = reference(i, end);
      const double jump = s.to - s.from;
      if (std::abs(jump) < min_jump_fraction * peak) continue;
      const Eigen::Index stop = e + 1 < edges.size() ? edges[e + 1].first : count - 1;
      double t10 = nan, t90 = nan;
      for (Eigen::Index k = start; k <= stop; ++k) {
        const double progress = (estimate(i, k) - s.from) / jump;
        if (std::isnan(t10) && progress >= 0.1) t10 = t[k];
        if (progress >= 0.9) {
          t90 = t[k];
          break;
        }
      }
      s.rise_time = (std::isnan(t10) || std::isnan(t90)) ? nan : t90 - t10;
      s.delay = std::isnan(t90) ? nan : t90 - s.t_step;
      steps.push_back(s);
    }
  }
  return steps;
}

std::string FormatJointErrors(const std::vector<JointError>& errors, const std::string& indent) {
  std::string out;
  char line[256];
  for (size_t i = 0; i < errors.size(); ++i) {
    const JointError& e = errors[i];
    std::snprintf(line, sizeof(line),
                  "%sjoint %zu: rms error %.5f N*m = %.2f%% of peak %.4f N*m (max error %.4f N*m, %d samples)\n",
                  indent.c_str(), i + 1, e.rms_error, e.percent_of_peak(), e.peak_reference,
                  e.max_abs_error, e.samples);
    out += line;
  }
  return out;
}

}  // namespace wg2
