// wg2-simulate and wg2-replay through their library calls (drivers/commands.h), on files: a log
// written by the simulation replays to the same estimates as the online run; a refused certificate
// never configures an observer (and no estimates file appears); bad logs are refused with the row.
#include "drivers/commands.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "observer/io/log_files.h"
#include "observer/io/atomic_file.h"
#include "observer/io/certificate_json.h"
#include "observer/io/input_error.h"
#include "observer/ndo.h"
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

TEST_F(CommandFiles, ReplayRefusesALogAtAnotherRate) {
  std::string text = "t,q1,q2,dq1,dq2,tau1,tau2\n";
  for (int k = 0; k < 10; ++k) text += std::to_string(k * 0.002) + ",0,0,0,0,0,0\n";
  WriteFileAtomically(Path("log.csv"), text);
  std::ostringstream out;
  try {
    RunReplay(Replay(), out);
    ADD_FAILURE() << "accepted a 500 Hz log for a 1 kHz certificate";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), Path("log.csv"));
    EXPECT_EQ(e.field(), "t");
    EXPECT_NE(e.reason().find("(500 Hz)"), std::string::npos) << e.what();
    EXPECT_NE(e.reason().find("1000 Hz"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(Path("replayed.csv")));
}

// A simulated log as a real logger would have written it: +-20 us of timestamp jitter on every row,
// and row `dropped` missing; `truth` false also drops the simulation's truth columns.
void RewriteAsRecorded(const std::string& in, const std::string& out, int dropped, bool truth) {
  const RecordedLog log = ReadRecordedLog(in, 2);
  RecordedLogWriter writer(2, truth ? log.extra_columns : std::vector<std::string>{});
  RobotSample s;
  for (int k = 0; k < log.samples(); ++k) {
    if (k == dropped) continue;
    log.GetSample(k, &s);
    s.t += 2e-5 * ((k * 7) % 3 - 1);
    if (!truth) s.extra.resize(0);
    writer.Add(s);
  }
  writer.Write(out);
}

TEST_F(CommandFiles, ReplayRunsAJitteredLogAndHoldsAtADroppedRow) {
  std::ostringstream out;
  ASSERT_EQ(RunSimulate(Simulate(), out), 0) << out.str();
  constexpr int kDropped = 2500;  // 2.5 s, while the user holds a torque
  RewriteAsRecorded(Path("log.csv"), Path("recorded.csv"), kDropped, true);
  ReplayArgs args = Replay();
  args.log_path = Path("recorded.csv");
  std::ostringstream replay_out;
  ASSERT_EQ(RunReplay(args, replay_out), 0) << replay_out.str();
  // The gap is named by the file line of the row after it (header line 1, row k on line k + 2).
  EXPECT_NE(replay_out.str().find("1 gap (1 row missing, first at line " + std::to_string(kDropped + 2) + ")"),
            std::string::npos)
      << replay_out.str();
  const EstimatesTable online = ReadEstimates(Path("online.csv"), 2);
  const EstimatesTable replayed = ReadEstimates(Path("replayed.csv"), 2);
  ASSERT_EQ(replayed.samples(), online.samples() - 1);
  // The observer integrates with the nominal step, so jitter alone changes nothing: up to the gap
  // the estimates are the online ones, bit for bit.
  for (int k = 0; k < kDropped; ++k) {
    ASSERT_TRUE(replayed.tau_int_hat.col(k) == online.tau_int_hat.col(k)) << "sample " << k;
    ASSERT_EQ(replayed.status[k], online.status[k]) << "sample " << k;
  }
  // The sample after the gap is held (flagged), and the observer resumes with the next one.
  EXPECT_TRUE(replayed.status[kDropped] & NdoStatus::kTimeStepMismatch);
  EXPECT_TRUE(replayed.tau_int_hat.col(kDropped) == replayed.tau_int_hat.col(kDropped - 1));
  double after = 0.0;
  for (int k = kDropped + 1; k < replayed.samples(); ++k) {
    EXPECT_EQ(replayed.status[k] & NdoStatus::kFaultMask, 0u) << "sample " << k;
    after = std::max(after, (replayed.tau_int_hat.col(k) - online.tau_int_hat.col(k + 1)).cwiseAbs().maxCoeff());
  }
  // One millisecond of integration missed: the estimate differs by what the user's constant torque
  // and the friction change in 1 ms, and the difference decays.
  std::printf("[ gap ] max |tau_int_hat - online| after the gap: %.3e N*m\n", after);
  EXPECT_GT(after, 0.0);
  EXPECT_LT(after, 5e-3);
  EXPECT_NE(replay_out.str().find("summary interaction joint1"), std::string::npos);
}

TEST_F(CommandFiles, ARecordingWithoutTruthReportsTheEstimateAndNoError) {
  std::ostringstream out;
  ASSERT_EQ(RunSimulate(Simulate(), out), 0) << out.str();
  RewriteAsRecorded(Path("log.csv"), Path("recorded.csv"), -1, false);
  ReplayArgs args = Replay();
  args.log_path = Path("recorded.csv");
  std::ostringstream replay_out;
  ASSERT_EQ(RunReplay(args, replay_out), 0) << replay_out.str();
  const std::string text = replay_out.str();
  EXPECT_EQ(text.find("error"), std::string::npos) << text;
  EXPECT_EQ(text.find("friction model"), std::string::npos) << text;
  EXPECT_NE(text.find("no true tau_int"), std::string::npos) << text;
  // The user's 0.2 N*m on joint 1 from 1 to 3 s shows as the estimate's peak.
  const std::size_t at = text.find("summary estimate joint1 rms=");
  ASSERT_NE(at, std::string::npos) << text;
  const double peak = std::stod(text.substr(text.find("peak=", at) + 5));
  EXPECT_NEAR(peak, 0.2, 0.03) << text;
}

TEST_F(CommandFiles, ValidateModelRefusesAGappedOrJitteredLogWithTheRow) {
  std::ostringstream out;
  SimulateArgs sim = Simulate();
  sim.observer.cert_path.clear();
  sim.estimates_path.clear();
  ASSERT_EQ(RunSimulate(sim, out), 0) << out.str();
  ValidateModelArgs args;
  args.log_path = Path("log.csv");
  ASSERT_EQ(RunValidateModel(args, out), 0) << out.str();  // the regular log is validated
  const auto refusal = [&](int dropped, bool jitter) {
    const RecordedLog log = ReadRecordedLog(Path("log.csv"), 2);
    RecordedLogWriter writer(2, log.extra_columns);
    RobotSample s;
    for (int k = 0; k < log.samples(); ++k) {
      if (k == dropped) continue;
      log.GetSample(k, &s);
      if (jitter) s.t += 2e-5 * ((k * 7) % 3 - 1);
      writer.Add(s);
    }
    writer.Write(Path("bad.csv"));
    args.log_path = Path("bad.csv");
    try {
      RunValidateModel(args, out);
    } catch (const InputError& e) {
      return e;
    }
    ADD_FAILURE() << "validated an irregular log";
    return InputError("", 0, "", "");
  };
  InputError e = refusal(1000, false);
  EXPECT_EQ(e.file(), Path("bad.csv"));
  EXPECT_EQ(e.line(), 1002);
  EXPECT_EQ(e.field(), "t");
  EXPECT_NE(e.reason().find("1 row missing"), std::string::npos) << e.what();
  e = refusal(-1, true);
  EXPECT_NE(e.reason().find("irregular"), std::string::npos) << e.what();
}

// Issue 15: one absurd velocity made every RMS inf. The row is refused, naming file:line: column.
TEST_F(CommandFiles, ValidateModelRefusesARowBeyondTheSanityLimits) {
  std::ostringstream out;
  SimulateArgs sim = Simulate();
  sim.observer.cert_path.clear();
  sim.estimates_path.clear();
  ASSERT_EQ(RunSimulate(sim, out), 0) << out.str();
  const RecordedLog log = ReadRecordedLog(Path("log.csv"), 2);
  RecordedLogWriter writer(2, log.extra_columns);
  RobotSample s;
  for (int k = 0; k < log.samples(); ++k) {
    log.GetSample(k, &s);
    if (k == 500) s.dq(1) = 1e200;
    writer.Add(s);
  }
  writer.Write(Path("absurd.csv"));
  ValidateModelArgs args;
  args.log_path = Path("absurd.csv");
  try {
    RunValidateModel(args, out);
    ADD_FAILURE() << "validated a log with dq2 = 1e200:\n" << out.str();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), Path("absurd.csv"));
    EXPECT_EQ(e.line(), 502);
    EXPECT_EQ(e.field(), "dq2");
    EXPECT_NE(e.reason().find("sanity limit"), std::string::npos) << e.what();
  }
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
