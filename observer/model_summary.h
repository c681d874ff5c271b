// Figures that describe a model at a glance (wg2-model check): masses, workspace, and the range of
// the mass matrix's eigenvalues over a grid of the workspace. Sampled, not certified: design/ and
// verify/ prove bounds; this is for a person reading a new model.
#ifndef WG2_OBSERVER_MODEL_SUMMARY_H_
#define WG2_OBSERVER_MODEL_SUMMARY_H_

#include <vector>

#include <Eigen/Core>

#include "observer/robot_model.h"

namespace wg2 {

struct MassMatrixRange {
  double lambda_min = 0.0;          // smallest eigenvalue of M(q) on the states evaluated [kg*m^2]
  double lambda_max = 0.0;          // largest eigenvalue of M(q) on the states evaluated [kg*m^2]
  Eigen::VectorXd q_at_min, q_at_max;
  int grid_points = 0;              // states evaluated
  int points_per_joint = 0;         // grid resolution along each joint that M depends on; 0: sampled
};

// Evaluates M on a uniform grid of the position box. M never depends on the first joint (moving
// the whole chain about or along the fixed first axis changes no inner product of velocities), so
// q1 is held at the middle of its range; the other joints get `points_per_joint` points each, fewer
// when that would exceed `max_points` states in all. When even 3 points per joint would (13 joints
// and more), a grid says little and costs exponentially in the joints: M is then evaluated at
// `sampled_states` states drawn uniformly from the box (a fixed seed: the same figures every run),
// so that the work grows with the joints' dynamics, not as a power of their count.
MassMatrixRange SampleMassMatrixRange(const RobotModel& model, int points_per_joint = 201,
                                      int max_points = 200000, int sampled_states = 4096);

}  // namespace wg2

#endif  // WG2_OBSERVER_MODEL_SUMMARY_H_
