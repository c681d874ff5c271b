// Mathematical constants of the project, one definition each (double precision).
#ifndef WG2_OBSERVER_MATH_CONSTANTS_H_
#define WG2_OBSERVER_MATH_CONSTANTS_H_

namespace wg2 {

inline constexpr double kPi = 3.14159265358979323846;

}  // namespace wg2

#endif  // WG2_OBSERVER_MATH_CONSTANTS_H_
