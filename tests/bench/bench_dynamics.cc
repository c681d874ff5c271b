// Dynamics benchmarks: the project's templated dynamics (observer/dynamics.h) for WG2 in double,
// fixed size N = 2 (the 1 kHz observer's path) and Eigen::Dynamic, against KDL's ChainDynParam on
// the same chain and the same states. Target: ours at least 10x faster than KDL.
//
// Each iteration takes the next of a precomputed set of random states (so nothing can be hoisted
// out of the loop or constant-folded) and keeps the results observable with DoNotOptimize.
// Run: wg2-bench --benchmark_filter=Dynamics
#include <cstddef>
#include <vector>

#include <benchmark/benchmark.h>

#include "observer/chain.h"
#include "observer/dynamics.h"
#include "tests/testing/kdl_oracle.h"
#include "tests/testing/test_models.h"

namespace wg2 {
namespace {

// A power of two, so the state index wraps with a mask; 1024 states of 2 x 2 doubles stay in L1.
constexpr std::size_t kStateCount = 1024;

// Random states over the WG2 workspace (fixed seed: every benchmark sees the same ones).
const std::vector<testing::JointState>& Wg2States() {
  static const std::vector<testing::JointState> states =
      testing::RandomStates(testing::Wg2ModelFromSpec(), kStateCount, 1.0, 2015);
  return states;
}

// The benchmark loop: one evaluate(k) per iteration on the next state index k, wrapping through
// kStateCount states; ClobberMemory after each so that the results are written every time.
template <typename Evaluate>
void CycleThroughStates(benchmark::State& state, const Evaluate& evaluate) {
  std::size_t k = 0;
  for (auto _ : state) {
    evaluate(k);
    benchmark::ClobberMemory();
    k = (k + 1) & (kStateCount - 1);
  }
}

// Keeps M, C dq and G observable: what both ours and KDL compute.
template <typename Outputs>
void KeepMassCoriolisGravity(const Outputs& out) {
  benchmark::DoNotOptimize(out.M.data());
  benchmark::DoNotOptimize(out.C_dq.data());
  benchmark::DoNotOptimize(out.G.data());
}

// M, C (with C dq), G and dM/dt (and every dM/dq_k) for WG2 in one ComputeDynamics call, fixed N
// = 2.
void BM_Dynamics_WG2(benchmark::State& state) {
  const Chain2d chain = MakeChain<double, 2>(testing::Wg2ModelFromSpec());
  DynamicsData<double, 2> data(2);
  std::vector<Eigen::Vector2d> q, dq;
  for (const testing::JointState& s : Wg2States()) {
    q.emplace_back(s.q);
    dq.emplace_back(s.dq);
  }
  CycleThroughStates(state, [&](std::size_t k) {
    ComputeDynamics(chain, q[k], dq[k], &data);
    KeepMassCoriolisGravity(data);
    benchmark::DoNotOptimize(data.Mdot.data());
  });
}
BENCHMARK(BM_Dynamics_WG2);

// The same through the Eigen::Dynamic instantiation (any joint count, sized at construction).
void BM_Dynamics_WG2_Dynamic(benchmark::State& state) {
  const ChainXd chain = MakeChain<double, Eigen::Dynamic>(testing::Wg2ModelFromSpec());
  DynamicsData<double, Eigen::Dynamic> data(2);
  const std::vector<testing::JointState>& states = Wg2States();
  CycleThroughStates(state, [&](std::size_t k) {
    ComputeDynamics(chain, states[k].q, states[k].dq, &data);
    KeepMassCoriolisGravity(data);
    benchmark::DoNotOptimize(data.Mdot.data());
  });
}
BENCHMARK(BM_Dynamics_WG2_Dynamic);

// KDL on the same chain and states: JntToMass + JntToCoriolis + JntToGravity (KdlOracle::Evaluate
// into preallocated outputs). KDL has no dM/dt (nor dM/dq, nor the matrix C: only the vector
// C(q, dq) dq), so it does strictly less work than BM_Dynamics_WG2 for the comparison.
void BM_Dynamics_KDL(benchmark::State& state) {
  testing::KdlOracle oracle(testing::Wg2ModelFromSpec());
  testing::KdlDynamics out;
  out.M.resize(2, 2);
  out.C_dq.resize(2);
  out.G.resize(2);
  const std::vector<testing::JointState>& states = Wg2States();
  CycleThroughStates(state, [&](std::size_t k) {
    oracle.Evaluate(states[k].q, states[k].dq, &out);
    KeepMassCoriolisGravity(out);
  });
}
BENCHMARK(BM_Dynamics_KDL);

}  // namespace
}  // namespace wg2
