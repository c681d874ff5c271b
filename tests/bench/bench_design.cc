// Gain-design benchmarks (design/gain_design.h) on WG2 at omega_max = 20 rad/s: the whole design,
// each stage alone (bounds; the two SDP stages by Ipopt on the final sample set; the cutting-plane
// loop; the certification), and the same two SDP stages solved by csdp through SDPA files.
// Target: BM_DesignGains_WG2 under 1 s. Run: wg2-bench --benchmark_filter=Design
#include <benchmark/benchmark.h>

#include "design/gain_design.h"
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
