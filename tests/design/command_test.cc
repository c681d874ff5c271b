// wg2-design-gains as a command (docs/conventions.md section 8): exit codes, the infeasibility message and its
// "smallest omega_max that would work" (checked by running just above and below it), the
// certificate file and the summary; over caps and rates, only certificates the gate accepts; its
// outputs and wg2-tune-bandwidth's never over an input or each other, checked first, all or nothing.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "drivers/observer_loop.h"
#include "drivers/simulated_robot.h"
#include "observer/io/builtin_models.h"
#include "observer/io/certificate_json.h"
#include "observer/io/model_yaml.h"
#include "tests/testing/command_run.h"
#include "tests/testing/output_cases.h"
#include "verify/certificate_gate.h"

namespace {

using wg2::testing::CommandRun;

CommandRun RunDesign(const std::string& args) {
  static int calls = 0;
  const std::string stem = ::testing::TempDir() + "wg2_design_" + std::to_string(::getpid()) + "_" +
                           std::to_string(++calls);
  return wg2::testing::RunCommand(WG2_DESIGN_GAINS_EXE, args, stem);
}

std::string TempPathOf(const std::string& name) {
  return ::testing::TempDir() + "wg2_design_" + std::to_string(::getpid()) + "_" + name;
}

TEST(DesignGainsCommand, CertifiesWg2AndWritesTheCertificate) {
  const std::string path = ::testing::TempDir() + "wg2_gains_" + std::to_string(::getpid()) + ".json";
  const CommandRun run = RunDesign("--omega-max 20 --out " + path);
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const wg2::Certificate c = wg2::LoadCertificateFile(path);
  EXPECT_EQ(c.model_name, "wg2");
  EXPECT_GT(c.alpha, 17.0);
  EXPECT_GT(c.lmi_min_eigenvalue, 0.0);
  for (const char* expected : {"zeta (|dM/dt|_2 bound): upper", "ratio", "m range", "time constant",
                               "eig(L(q))", "ultimate bound per unit kappa", "solver: ipopt",
                               "times: bounds"}) {
    EXPECT_NE(run.out.find(expected), std::string::npos) << expected << "\n" << run.out;
  }
  EXPECT_NE(run.err.find("[zeta]"), std::string::npos) << run.err;  // progress on stderr
}

// The direct form (docs/design.md): certified, accepted by the gate, stated in the certificate, and a
// higher rate than the card form's for the same caps (whose certificate states the rate verify
// proves for its gains, itself above the card's relaxation).
TEST(DesignGainsCommand, DirectFormIsCertifiedAndBeatsTheCardsRateOnWg2) {
  const std::string card_path = TempPathOf("card.json"), direct_path = TempPathOf("direct.json");
  const CommandRun card = RunDesign("--omega-max 20 --out " + card_path);
  const CommandRun direct = RunDesign("--omega-max 20 --form direct --out " + direct_path);
  ASSERT_EQ(card.exit_code, 0) << card.out << card.err;
  ASSERT_EQ(direct.exit_code, 0) << direct.out << direct.err;
  const wg2::Certificate c = wg2::LoadCertificateFile(card_path);
  const wg2::Certificate d = wg2::LoadCertificateFile(direct_path);
  EXPECT_EQ(c.form, "card");
  EXPECT_EQ(d.form, "direct");
  EXPECT_GT(d.alpha, c.alpha * 1.01);
  EXPECT_NE(direct.out.find("form direct"), std::string::npos) << direct.out;
  EXPECT_NE(direct.out.find("the card's LMI is not claimed"), std::string::npos) << direct.out;
  const wg2::GateResult gate = wg2::GateCertificate(wg2::BuiltinWg2Model(), d);
  ASSERT_TRUE(gate.accepted()) << gate.Message();
  EXPECT_NE(gate.report->Find("direct"), nullptr);
  EXPECT_EQ(gate.report->Find("lmi"), nullptr);
  // The direct form maximizes alpha: it is not designed with the paper's objective.
  const CommandRun paper = RunDesign("--form direct --objective paper --out " + TempPathOf("never.json"));
  EXPECT_EQ(paper.exit_code, 1) << paper.err;
  EXPECT_NE(paper.err.find("--form"), std::string::npos) << paper.err;
  // A designed cap margin is the direct form's, and at most 0.5.
  const CommandRun card_margin = RunDesign("--cap-margin 0.1 --out " + TempPathOf("never.json"));
  EXPECT_EQ(card_margin.exit_code, 1) << card_margin.err;
  EXPECT_NE(card_margin.err.find("--cap-margin"), std::string::npos) << card_margin.err;
  EXPECT_NE(card_margin.err.find("--form direct"), std::string::npos) << card_margin.err;
  const CommandRun too_large = RunDesign("--form direct --cap-margin 0.6 --out " + TempPathOf("never.json"));
  EXPECT_EQ(too_large.exit_code, 1) << too_large.err;
  EXPECT_NE(too_large.err.find("--cap-margin"), std::string::npos) << too_large.err;
}

TEST(DesignGainsCommand, InfeasibleExitsTwoAndTheSuggestedOmegaWorks) {
  const CommandRun run = RunDesign("--omega-max 0.05 --out " + ::testing::TempDir() + "never.json");
  ASSERT_EQ(run.exit_code, 2) << run.out << run.err;
  EXPECT_NE(run.err.find("blocking constraint: the bandwidth cap"), std::string::npos) << run.err;
  const std::string key = "smallest omega_max that would work: above ";
  const std::size_t at = run.err.find(key);
  ASSERT_NE(at, std::string::npos) << run.err;
  std::size_t used = 0;
  const double needed = std::stod(run.err.substr(at + key.size()), &used);
  EXPECT_EQ(run.err.substr(at + key.size() + used, 6), " rad/s") << run.err;
  EXPECT_GT(needed, 0.05);
  EXPECT_EQ(RunDesign("--omega-max " + std::to_string(0.98 * needed) + " --out " +
                      ::testing::TempDir() + "below.json").exit_code, 2);
  const CommandRun above = RunDesign("--omega-max " + std::to_string(1.05 * needed) + " --out " +
                              ::testing::TempDir() + "above.json");
  EXPECT_EQ(above.exit_code, 0) << above.out << above.err;
}

TEST(DesignGainsCommand, BadInputExitsOne) {
  for (const char* args : {"--omega-max abc", "--omega-max 1,2,3", "--omega-max -5",
                           "--objective fastest", "--model /nonexistent/model.yaml", "--tol 0",
                           "--no-such-option"}) {
    const CommandRun run = RunDesign(args);
    EXPECT_EQ(run.exit_code, 1) << args << "\n" << run.err;
  }
  const CommandRun run = RunDesign("--omega-max 1,2,3");
  EXPECT_NE(run.err.find("--omega-max"), std::string::npos) << run.err;
}

bool Exists(const std::string& path) { return std::ifstream(path).good(); }

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "wg2_design_" + std::to_string(::getpid()) + "_" + name;
}

// The WG2 model with its name made of bytes that are not UTF-8 (they would abort the JSON writer).
std::string WriteModelNamedInLatin1() {
  std::string yaml(wg2::kBuiltinWg2ModelYaml);
  yaml.replace(yaml.find("name: wg2"), 9, "name: \"wg\xe9" "2\"");
  const std::string path = TempPath("latin1.yaml");
  std::ofstream(path) << yaml;
  return path;
}

// Numbers, paths and files refused before any work, with the option or file named, and nothing
// written.
TEST(DesignGainsCommand, RefusesBadNumbersEmptyPathsAndUnreadableModels) {
  const std::string out = TempPath("never.json");
  const std::string dir = TempPath("dir");
  std::filesystem::create_directories(dir);
  const std::string latin1 = WriteModelNamedInLatin1();
  const std::vector<wg2::testing::Refusal> refusals = {
      {"--time-budget nan", "--time-budget: 'nan' is not a decimal number"},
      {"--time-budget inf", "--time-budget: 'inf' is not a decimal number"},
      {"--time-budget 0", "--time-budget: must be > 0, got 0"},
      {"--time-budget -1", "--time-budget: must be > 0, got -1"},
      {"--time-budget 1e400", "--time-budget: '1e400' is beyond the range of a double"},
      {"--tol 1", "--tol: must be in (0, 1), got 1"},
      {"--tol nan", "--tol: 'nan' is not a decimal number"},
      {"--omega-max 20,,20", "--omega-max: element 2 of '20,,20': empty"},
      {"--omega-max 20,", "--omega-max: element 2 of '20,': empty"},
      {"--omega-max 0x14", "--omega-max: '0x14' is not a decimal number"},
      {"--omega-max ' 20'", "--omega-max: ' 20' is not a decimal number"},
      {"--omega-max 20,inf", "--omega-max: element 2 of '20,inf': 'inf' is not a decimal number"},
      {"--omega-max 0", "--omega-max: must be in (0, 1000000000], got 0"},
      {"--omega-max 1e200", "--omega-max: must be in (0, 1000000000], got 1e200"},  // ran without end
      {"--omega-max 1,2,3", "--omega-max: expected one value or 2 (one per joint), got 3"},
      {"--emit-header ''", "--emit-header: must not be empty"},
      {"--model ''", "--model: must not be empty"},
      {"--model /dev/zero", "/dev/zero: is not a regular file (a device or a socket), not a model"},
      {"--model " + dir, dir + ": is a directory, not a model"},
      {"--model " + latin1, latin1 + ":8: name: not valid UTF-8"},
  };
  for (const std::string& unmet :
       wg2::testing::UnmetRefusals(WG2_DESIGN_GAINS_EXE, refusals, TempPath("refusal"), 30)) {
    ADD_FAILURE() << unmet;
  }
  const wg2::testing::CommandRun run = RunDesign("--model /dev/zero --out " + out);
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_FALSE(Exists(out));
}

// The steady clock counts nanoseconds in 64 bits: a budget beyond 9.2e9 s once wrapped the gate's
// verification deadline into the past, and a valid design was refused.
TEST(DesignGainsCommand, AHugeTimeBudgetStillCertifies) {
  const std::string out = TempPath("huge_budget.json");
  const wg2::testing::CommandRun run = RunDesign("--time-budget 1e10 --out " + out);
  EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_TRUE(Exists(out));
}

// "Certified" means the observer runs it: over bandwidth caps from 1 to 1e4 rad/s (one for every
// joint and per joint) and loop rates from 100 Hz to 10 kHz, every run exits 0 with a certificate
// that the drivers' gate accepts, or exits 2 and writes nothing; when the rate is what limits, the
// caps the message names are certified. One test per rate, so that ctest runs them side by side.
class DesignGainsSweep : public ::testing::TestWithParam<double> {};

TEST_P(DesignGainsSweep, EveryCertificateWrittenIsOneTheGateAccepts) {
  const double rate = GetParam();
  int certified = 0, refused_for_rate = 0;
  wg2::RobotModel model = wg2::BuiltinWg2Model();
  model.rate_hz = rate;
  const std::string stem = ::testing::TempDir() + "wg2_sweep_" + std::to_string(::getpid()) + "_" +
                           std::to_string(static_cast<int>(rate));
  const std::string model_path = stem + ".yaml";
  std::ofstream(model_path) << wg2::RobotModelToYaml(model);
  for (const char* omega : {"1", "20", "300", "10000", "20,300", "1,10000"}) {
    const std::string out = stem + "_" + omega + ".json";
    std::remove(out.c_str());
    const CommandRun run = RunDesign("--model " + model_path + " --omega-max " + omega + " --out " + out);
    const std::string what = std::string("rate ") + std::to_string(rate) + " Hz, --omega-max " + omega;
    if (run.exit_code == 0) {
      ++certified;
      ASSERT_TRUE(Exists(out)) << what;
      EXPECT_TRUE(wg2::GateCertificate(model, wg2::LoadCertificateFile(out)).accepted()) << what;
      continue;
    }
    ASSERT_EQ(run.exit_code, 2) << what << "\n" << run.out << run.err;
    EXPECT_FALSE(Exists(out)) << what;
    const std::string key = "caps that work at this rate: --omega-max ";
    const std::size_t at = run.err.find(key);
    if (at == std::string::npos) continue;
    ++refused_for_rate;
    const std::string advised = run.err.substr(at + key.size(), run.err.find(' ', at + key.size()) - at - key.size());
    const std::string advised_out = stem + "_advised.json";
    EXPECT_EQ(RunDesign("--model " + model_path + " --omega-max " + advised + " --out " + advised_out)
                  .exit_code, 0) << what << ": advised " << advised;
  }
  // 1 rad/s is certified at every rate, and 1e4 rad/s is refused for the rate at every rate (with
  // the advice checked above).
  EXPECT_GT(certified, 0);
  EXPECT_GT(refused_for_rate, 0);
}

INSTANTIATE_TEST_SUITE_P(Rates, DesignGainsSweep, ::testing::Values(100.0, 1000.0, 10000.0),
                         [](const ::testing::TestParamInfo<double>& info) {
                           return std::to_string(static_cast<int>(info.param)) + "Hz";
                         });

// ---- What the commands write (issue 15): tests/testing/output_cases.h ----------------------------

// Every case's folder: the model (and links to it), an earlier certificate, a log at rest, a folder.
const wg2::testing::CaseFolder& OutputInputs() {
  static const wg2::testing::CaseFolder folder = [] {
    const wg2::RobotModel model = wg2::BuiltinWg2Model();
    wg2::SimulatedRobotOptions options;
    options.trajectory.kind = wg2::TrajectoryKind::kHold;
    options.duration = 1.0;
    wg2::SimulatedRobot robot(model, model.rate_hz, options);
    wg2::testing::CaseFolder f;
    f.files = {{"m.yaml", std::string(wg2::kBuiltinWg2ModelYaml)},
               {"c.json", "a certificate written earlier\n"},
               {"rest.csv", wg2::RecordedLogText(wg2::RunObserver(&robot, nullptr).log)}};
    f.hard_links = {{"m_link.yaml", "m.yaml"}};
    f.symlinks = {{"m_symlink.yaml", "m.yaml"}, {"here", "."}};
    f.directories = {"adir"};
    return f;
  }();
  return folder;
}

std::string RunOutputCase(const wg2::testing::OutputCase& c) {
  static int cases = 0;
  const std::string folder = ::testing::TempDir() + "wg2_design_outputs_" + std::to_string(::getpid()) +
                             "_" + std::to_string(++cases);
  return wg2::testing::RunRefusedOutputCase(c, OutputInputs(), folder);
}

const std::string kDesign = WG2_DESIGN_GAINS_EXE, kTune = WG2_TUNE_BANDWIDTH_EXE;

TEST(DesignCommandOutputs, AnOutputOverAnInputOrAnotherOutputIsRefusedBeforeTheDesign) {
  const std::string tune = "--log rest.csv --omega-grid 10 ";
  const std::vector<wg2::testing::OutputCase> cases = {
      {kDesign, "--model m.yaml --out m.yaml", {"--out: m.yaml is also the --model input; choose another path"}},
      {kDesign, "--model m.yaml --out ./m.yaml", {"--out: ./m.yaml is the same file as m.yaml, the --model input"}},
      {kDesign, "--model m.yaml --out here/m.yaml", {"--out: here/m.yaml is the same file as m.yaml"}},
      {kDesign, "--model m.yaml --out m_link.yaml", {"--out: m_link.yaml is the same file as m.yaml"}},
      {kDesign, "--model m_symlink.yaml --out m.yaml", {"--out: m.yaml is the same file as m_symlink.yaml"}},
      {kDesign, "--model m.yaml --out c2.json --emit-header m.yaml", {"--emit-header: m.yaml is also the --model input"}},
      {kDesign, "--out c.json --emit-header c.json", {"--emit-header: c.json is also the --out output"}},
      {kTune, tune + "--plot rest.csv", {"--plot: rest.csv is also the --log input"}},
      {kTune, tune + "--model m.yaml --plot m.yaml", {"--plot: m.yaml is also the --model input"}},
  };
  for (const wg2::testing::OutputCase& c : cases) EXPECT_EQ(RunOutputCase(c), "");
}

TEST(DesignCommandOutputs, EveryOutputIsCheckedBeforeTheDesignAndAFailedRunLeavesNone) {
  const std::vector<wg2::testing::OutputCase> cases = {
      {kDesign, "--out c2.json --emit-header /nonexistent/x.h",
       {"/nonexistent/x.h: --emit-header: the directory /nonexistent does not exist"}},
      {kDesign, "--out /nonexistent/c2.json --emit-header x.h",
       {"/nonexistent/c2.json: --out: the directory /nonexistent does not exist"}},
      {kDesign, "--out adir --emit-header x.h", {"adir: --out: is a directory"}},
      {kDesign, "--out c2.json --emit-header adir/", {"adir/: --emit-header: names a directory, not a file"}},
      {kTune, "--log rest.csv --omega-grid 10 --plot /nonexistent/t.png",
       {"/nonexistent/t.png: --plot: the directory /nonexistent does not exist"}},
  };
  for (const wg2::testing::OutputCase& c : cases) EXPECT_EQ(RunOutputCase(c), "");
}

}  // namespace
