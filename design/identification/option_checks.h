// The checks behind the identification options' IsValid(std::string* why) (the Ceres habit): each
// returns whether a value is usable and, when it is not, writes "option: reason" into *why (unless
// why is null). Options are named as the commands spell them ("--filter-hz").
#ifndef WG2_DESIGN_IDENTIFICATION_OPTION_CHECKS_H_
#define WG2_DESIGN_IDENTIFICATION_OPTION_CHECKS_H_

#include <cmath>
#include <string>

#include "observer/format.h"

namespace wg2 {

class OptionChecks {
 public:
  explicit OptionChecks(std::string* why) : why_(why) {}

  // Always false: `option` is unusable for `reason`.
  bool Fail(const std::string& option, const std::string& reason) const {
    if (why_ != nullptr) *why_ = option + ": " + reason;
    return false;
  }
  // value finite and > 0.
  bool Positive(double value, const char* option) const {
    return (std::isfinite(value) && value > 0.0) ||
           Fail(option, "must be positive, got " + FormatNumber(value));
  }
  // value finite and >= 0.
  bool NonNegative(double value, const char* option) const {
    return (std::isfinite(value) && value >= 0.0) ||
           Fail(option, "must not be negative, got " + FormatNumber(value));
  }

 private:
  std::string* why_;
};

}  // namespace wg2

#endif  // WG2_DESIGN_IDENTIFICATION_OPTION_CHECKS_H_
