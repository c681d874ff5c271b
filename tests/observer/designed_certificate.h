// Certificates made by the design library (wg2-design-gains' DesignGains) for tests that run the
// observer through the certificate gate, as the commands do. Computed once per (model, omega_max)
// and process.
#ifndef WG2_TESTS_OBSERVER_DESIGNED_CERTIFICATE_H_
#define WG2_TESTS_OBSERVER_DESIGNED_CERTIFICATE_H_

#include "observer/certificate.h"
#include "observer/robot_model.h"

namespace wg2::testing {

// The certified design for the built-in WG2 at a single bandwidth cap omega_max [rad/s]; the test
// fails (throws std::runtime_error) when the design is not certified.
const Certificate& DesignedWg2Certificate(double omega_max);

}  // namespace wg2::testing

#endif  // WG2_TESTS_OBSERVER_DESIGNED_CERTIFICATE_H_
