// The robust-regression constants and helpers both identifications use (friction_fit.h,
// inertia_identification.h): the Huber loss scaled from the median absolute deviation.
#ifndef WG2_DESIGN_IDENTIFICATION_ROBUST_STATISTICS_H_
#define WG2_DESIGN_IDENTIFICATION_ROBUST_STATISTICS_H_

#include <algorithm>
#include <vector>

namespace wg2 {

inline constexpr double kHuberEfficiency = 1.345;  // Huber's constant for 95% efficiency at the normal
inline constexpr double kMadToSigma = 1.4826;      // sigma = 1.4826 MAD for normal residuals

// The upper median (the element at size / 2 of the sorted values); 0 for none.
inline double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  return v[mid];
}

}  // namespace wg2

#endif  // WG2_DESIGN_IDENTIFICATION_ROBUST_STATISTICS_H_
