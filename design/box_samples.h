// Sample points of a box [lo, hi] of joint positions along some of its coordinates, the others at the
// centre: the double evaluations that give design/'s searches their incumbents and its reported
// figures their attained values (never a bound: the bounds are proven by branch and bound).
#ifndef WG2_DESIGN_BOX_SAMPLES_H_
#define WG2_DESIGN_BOX_SAMPLES_H_

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace wg2 {

// The regular grid of per_coordinate points (faces included, per_coordinate >= 2) along each of
// `coordinates`, the first coordinate varying fastest; the centre alone when `coordinates` is empty.
std::vector<Eigen::VectorXd> BoxGrid(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                                     const std::vector<int>& coordinates, int per_coordinate);

// `count` points drawn uniformly along `coordinates` (std::mt19937_64 from `seed`: reproducible).
std::vector<Eigen::VectorXd> BoxRandomPoints(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                                             const std::vector<int>& coordinates, int count,
                                             std::uint64_t seed);

}  // namespace wg2

#endif  // WG2_DESIGN_BOX_SAMPLES_H_
