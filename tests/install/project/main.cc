// Uses the installed wg2_ndo package as a lab's own program would: the WG2 model file the package
// installs, a certificate made by the installed wg2-design-gains, the C++ observer through the
// certificate gate, and the C interface; both observers must agree to the bit.
//
//   outside CERT        prints "outside project: ok" and exits 0, or says what failed and exits 1
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>

#include "verify/certificate_gate.h"
#include "observer/io/certificate_json.h"
#include "observer/io/model_yaml.h"
#include "observer/ndo.h"
#include "drivers/wg2_ndo.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: outside CERT\n");
    return 1;
  }
  try {
    const wg2::RobotModel model = wg2::LoadRobotModelFile(WG2_NDO_MODEL);
    const wg2::Certificate certificate = wg2::LoadCertificateFile(argv[1]);
    const wg2::CertifiedGains gains = wg2::RequireCertifiedGains(model, certificate, argv[1]);
    wg2::Ndo2 ndo(gains);
    char error[1024];
    wg2_ndo* c_ndo = nullptr;
    if (wg2_ndo_create(WG2_NDO_MODEL, argv[1], &c_ndo, error, sizeof error) != WG2_NDO_OK) {
      std::fprintf(stderr, "outside: wg2_ndo_create: %s\n", error);
      return 1;
    }
    int differences = 0;
    double tau_int_hat[2] = {0.0, 0.0};
    std::uint32_t status = 0;
    for (int k = 0; k < 1000; ++k) {
      const double t = k / gains.rate_hz();
      const wg2::Ndo2::Vector q(0.4 * std::sin(t), -0.2 * std::cos(2 * t));
      const wg2::Ndo2::Vector dq(0.4 * std::cos(t), 0.4 * std::sin(2 * t));
      const wg2::Ndo2::Vector tau(0.1, 0.02);
      const wg2::Ndo2::Output& out = ndo.Step(t, q, dq, tau);
      wg2_ndo_step(c_ndo, t, q.data(), dq.data(), tau.data(), nullptr, nullptr, tau_int_hat, &status);
      if (out.tau_int_hat(0) != tau_int_hat[0] || out.tau_int_hat(1) != tau_int_hat[1] ||
          out.status != status) {
        ++differences;
      }
    }
    wg2_ndo_destroy(c_ndo);
    if (differences != 0 || status != wg2::NdoStatus::kOk) {
      std::fprintf(stderr, "outside: %d differences between the C++ and C observers, status %u\n",
                   differences, status);
      return 1;
    }
    std::printf("outside project: ok (model %s, tau_int_hat %.6f %.6f N*m)\n", model.name.c_str(),
                tau_int_hat[0], tau_int_hat[1]);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "outside: %s\n", e.what());
    return 1;
  }
}
