#include "tests/observer/designed_certificate.h"

#include <map>
#include <stdexcept>

#include "design/gain_design.h"
#include "observer/io/builtin_models.h"

namespace wg2::testing {

const Certificate& DesignedWg2Certificate(double omega_max) {
  static std::map<double, Certificate> cache;
  auto it = cache.find(omega_max);
  if (it == cache.end()) {
    DesignOptions options;
    options.omega_max = {omega_max};
    const DesignResult result = DesignGains(BuiltinWg2Model(), options);
    if (result.status != DesignStatus::kCertified) {
      throw std::runtime_error("the WG2 design at omega_max " + std::to_string(omega_max) +
                               " is not certified: " + result.message);
    }
    it = cache.emplace(omega_max, result.certificate).first;
  }
  return it->second;
}

}  // namespace wg2::testing
