#include "observer/ndo.h"

#include <sstream>
#include <stdexcept>
#include <utility>

#include "observer/format.h"

namespace wg2 {
namespace {

bool AllFinite(const std::vector<double>& v) {
  for (double x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

}  // namespace

std::string NdoStatusToString(std::uint32_t status) {
  if (status == NdoStatus::kOk) return "ok";
  static constexpr std::pair<std::uint32_t, const char*> kNames[] = {
      {NdoStatus::kNonFiniteInput, "non-finite-input"},
      {NdoStatus::kInputOutOfRange, "input-out-of-range"},
      {NdoStatus::kTimeStepMismatch, "time-step-mismatch"},
      {NdoStatus::kOutsideWorkspace, "outside-workspace"},
      {NdoStatus::kNotInitialised, "not-initialised"},
      {NdoStatus::kNumericalFault, "numerical-fault"},
  };
  std::string out;
  std::uint32_t known = 0;
  for (const auto& [bit, name] : kNames) {
    known |= bit;
    if (status & bit) {
      if (!out.empty()) out += "|";
      out += name;
    }
  }
  if (status & ~known) {
    if (!out.empty()) out += "|";
    out += "unknown(" + std::to_string(status & ~known) + ")";
  }
  return out;
}

CertifiedGains::CertifiedGains(RobotModel model, Certificate certificate)
    : model_(std::move(model)), certificate_(std::move(certificate)) {
  const Certificate& c = certificate_;
  const int n = c.dof();
  auto fail = [](const std::string& why) {
    throw std::invalid_argument("certified gains: " + why);
  };
  if (n == 0) fail("the certificate has no joints");
  if (model_.dof() != n) {
    fail("the model has " + std::to_string(model_.dof()) + " joints, the certificate " +
         std::to_string(n));
  }
  if (static_cast<int>(c.q_max.size()) != n || static_cast<int>(c.dq_max.size()) != n) {
    fail("workspace vectors of different lengths");
  }
  if (!AllFinite(c.q_min) || !AllFinite(c.q_max) || !AllFinite(c.dq_max)) {
    fail("workspace bounds must be finite");
  }
  for (int i = 0; i < n; ++i) {
    if (!(c.q_min[i] < c.q_max[i]) || !(c.dq_max[i] > 0.0)) {
      fail("workspace of joint " + std::to_string(i + 1) + " is empty");
    }
  }
  if (!(std::isfinite(c.rate_hz) && c.rate_hz > 0.0)) {
    fail("rate_hz must be positive, got " + FormatNumber(c.rate_hz, 17));
  }
  if (c.Y.rows() != n || c.Y.cols() != n || !c.Y.allFinite()) {
    fail("Y must be a finite " + std::to_string(n) + " x " + std::to_string(n) + " matrix");
  }
}

bool NdoOptions::IsValid(std::string* why) const {
  auto bad = [why](const std::string& reason) {
    if (why != nullptr) *why = reason;
    return false;
  };
  if (!(std::isfinite(velocity_sanity_factor) && velocity_sanity_factor >= 1.0)) {
    return bad("velocity_sanity_factor must be at least 1, got " + FormatNumber(velocity_sanity_factor, 17));
  }
  if (!(std::isfinite(torque_sanity_factor) && torque_sanity_factor >= 1.0)) {
    return bad("torque_sanity_factor must be at least 1, got " + FormatNumber(torque_sanity_factor, 17));
  }
  if (!(std::isfinite(position_sanity_margin) && position_sanity_margin >= 0.0)) {
    return bad("position_sanity_margin must be non-negative, got " + FormatNumber(position_sanity_margin, 17));
  }
  if (!(std::isfinite(time_step_tolerance) && time_step_tolerance > 0.0 &&
        time_step_tolerance <= kTimeStepTolerance)) {
    return bad("time_step_tolerance must lie in (0, " + FormatNumber(kTimeStepTolerance, 17) +
               "] (the step jitter the discrete proof covers), got " + FormatNumber(time_step_tolerance, 17));
  }
  return true;
}

namespace internal {

void CheckNdoConfiguration(const CertifiedGains& gains, const NdoOptions& options, int fixed_size) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("observer options: " + why);
  if (fixed_size != Eigen::Dynamic && gains.dof() != fixed_size) {
    throw std::invalid_argument("the certificate is for " + std::to_string(gains.dof()) +
                                " joints; this observer is built for " +
                                std::to_string(fixed_size));
  }
  const FrictionForm form = options.friction_form.value_or(gains.model().friction_form);
  if (form == FrictionForm::kSmooth) {
    for (int i = 0; i < gains.dof(); ++i) {
      if (!gains.model().joints[i].friction.has_smooth) {
        throw std::invalid_argument("friction form 'smooth' asked for, but joint " +
                                    std::to_string(i + 1) + " of model '" + gains.model().name +
                                    "' has no smooth friction model");
      }
    }
  }
}

}  // namespace internal

template class NdoBackwardEuler<2>;
template class NdoBackwardEuler<Eigen::Dynamic>;
template class NdoTpl<2>;
template class NdoTpl<Eigen::Dynamic>;

}  // namespace wg2
