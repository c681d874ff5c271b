// The NDO (observer/ndo.h) behind plain arrays of doubles, for the interfaces that hand it raw
// buffers: the C interface (drivers/wg2_ndo.h) and the UDP bridge (drivers/udp_bridge.h). For two
// joints it runs the fixed-size NdoTpl<2>, which allocates nothing; otherwise the Eigen::Dynamic one,
// whose Step allocates nothing either once constructed (observer/ndo.h).
//
//   const std::unique_ptr<wg2::ArrayNdo> ndo = wg2::ArrayNdo::Make(gains);
//   ndo->Step(t, q, dq, tau, tau_d_hat, tau_fri_hat, tau_int_hat, &status);  // arrays of dof()
#ifndef WG2_OBSERVER_ARRAY_NDO_H_
#define WG2_OBSERVER_ARRAY_NDO_H_

#include <cstdint>
#include <memory>

#include "observer/ndo.h"

namespace wg2 {

class ArrayNdo {
 public:
  virtual ~ArrayNdo() = default;

  // Not real-time. Throws std::invalid_argument as NdoTpl's constructor does.
  static std::unique_ptr<ArrayNdo> Make(const CertifiedGains& gains, const NdoOptions& options = {});

  virtual int dof() const noexcept = 0;
  virtual double rate_hz() const noexcept = 0;
  // One step of NdoTpl::Step with inputs q, dq, tau [dof()] and the estimates written into the
  // output arrays [dof()] that are not null. Real-time: no allocation, no exception.
  virtual void Step(double t, const double* q, const double* dq, const double* tau, double* tau_d_hat,
                    double* tau_fri_hat, double* tau_int_hat, std::uint32_t* status) noexcept = 0;
  virtual void Reset() noexcept = 0;
};

}  // namespace wg2

#endif  // WG2_OBSERVER_ARRAY_NDO_H_
