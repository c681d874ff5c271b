// Gain-design benchmarks (design/gain_design.h) on WG2 at omega_max = 20 rad/s: the whole design,
// each stage alone (bounds; the two SDP stages by Ipopt on the final sample set; the cutting-plane
// loop; the certification), and the same two SDP stages solved by csdp through SDPA files; a 3-DOF
// arm designed in the direct form and its certificate verified, on 1 and 2 threads.
// Target: BM_DesignGains_WG2 under 1 s. Run: wg2-bench --benchmark_filter=Design
#include <benchmark/benchmark.h>

#include "design/gain_design.h"
#include "verify/verify_certificate.h"
#include "tests/design/csdp_oracle.h"
#include "tests/testing/test_models.h"

namespace wg2 {
namespace {

constexpr double kOmega = 20.0;

struct Wg2Fixture {
  RobotModel model = testing::Wg2ModelFromSpec();
  DesignOptions options;
  Eigen::VectorXd omega = Eigen::Vector2d(kOmega, kOmega);
  WorkspaceBounds bounds;
  GainSdpResult sdp;
  Wg2Fixture() {
    options.omega_max = {kOmega};
    bounds = CertifyWorkspaceBounds(model);
    sdp = SolveGainSdp(model, bounds, omega, options);
  }
};

const Wg2Fixture& Fixture() {
  static const Wg2Fixture fixture;
  return fixture;
}

void BM_DesignGains_WG2(benchmark::State& state) {
  DesignOptions options;
  options.omega_max = {kOmega};
  const RobotModel model = testing::Wg2ModelFromSpec();
  for (auto _ : state) {
    const DesignResult r = DesignGains(model, options);
    benchmark::DoNotOptimize(r.certificate.alpha);
    if (r.status != DesignStatus::kCertified) state.SkipWithError("not certified");
  }
}
BENCHMARK(BM_DesignGains_WG2)->Unit(benchmark::kMillisecond);

// The whole design of a 3-DOF arm (the PUMA 560's first three joints) in the direct form, on
// state.range(0) threads.
void BM_DesignGains_PumaArm_Direct(benchmark::State& state) {
  DesignOptions options;
  options.form = DesignForm::kDirect;
  options.threads = static_cast<int>(state.range(0));
  const RobotModel model = testing::Puma560ArmExample();
  for (auto _ : state) {
    const DesignResult r = DesignGains(model, options);
    benchmark::DoNotOptimize(r.certificate.alpha);
    if (r.status != DesignStatus::kCertified) state.SkipWithError("not certified");
  }
}
BENCHMARK(BM_DesignGains_PumaArm_Direct)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// Every hypothesis of `c`, as the gate proves it, on `threads` threads; the cells in a counter.
void RunVerification(benchmark::State& state, const RobotModel& model, const Certificate& c, int threads) {
  VerifyOptions options;
  options.threads = threads;
  int cells = 0;
  for (auto _ : state) {
    const VerifyReport report = VerifyCertificate(model, c, options);
    if (!report.AllProven()) state.SkipWithError(("the " + model.name + " certificate is not proven").c_str());
    cells = report.figures.cells;
    benchmark::DoNotOptimize(report.alpha_proven);
  }
  state.counters["cells"] = cells;
}

// Every hypothesis of that design's certificate, as the gate proves it, on state.range(0) threads.
void BM_VerifyPumaArmCertificate(benchmark::State& state) {
  static const Certificate c = [] {
    DesignOptions options;
    options.form = DesignForm::kDirect;
    return DesignGains(testing::Puma560ArmExample(), options).certificate;
  }();
  RunVerification(state, testing::Puma560ArmExample(), c, static_cast<int>(state.range(0)));
}
BENCHMARK(BM_VerifyPumaArmCertificate)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// The 6-DOF PUMA 560 (examples/puma560) in the direct form as docs/design.md section 3c runs it:
// --cap-margin 0.1, --tol 0.01, 2 threads (a few minutes an iteration: one iteration).
DesignOptions Puma560DirectOptions() {
  DesignOptions options;
  options.form = DesignForm::kDirect;
  options.cap_margin = 0.1;
  options.tol = 0.01;
  options.threads = 2;
  options.time_budget_seconds = 300.0;
  return options;
}

void BM_DesignGains_Puma560(benchmark::State& state) {
  const RobotModel model = testing::Puma560Example();
  for (auto _ : state) {
    const DesignResult r = DesignGains(model, Puma560DirectOptions());
    benchmark::DoNotOptimize(r.certificate.alpha);
    if (r.status != DesignStatus::kCertified) state.SkipWithError("not certified");
    state.counters["alpha"] = r.certificate.alpha;
  }
}
BENCHMARK(BM_DesignGains_Puma560)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

// Every hypothesis of that design's certificate, as the gate proves it, on 2 threads.
void BM_VerifyPuma560Certificate(benchmark::State& state) {
  static const Certificate c = DesignGains(testing::Puma560Example(), Puma560DirectOptions()).certificate;
  RunVerification(state, testing::Puma560Example(), c, 2);
}
BENCHMARK(BM_VerifyPuma560Certificate)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

void BM_DesignBounds_WG2(benchmark::State& state) {
  const RobotModel model = testing::Wg2ModelFromSpec();
  for (auto _ : state) {
    const WorkspaceBounds b = CertifyWorkspaceBounds(model);
    benchmark::DoNotOptimize(b.zeta.upper);
  }
}
BENCHMARK(BM_DesignBounds_WG2)->Unit(benchmark::kMillisecond);

// Stage 1 and stage 2 by Ipopt on the design's final sample set.
void BM_DesignSdp_WG2(benchmark::State& state) {
  const Wg2Fixture& f = Fixture();
  for (auto _ : state) {
    const RateStages r = SolveRateStages(f.sdp.input, IpoptOptions{});
    benchmark::DoNotOptimize(r.alpha_star);
    if (!r.ok) state.SkipWithError("Ipopt failed");
  }
}
BENCHMARK(BM_DesignSdp_WG2)->Unit(benchmark::kMillisecond);

// The same two stages by csdp (including writing the SDPA files and starting the process).
void BM_DesignSdp_Csdp(benchmark::State& state) {
  const Wg2Fixture& f = Fixture();
  const GainSdpInput& in = f.sdp.input;
  const std::string prefix = testing::ScratchPrefix("bench_csdp");
  for (auto _ : state) {
    const double alpha = testing::CsdpStage1Alpha(in.zeta, in.M_star, in.omega, in.M_samples, prefix);
    const double trace = testing::CsdpStage2Trace(in.zeta, in.M_star, in.omega, in.M_samples,
                                                  kStage2AlphaFraction * alpha, prefix);
    benchmark::DoNotOptimize(trace);
  }
}
BENCHMARK(BM_DesignSdp_Csdp)->Unit(benchmark::kMillisecond);

// The SDP with cutting planes (interval search of the cap after each solve).
void BM_DesignCuttingPlanes_WG2(benchmark::State& state) {
  const Wg2Fixture& f = Fixture();
  for (auto _ : state) {
    const GainSdpResult r = SolveGainSdp(f.model, f.bounds, f.omega, f.options);
    benchmark::DoNotOptimize(r.Y.data());
  }
}
BENCHMARK(BM_DesignCuttingPlanes_WG2)->Unit(benchmark::kMillisecond);

void BM_DesignCertification_WG2(benchmark::State& state) {
  const Wg2Fixture& f = Fixture();
  for (auto _ : state) {
    const GainCertification c = CertifyGains(f.model, f.bounds, f.omega, f.sdp, f.options);
    benchmark::DoNotOptimize(c.alpha);
    if (!c.certified) state.SkipWithError("not certified");
  }
}
BENCHMARK(BM_DesignCertification_WG2)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace wg2
