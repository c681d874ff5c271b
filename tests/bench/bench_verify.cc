// Verification benchmarks: wg2::VerifyCertificate (verify/verify_certificate.h) on the WG2
// certificate, as the observer's certificate gate runs it at configure time, and its parts: the
// interval dynamics over one cell (the branch and bound's unit of work) and one eigenvalue bound.
// Target: the whole WG2 verification well under 1 s in Release.
// Run: wg2-bench --benchmark_filter=Verify
#include <benchmark/benchmark.h>

#include "observer/io/builtin_models.h"
#include "observer/math/constants.h"
#include "tests/testing/test_certificates.h"
#include "verify/branch_and_bound.h"
#include "verify/verify_certificate.h"
#include "verify/workspace_tree.h"

namespace wg2 {
namespace {

const Certificate& Wg2TestCertificate() {
  static const Certificate certificate = testing::BuildTestCertificate(BuiltinWg2Model());
  return certificate;
}

// Every hypothesis of the WG2 certificate, from scratch (a new cell tree each time).
void BM_VerifyWg2Certificate(benchmark::State& state) {
  const Certificate& c = Wg2TestCertificate();
  int cells = 0;
  for (auto _ : state) {
    const VerifyReport report = VerifyCertificate(BuiltinWg2Model(), c);
    if (!report.AllProven()) state.SkipWithError("the WG2 certificate is not proven");
    cells = report.figures.cells;
    benchmark::DoNotOptimize(report.alpha_proven);
  }
  state.counters["cells"] = cells;
}
BENCHMARK(BM_VerifyWg2Certificate)->Unit(benchmark::kMillisecond);

// One cell of the q-box: a point-interval evaluation at the centre and a Jet-over-interval pass
// over the cell (workspace_tree.h), through splitting a fresh root.
void BM_VerifyCellEnclosure(benchmark::State& state) {
  const Certificate& c = Wg2TestCertificate();
  const Eigen::Vector2d lo(c.q_min[0], c.q_min[1]), hi(c.q_max[0], c.q_max[1]);
  for (auto _ : state) {
    state.PauseTiming();
    verify::WorkspaceTree tree(BuiltinWg2Model(), lo, hi);
    state.ResumeTiming();
    benchmark::DoNotOptimize(tree.Children(verify::WorkspaceTree::kRoot));
  }
  state.SetItemsProcessed(2 * state.iterations());
}
BENCHMARK(BM_VerifyCellEnclosure)->Unit(benchmark::kMicrosecond);

// One rigorous lower bound of a generalized eigenvalue over a cell (eq 8's rate objective).
void BM_VerifyEigenvalueBound(benchmark::State& state) {
  const Certificate& c = Wg2TestCertificate();
  const Eigen::Vector2d lo(c.q_min[0], c.q_min[1]), hi(c.q_max[0], c.q_max[1]);
  verify::WorkspaceTree tree(BuiltinWg2Model(), lo, hi);
  const int cell = tree.Children(verify::WorkspaceTree::kRoot).first;
  verify::AffineMatrixFunction a;
  a.constant = ToInterval(c.Y + c.Y.transpose());
  a.mdot_coefficient = -1.0;
  verify::AffineMatrixFunction b;
  b.mass_coefficient = 2.0;
  const verify::AffineObjective objective(a, false, b);
  const Eigen::Vector2d v(c.dq_max[0], c.dq_max[1]);
  for (auto _ : state) benchmark::DoNotOptimize(objective.LowerBound(tree.cell(cell), v, kInf));
}
BENCHMARK(BM_VerifyEigenvalueBound)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace wg2
