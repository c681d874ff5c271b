#include "design/bandwidth_tuning.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "design/gated_design.h"
#include "observer/chain.h"
#include "observer/dynamics.h"
#include "observer/format.h"
#include "observer/io/input_error.h"
#include "observer/io/plot.h"
#include "observer/math/constants.h"
#include "observer/ndo.h"

namespace wg2 {
namespace {

// Per joint: the worst noise over the logs of the observer configured from `gains`.
void ScoreNoise(const CertifiedGains& gains, double alpha, const std::vector<RecordedLog>& logs,
                std::vector<JointTuning>* joints) {
  const int n = gains.dof();
  const std::uint32_t skip = NdoStatus::kFaultMask | NdoStatus::kNotInitialised;
  const double settling = kSettlingTimeConstants / alpha;
  for (const RecordedLog& log : logs) {
    NdoXd ndo(gains);
    std::vector<double> sum_sq(n, 0.0), peak(n, 0.0);
    long count = 0;
    for (int k = 0; k < log.samples(); ++k) {
      const NdoOutputXd& out = ndo.Step(log.t[k], log.q.col(k), log.dq.col(k), log.tau.col(k));
      if ((out.status & skip) || log.t[k] - log.t[0] < settling) continue;
      ++count;
      for (int i = 0; i < n; ++i) {
        sum_sq[i] += out.tau_int_hat(i) * out.tau_int_hat(i);
        peak[i] = std::max(peak[i], std::abs(out.tau_int_hat(i)));
      }
    }
    if (count == 0) {
      throw InputError(log.source, 0, "t",
                       "no sample to score once the observer has settled (" + FormatNumber(settling, 4) +
                           " s, " + FormatNumber(kSettlingTimeConstants, 2) + " time constants 1/alpha): the "
                           "log is too short for this cap");
    }
    for (int i = 0; i < n; ++i) {
      const double rms = std::sqrt(sum_sq[i] / static_cast<double>(count));
      JointTuning& j = (*joints)[i];
      j.log_rms.push_back(rms);
      if (rms >= j.noise_rms) {
        j.noise_rms = rms;
        j.worst_log = log.source;
      }
      j.noise_peak = std::max(j.noise_peak, peak[i]);
    }
  }
}

// Designs and gates the caps, then scores them.
CapTuning Evaluate(const RobotModel& model, const std::vector<double>& caps, const std::vector<RecordedLog>& logs,
                   const BandwidthTuningOptions& options) {
  CapTuning cap;
  cap.omega_max = caps;
  DesignOptions design = options.design;
  design.omega_max = caps;
  design.progress = false;
  const GatedDesign gated = DesignAndGate(model, design, options.verify);
  if (gated.result.status != DesignStatus::kCertified) {
    cap.refusal = gated.result.message;
    return cap;
  }
  if (!gated.gate.accepted()) {
    cap.refusal = "refused by the gate: " + (gated.gate.reasons.empty() ? std::string() : gated.gate.reasons.front());
    return cap;
  }
  cap.certified = true;
  const Certificate& c = gated.result.certificate;
  cap.alpha = c.alpha;
  const int n = model.dof();
  // Each joint's own rate at the centre of the q-box: L_ii = (Y M(q_c)^-1)_ii.
  const ChainXd chain = MakeChain<double, Eigen::Dynamic>(model);
  DynamicsData<double, Eigen::Dynamic> data(n);
  Eigen::VectorXd centre(n);
  for (int i = 0; i < n; ++i) centre(i) = 0.5 * (c.q_min[i] + c.q_max[i]);
  ComputeMassMatrix(chain, centre, &data);
  const Eigen::MatrixXd L = c.Y * data.M.inverse();
  const double w = 2.0 * kPi * options.frequency_hz;
  cap.joints.resize(n);
  for (int i = 0; i < n; ++i) {
    JointTuning& j = cap.joints[i];
    j.rate = L(i, i);
    j.time_constant = 1.0 / j.rate;
    j.attenuation = j.rate / std::hypot(j.rate, w);
  }
  ScoreNoise(*gated.gate.gains, cap.alpha, logs, &cap.joints);
  return cap;
}

std::string CapsText(const std::vector<double>& caps) {
  std::string text;
  for (size_t i = 0; i < caps.size(); ++i) text += (i ? "," : "") + FormatNumber(caps[i], 4);
  return text;
}

double TargetOf(const BandwidthTuningOptions& options, int joint) {
  return options.noise_target.size() == 1 ? options.noise_target[0] : options.noise_target[joint];
}

}  // namespace

bool BandwidthTuningOptions::IsValid(int dof, std::string* why) const {
  auto bad = [why](const std::string& reason) {
    if (why != nullptr) *why = reason;
    return false;
  };
  if (omega_grid.empty()) return bad("omega_grid: needs at least one cap");
  for (double w : omega_grid) {
    if (!(w > 0.0 && w <= kMaxOmegaMax)) return bad("omega_grid: caps must be positive and at most 1e9 rad/s, got " + FormatNumber(w));
  }
  if (!(std::isfinite(frequency_hz) && frequency_hz > 0.0)) {
    return bad("frequency_hz must be positive and finite, got " + FormatNumber(frequency_hz));
  }
  if (!noise_target.empty() && noise_target.size() != 1 && static_cast<int>(noise_target.size()) != dof) {
    return bad("noise_target: expected one value or " + std::to_string(dof) + " (one per joint), got " +
               std::to_string(noise_target.size()));
  }
  for (double v : noise_target) {
    if (!(std::isfinite(v) && v > 0.0)) return bad("noise_target: values must be positive and finite, got " + FormatNumber(v));
  }
  return true;
}

BandwidthTuning TuneBandwidth(const RobotModel& model, const std::vector<RecordedLog>& logs,
                              const BandwidthTuningOptions& options) {
  std::string why;
  if (!options.IsValid(model.dof(), &why)) throw std::invalid_argument("bandwidth tuning: " + why);
  if (logs.empty()) throw std::invalid_argument("bandwidth tuning: needs at least one log");
  for (const RecordedLog& log : logs) CheckLogTiming(log, model.rate_hz);
  const int n = model.dof();
  BandwidthTuning tuning;
  for (const RecordedLog& log : logs) tuning.log_names.push_back(log.source);
  for (double w : options.omega_grid) {
    tuning.grid.push_back(Evaluate(model, std::vector<double>(n, w), logs, options));
    const CapTuning& cap = tuning.grid.back();
    if (options.progress) {
      std::fprintf(stderr, "[tune] omega_max %s rad/s: %s\n", FormatNumber(w, 4).c_str(),
                   cap.certified ? ("alpha " + FormatNumber(cap.alpha, 4) + " 1/s").c_str() : "not certified");
    }
  }
  Recommend(model, logs, options, &tuning);
  return tuning;
}

void Recommend(const RobotModel& model, const std::vector<RecordedLog>& logs,
               const BandwidthTuningOptions& options, BandwidthTuning* tuning) {
  tuning->recommended.reset();
  tuning->unmet.clear();
  if (options.noise_target.empty()) return;
  const int n = model.dof();
  std::vector<double> caps(n, 0.0);
  std::vector<std::string> unmet;
  for (int i = 0; i < n; ++i) {
    double best = 0.0, smallest = std::numeric_limits<double>::infinity();
    for (const CapTuning& cap : tuning->grid) {
      if (!cap.certified) continue;
      smallest = std::min(smallest, cap.omega_max[i]);
      if (cap.joints[i].noise_rms <= TargetOf(options, i)) best = std::max(best, cap.omega_max[i]);
    }
    if (!std::isfinite(smallest)) return;  // no cap certified: nothing to recommend
    if (best == 0.0) {
      unmet.push_back(model.joints[i].name);
      best = smallest;
    }
    caps[i] = best;
  }
  tuning->unmet = std::move(unmet);
  tuning->recommended = Evaluate(model, caps, logs, options);
}

std::string TuningSummary(const RobotModel& model, const BandwidthTuning& tuning,
                          const BandwidthTuningOptions& options) {
  std::ostringstream s;
  const int n = model.dof();
  s << "wg2-tune-bandwidth: " << model.name << " at " << FormatNumber(model.rate_hz, 6)
    << " Hz; noise = tau_int_hat on the logs (no user torque), after " << FormatNumber(kSettlingTimeConstants, 2)
    << " time constants 1/alpha; lag = the joint's rate lambda = L(q_c)_ii, time constant 1/lambda, "
    << "attenuation at " << FormatNumber(options.frequency_hz, 4) << " Hz\n";
  auto row = [&](const CapTuning& cap, const std::string& label) {
    s << "  " << label << ": ";
    if (!cap.certified) {
      s << "not certified: " << cap.refusal.substr(0, cap.refusal.find('\n')) << "\n";
      return;
    }
    s << "alpha " << FormatFixed(cap.alpha, 2) << " 1/s\n";
    for (int i = 0; i < n; ++i) {
      const JointTuning& j = cap.joints[i];
      std::string per_log;
      for (size_t l = 0; l < j.log_rms.size() && j.log_rms.size() > 1; ++l) {
        per_log += (l ? ", " : " (") + tuning.log_names[l] + " " + FormatNumber(j.log_rms[l], 4) +
                   (l + 1 == j.log_rms.size() ? ")" : "");
      }
      s << "    " << model.joints[i].name << ": noise rms " << FormatNumber(j.noise_rms, 4) << " N*m" << per_log
        << ", peak " << FormatNumber(j.noise_peak, 4) << " N*m; lambda "
        << FormatNumber(j.rate, 4) << " rad/s, time constant " << FormatNumber(1e3 * j.time_constant, 4)
        << " ms, attenuation " << FormatFixed(j.attenuation, 3) << "\n";
    }
  };
  for (const CapTuning& cap : tuning.grid) row(cap, "omega_max " + CapsText(cap.omega_max) + " rad/s");
  if (options.noise_target.empty()) return s.str();
  std::string targets;
  for (int i = 0; i < n; ++i) {
    targets += (i ? ", " : "") + model.joints[i].name + " " + FormatNumber(TargetOf(options, i), 4);
  }
  s << "noise target (rms, N*m): " << targets << "\n";
  for (const std::string& joint : tuning.unmet) {
    s << "  " << joint << ": no certified cap of the grid meets its target; its smallest certified cap is used\n";
  }
  if (!tuning.recommended) {
    s << "  no cap of the grid is certified at this rate: nothing to recommend\n";
    return s.str();
  }
  const CapTuning& r = *tuning.recommended;
  row(r, "recommended, designed together");
  if (r.certified) {
    s << "recommended: wg2-design-gains --omega-max " << CapsText(r.omega_max) << "\n";
  }
  return s.str();
}

void PlotTuning(const RobotModel& model, const BandwidthTuning& tuning,
                const BandwidthTuningOptions& options, const std::string& png_path,
                OutputFiles* outputs) {
  std::vector<const CapTuning*> caps;
  for (const CapTuning& cap : tuning.grid) {
    if (cap.certified) caps.push_back(&cap);
  }
  if (caps.empty()) {
    throw InputError(png_path, 0, outputs->OptionOf(png_path),
                     "no cap of the grid is certified: nothing to plot");
  }
  // Slow to fast: the time constant 1 / omega_max grows to the right.
  std::sort(caps.begin(), caps.end(),
            [](const CapTuning* a, const CapTuning* b) { return a->omega_max[0] > b->omega_max[0]; });
  PlotSpec spec;
  spec.title = "Noise of the estimate against the observer's lag, " + model.name + " (logs without user torque)";
  spec.xlabel = "observer time constant 1/omega_{max} (ms)";
  spec.rows = model.dof();
  for (const CapTuning* cap : caps) spec.t.push_back(1e3 / cap->omega_max[0]);
  for (int i = 0; i < model.dof(); ++i) {
    PlotPanel panel;
    panel.title = "Joint " + std::to_string(i + 1) + " (" + model.joints[i].name + ")";
    panel.ylabel = "tau_{int} estimate (N m)";
    // Measured at the grid's caps only: each one marked.
    PlotSeries rms{"noise rms", {}, PlotStyle::kLinePoints}, peak{"noise peak", {}, PlotStyle::kLinePoints};
    for (const CapTuning* cap : caps) {
      rms.y.push_back(cap->joints[i].noise_rms);
      peak.y.push_back(cap->joints[i].noise_peak);
    }
    panel.series = {rms, peak};
    if (!options.noise_target.empty()) {
      panel.series.push_back(
          {"target rms", std::vector<double>(caps.size(), TargetOf(options, i)), PlotStyle::kDashed});
    }
    spec.panels.push_back(std::move(panel));
  }
  DrawPlot(spec, png_path, outputs);
}

}  // namespace wg2
