// The drivers' commands (wg2-simulate, wg2-replay, wg2-validate-model, wg2-observer-udp) as a user
// runs them, on what they write (issue 15): an output is never written over an input or over another
// output, every output's place is checked before the run, and a run that fails on one output leaves
// none (tests/testing/output_cases.h: exit 1, the option named, the folder exactly as it was).
#include <unistd.h>

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "drivers/observer_loop.h"
#include "drivers/simulated_robot.h"
#include "observer/io/atomic_file.h"
#include "observer/io/builtin_models.h"
#include "tests/testing/output_cases.h"

namespace wg2 {
namespace {

using testing::CaseFolder;
using testing::OutputCase;

// What every case's folder holds: the model, a certificate the gate accepts for it, a short log, a
// torque profile, earlier estimates, links to the log and an empty folder.
const CaseFolder& Inputs() {
  static const CaseFolder folder = [] {
    const RobotModel model = BuiltinWg2Model();
    SimulatedRobotOptions options;
    options.duration = 2.0;
    SimulatedRobot robot(model, model.rate_hz, options);
    CaseFolder f;
    f.files = {{"m.yaml", std::string(kBuiltinWg2ModelYaml)},
               {"c.json", ReadTextFile(WG2_TEST_GAINS_JSON)},
               {"log.csv", RecordedLogText(RunObserver(&robot, nullptr).log)},
               {"p.csv", "t,tau_int1,tau_int2\n0,0,0\n1,0.1,0\n"},
               {"e.csv", "estimates of an earlier run\n"}};
    f.hard_links = {{"log_link.csv", "log.csv"}};
    f.symlinks = {{"log_symlink.csv", "log.csv"}};
    f.directories = {"adir"};
    return f;
  }();
  return folder;
}

std::string RunOutputCase(const OutputCase& c) {
  static int cases = 0;
  const std::string folder = ::testing::TempDir() + "wg2_driver_outputs_" + std::to_string(::getpid()) +
                             "_" + std::to_string(++cases);
  return testing::RunRefusedOutputCase(c, Inputs(), folder);
}

const std::string kSimulate = WG2_SIMULATE_EXE, kReplay = WG2_REPLAY_EXE,
                  kValidate = WG2_VALIDATE_MODEL_EXE, kUdp = WG2_OBSERVER_UDP_EXE;
// No gnuplot on the PATH: the plot, the last output, fails after the others are made.
const std::string kNoGnuplot = "PATH=/nonexistent ";

TEST(DriverCommandOutputs, AnOutputOverAnInputOrAnotherOutputIsRefusedBeforeAnythingIsWritten) {
  const std::string replay = "--cert c.json --log log.csv ", udp = "--cert c.json --listen 127.0.0.1:0 --duration 1 ";
  const std::vector<OutputCase> cases = {
      {kReplay, replay + "--out log.csv", {"--out: log.csv is also the --log input; choose another path"}},
      {kReplay, replay + "--out c.json", {"--out: c.json is also the --cert input"}},
      {kReplay, replay + "--model m.yaml --out m.yaml", {"--out: m.yaml is also the --model input"}},
      {kReplay, replay + "--out e.csv --plot e.csv", {"--plot: e.csv is also the --out output"}},
      {kReplay, replay + "--out e.csv --plot log.csv", {"--plot: log.csv is also the --log input"}},
      {kReplay, replay + "--out ./log.csv", {"--out: ./log.csv is the same file as log.csv, the --log input"}},
      {kReplay, replay + "--out adir/../log.csv", {"--out: adir/../log.csv is the same file as log.csv"}},
      {kReplay, replay + "--out log_link.csv", {"--out: log_link.csv is the same file as log.csv"}},
      {kReplay, "--cert c.json --log log_symlink.csv --out log.csv",
       {"--out: log.csv is the same file as log_symlink.csv, the --log input"}},
      {kSimulate, "--cert c.json --out e.csv --estimates e.csv", {"--estimates: e.csv is also the --out output"}},
      {kSimulate, "--cert c.json --out l.csv --estimates e.csv --plot e.csv",
       {"--plot: e.csv is also the --estimates output"}},
      {kSimulate, "--cert c.json --out c.json", {"--out: c.json is also the --cert input"}},
      {kSimulate, "--profile p.csv --out p.csv", {"--out: p.csv is also the --profile input"}},
      {kSimulate, "--plant-model m.yaml --out m.yaml", {"--out: m.yaml is also the --plant-model input"}},
      {kSimulate, "--model m.yaml --cert c.json --out l.csv --plot m.yaml", {"--plot: m.yaml is also the --model input"}},
      {kValidate, "--log log.csv --out log.csv", {"--out: log.csv is also the --log input"}},
      {kValidate, "--log log.csv --plot log.csv", {"--plot: log.csv is also the --log input"}},
      {kValidate, "--log log.csv --out e.csv --plot e.csv", {"--plot: e.csv is also the --out output"}},
      {kValidate, "--model m.yaml --log log.csv --out m.yaml", {"--out: m.yaml is also the --model input"}},
      {kUdp, udp + "--stats c.json", {"--stats: c.json is also the --cert input"}},
      {kUdp, udp + "--model m.yaml --stats m.yaml", {"--stats: m.yaml is also the --model input"}},
  };
  for (const OutputCase& c : cases) EXPECT_EQ(RunOutputCase(c), "");
}

TEST(DriverCommandOutputs, EveryOutputIsCheckedFirstAndAFailedRunLeavesNone) {
  const std::string replay = "--cert c.json --log log.csv ", simulate = "--cert c.json --duration 0.2 ";
  const std::vector<OutputCase> cases = {
      {kReplay, replay + "--out e2.csv --plot /nonexistent/p.png",
       {"/nonexistent/p.png: --plot: the directory /nonexistent does not exist"}},
      {kReplay, replay + "--out /nonexistent/e2.csv --plot p.png",
       {"/nonexistent/e2.csv: --out: the directory /nonexistent does not exist"}},
      {kReplay, replay + "--out adir --plot p.png", {"adir: --out: is a directory"}},
      {kReplay, replay + "--out e2.csv --plot adir/", {"adir/: --plot: names a directory, not a file"}},
      {kReplay, replay + "--out p.csv/e2.csv", {"p.csv/e2.csv: --out: p.csv is not a directory"}},
      {kNoGnuplot + kReplay, replay + "--out e2.csv --plot p.png", {"p.png: --plot: cannot run gnuplot"}},
      {kSimulate, simulate + "--out l.csv --estimates /nonexistent/e2.csv",
       {"/nonexistent/e2.csv: --estimates: the directory /nonexistent does not exist"}},
      {kSimulate, simulate + "--out l.csv --estimates e2.csv --plot /nonexistent/p.png",
       {"/nonexistent/p.png: --plot: the directory /nonexistent does not exist"}},
      {kNoGnuplot + kSimulate, simulate + "--out l.csv --estimates e2.csv --plot p.png",
       {"p.png: --plot: cannot run gnuplot"}},
      {kValidate, "--log log.csv --out v.csv --plot /nonexistent/p.png",
       {"/nonexistent/p.png: --plot: the directory /nonexistent does not exist"}},
      {kNoGnuplot + kValidate, "--log log.csv --out v.csv --plot p.png", {"p.png: --plot: cannot run gnuplot"}},
      {kUdp, "--cert c.json --listen 127.0.0.1:0 --duration 1 --stats /nonexistent/s.log",
       {"/nonexistent/s.log: --stats: the directory /nonexistent does not exist"}},
  };
  for (const OutputCase& c : cases) EXPECT_EQ(RunOutputCase(c), "");
}

}  // namespace
}  // namespace wg2
