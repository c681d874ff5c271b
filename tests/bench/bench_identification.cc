// Identification benchmarks: the Jet regressor of one state (observer/dynamics.h with
// ceres::Jet<double, 10>, one link seeded at a time) and a whole inertia identification of a 20 s
// simulated exciting log (parallel filtering, base parameters, the log-Cholesky Ceres fit).
// Run: wg2-bench --benchmark_filter=Identification
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "design/identification/inertia_identification.h"
#include "observer/io/builtin_models.h"
#include "tests/design/identification/sim_logs.h"

namespace wg2 {
namespace {

void BM_Identification_RegressorOneState(benchmark::State& state) {
  const RobotModel& model = BuiltinWg2Model();
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::VectorXd> q, dq, ddq;
  for (int k = 0; k < 64; ++k) {
    q.push_back(Eigen::Vector2d(u(rng), u(rng)));
    dq.push_back(Eigen::Vector2d(u(rng), u(rng)));
    ddq.push_back(Eigen::Vector2d(u(rng), u(rng)));
  }
  size_t k = 0;
  for (auto _ : state) {
    const Eigen::MatrixXd W = RigidBodyRegressor(model, q[k], dq[k], ddq[k]);
    benchmark::DoNotOptimize(W.data());
    k = (k + 1) & 63;
  }
}
BENCHMARK(BM_Identification_RegressorOneState);

void BM_Identification_InertiaFromTwentySecondLog(benchmark::State& state) {
  const RecordedLog log = testing::ExcitingLog(testing::PerturbedWg2(), 20.0,
                                               TrueFriction::kSimplifiedPlusViscous, 0.005, 7);
  for (auto _ : state) {
    const InertiaIdentification id = IdentifyInertia(BuiltinWg2Model(), log);
    benchmark::DoNotOptimize(id.theta.data());
  }
}
BENCHMARK(BM_Identification_InertiaFromTwentySecondLog)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace wg2
