// Mathematical constants of the project, one definition each (double precision).
#ifndef WG2_OBSERVER_MATH_CONSTANTS_H_
#define WG2_OBSERVER_MATH_CONSTANTS_H_

#include <limits>

namespace wg2 {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kEps = std::numeric_limits<double>::epsilon();  // 2^-52

}  // namespace wg2

#endif  // WG2_OBSERVER_MATH_CONSTANTS_H_
