// How numbers are written in messages, summaries and reports: one formatter for the whole project.
// Files that must read back to the same bits (certificates, logs, the C gain header) print 17
// significant digits through their own writers (observer/io/); these are for people.
#ifndef WG2_OBSERVER_FORMAT_H_
#define WG2_OBSERVER_FORMAT_H_

#include <string>

namespace wg2 {

// `value` with `significant_digits` significant digits in the shortest of fixed and scientific
// notation, as std::ostream does with precision(significant_digits): 0.00120289, 1.5e-07, 20.
// 17 digits read back to the same double.
std::string FormatNumber(double value, int significant_digits = 6);

// a and b, each with the fewest significant digits (at least min_digits, at most 17) at which the
// two print differently, so that a message comparing them shows the relation its words state:
// "0.0012028912 exceeds 0.0012028907" rather than "0.00120289 exceeds 0.00120289" (issue 15).
// Equal values print with min_digits.
struct DistinctNumbers {
  std::string a, b;
};
DistinctNumbers FormatDistinct(double a, double b, int min_digits = 6);

// `value` with `decimals` digits after the point ("%.*f"): 19.0643 for (19.06431, 4).
std::string FormatFixed(double value, int decimals);

}  // namespace wg2

#endif  // WG2_OBSERVER_FORMAT_H_
