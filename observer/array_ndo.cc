#include "observer/array_ndo.h"

namespace wg2 {
namespace {

template <int N>
class ArrayNdoTpl final : public ArrayNdo {
 public:
  using Vector = typename NdoTpl<N>::Vector;
  ArrayNdoTpl(const CertifiedGains& gains, const NdoOptions& options)
      : ndo_(gains, options),
        q_(Vector::Zero(gains.dof())),
        dq_(Vector::Zero(gains.dof())),
        tau_(Vector::Zero(gains.dof())) {}

  int dof() const noexcept override { return ndo_.dof(); }
  double rate_hz() const noexcept override { return 1.0 / ndo_.time_step(); }

  void Step(double t, const double* q, const double* dq, const double* tau, double* tau_d_hat,
            double* tau_fri_hat, double* tau_int_hat, std::uint32_t* status) noexcept override {
    const int n = ndo_.dof();
    for (int i = 0; i < n; ++i) {
      q_(i) = q[i];
      dq_(i) = dq[i];
      tau_(i) = tau[i];
    }
    const NdoOutputTpl<N>& out = ndo_.Step(t, q_, dq_, tau_);
    for (int i = 0; i < n; ++i) {
      if (tau_d_hat != nullptr) tau_d_hat[i] = out.tau_d_hat(i);
      if (tau_fri_hat != nullptr) tau_fri_hat[i] = out.tau_fri_hat(i);
      if (tau_int_hat != nullptr) tau_int_hat[i] = out.tau_int_hat(i);
    }
    if (status != nullptr) *status = out.status;
  }

  void Reset() noexcept override { ndo_.Reset(); }

 private:
  NdoTpl<N> ndo_;
  Vector q_, dq_, tau_;  // the inputs as the observer's vectors, sized once
};

}  // namespace

std::unique_ptr<ArrayNdo> ArrayNdo::Make(const CertifiedGains& gains, const NdoOptions& options) {
  if (gains.dof() == 2) return std::make_unique<ArrayNdoTpl<2>>(gains, options);
  return std::make_unique<ArrayNdoTpl<Eigen::Dynamic>>(gains, options);
}

}  // namespace wg2
