// wg2-simulate and wg2-replay through their library calls (drivers/commands.h), on files: a log
// written by the simulation replays to the same estimates as the online run; a refused certificate
// never configures an observer (and no estimates file appears); bad logs are refused with the row.
#include "drivers/commands.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>

#include "observer/io/log_files.h"
#include "observer/io/atomic_file.h"
#include "observer/io/certificate_json.h"
#include "observer/io/input_error.h"
#include "tests/testing/test_certificates.h"

namespace wg2 {
namespace {

namespace fs = std::filesystem;

class CommandFiles : public ::testing::Test {
 protected:
  CommandFiles() {
    dir_ = fs::path(::testing::TempDir()) /
           ("wg2-replay-test-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    WriteCertificateFile(Path("gains.json"), testing::DesignedWg2Certificate());
    WriteFileAtomically(Path("steps.csv"),
                        "t,tau_int1,tau_int2\n0,0,0\n1,0,0\n1.01,0.2,-0.05\n3,0.2,-0.05\n3.01,0,0\n");
  }
  ~CommandFiles() override { fs::remove_all(dir_); }

  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  SimulateArgs Simulate() const {
    SimulateArgs args;
    args.observer.cert_path = Path("gains.json");
    args.profile_path = Path("steps.csv");
    args.simulation.duration = 4.0;
    args.simulation.torque_noise = 0.001;
    args.out_path = Path("log.csv");
    args.estimates_path = Path("online.csv");
    return args;
  }

  ReplayArgs Replay() const {
    ReplayArgs args;
    args.observer.cert_path = Path("gains.json");
    args.log_path = Path("log.csv");
    args.out_path = Path("replayed.csv");
    return args;
  }

  fs::path dir_;
};

TEST_F(CommandFiles, ReplayGivesTheOnlineEstimates) {
  std::ostringstream out;
  ASSERT_EQ(RunSimulate(Simulate(), out), 0) << out.str();
  EXPECT_NE(out.str().find("summary interaction joint1"), std::string::npos) << out.str();
  ASSERT_EQ(RunReplay(Replay(), out), 0) << out.str();
  const EstimatesTable online = ReadEstimates(Path("online.csv"), 2);
  const EstimatesTable replayed = ReadEstimates(Path("replayed.csv"), 2);
  ASSERT_EQ(online.samples(), 4001);
  ASSERT_EQ(replayed.samples(), online.samples());
  // The log keeps every double exactly (shortest round-trip text), and replay runs the same loop:
  // the estimates agree to the last bit, so the files are identical.
  EXPECT_TRUE(online.tau_int_hat == replayed.tau_int_hat);
  EXPECT_TRUE(online.tau_d_hat == replayed.tau_d_hat);
  EXPECT_TRUE(online.tau_fri_hat == replayed.tau_fri_hat);
  EXPECT_EQ(online.status, replayed.status);
  EXPECT_EQ(ReadTextFile(Path("online.csv")), ReadTextFile(Path("replayed.csv")));
}

TEST_F(CommandFiles, ReplayWithAnotherPlacementDiffers) {
  std::ostringstream out;
  ASSERT_EQ(RunSimulate(Simulate(), out), 0);
  ReplayArgs args = Replay();
  args.observer.friction_placement = FrictionPlacement::kAfter;
  args.observer.friction_form = FrictionForm::kOriginal;
  ASSERT_EQ(RunReplay(args, out), 0);
  const EstimatesTable online = ReadEstimates(Path("online.csv"), 2);
  const EstimatesTable replayed = ReadEstimates(Path("replayed.csv"), 2);
  EXPECT_GT((online.tau_int_hat - replayed.tau_int_hat).cwiseAbs().maxCoeff(), 1e-3);
}

TEST_F(CommandFiles, RefusedCertificateConfiguresNoObserverAndWritesNothing) {
  std::ostringstream out;
  ASSERT_EQ(RunSimulate(Simulate(), out), 0);
  Certificate bad = testing::DesignedWg2Certificate();
  bad.Y *= 3.0;  // eig(L) up to 60 rad/s against omega_max 20
  bad.X = bad.Y.inverse();
  WriteCertificateFile(Path("bad.json"), bad);
  ReplayArgs args = Replay();
  args.observer.cert_path = Path("bad.json");
  try {
    RunReplay(args, out);
    ADD_FAILURE() << "replayed with a refused certificate";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), Path("bad.json"));
    EXPECT_NE(std::string(e.what()).find("bandwidth"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(Path("replayed.csv")));
  EXPECT_EQ(out.str().find("replay:"), std::string::npos);  // no observer ran
  // The same in the simulation: no log, no estimates.
  SimulateArgs sim = Simulate();
  sim.observer.cert_path = Path("bad.json");
  sim.out_path = Path("log2.csv");
  sim.estimates_path = Path("est2.csv");
  EXPECT_THROW(RunSimulate(sim, out), InputError);
  EXPECT_FALSE(fs::exists(Path("log2.csv")));
  EXPECT_FALSE(fs::exists(Path("est2.csv")));
}

TEST_F(CommandFiles, ReplayRefusesALogAtAnotherRateWithTheRow) {
  std::string text = "t,q1,q2,dq1,dq2,tau1,tau2\n";
  for (int k = 0; k < 10; ++k) text += std::to_string(k * 0.002) + ",0,0,0,0,0,0\n";
  WriteFileAtomically(Path("log.csv"), text);
  std::ostringstream out;
  try {
    RunReplay(Replay(), out);
    ADD_FAILURE() << "accepted a 500 Hz log for a 1 kHz certificate";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), Path("log.csv"));
    EXPECT_EQ(e.line(), 3);
    EXPECT_NE(e.reason().find("1000 Hz"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(Path("replayed.csv")));
}

TEST_F(CommandFiles, SimulateNeedsACertificateForEstimates) {
  SimulateArgs args = Simulate();
  args.observer.cert_path.clear();
  std::ostringstream out;
  try {
    RunSimulate(args, out);
    ADD_FAILURE() << "estimates without a certificate";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--estimates");
  }
  args.estimates_path.clear();
  EXPECT_EQ(RunSimulate(args, out), 0);  // a log alone needs no observer
  EXPECT_EQ(ReadRecordedLog(Path("log.csv"), 2).samples(), 4001);
}

TEST(CommandOptions, SpellingsAndRefusals) {
  EXPECT_EQ(ParseFrictionForm("original", "--friction-form"), FrictionForm::kOriginal);
  EXPECT_EQ(ParseFrictionPlacement("after", "--friction-placement"), FrictionPlacement::kAfter);
  EXPECT_EQ(ParseTrueFriction("simplified+viscous", "--true-friction"), TrueFriction::kSimplifiedPlusViscous);
  EXPECT_EQ(ParseTrajectoryKind("constant-velocity", "--trajectory"), TrajectoryKind::kConstantVelocity);
  try {
    ParseFrictionForm("coulomb", "--friction-form");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--friction-form");
    EXPECT_NE(e.reason().find("original, simplified, smooth"), std::string::npos);
  }
}

}  // namespace
}  // namespace wg2
