#include "design/box_samples.h"

#include <random>

namespace wg2 {

std::vector<Eigen::VectorXd> BoxGrid(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                                     const std::vector<int>& coordinates, int per_coordinate) {
  const Eigen::VectorXd centre = 0.5 * (lo + hi);
  const int d = static_cast<int>(coordinates.size());
  const int g = per_coordinate;
  long total = 1;
  for (int s = 0; s < d; ++s) total *= g;
  std::vector<Eigen::VectorXd> points;
  points.reserve(total);
  for (long index = 0; index < total; ++index) {
    Eigen::VectorXd q = centre;
    long rest = index;
    for (int s = 0; s < d; ++s) {
      const int k = coordinates[s];
      q(k) = lo(k) + (hi(k) - lo(k)) * (rest % g) / (g - 1);
      rest /= g;
    }
    points.push_back(q);
  }
  return points;
}

std::vector<Eigen::VectorXd> BoxRandomPoints(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                                             const std::vector<int>& coordinates, int count,
                                             std::uint64_t seed) {
  const Eigen::VectorXd centre = 0.5 * (lo + hi);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Eigen::VectorXd> points;
  points.reserve(count);
  for (int p = 0; p < count; ++p) {
    Eigen::VectorXd q = centre;
    for (int k : coordinates) q(k) = lo(k) + (hi(k) - lo(k)) * unit(rng);
    points.push_back(q);
  }
  return points;
}

}  // namespace wg2
