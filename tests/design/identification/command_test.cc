// wg2-identify-friction and wg2-identify-inertia as commands: exit codes, the model-file update
// (only the identified lines change, the result reloads), the plot, clear refusals of bad logs, and
// outputs never over an input or each other, checked first and written all or nothing.
#include <unistd.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "design/identification/identify_commands.h"
#include "drivers/observer_loop.h"
#include "observer/io/atomic_file.h"
#include "observer/io/builtin_models.h"
#include "observer/io/command_main.h"
#include "observer/io/model_yaml.h"
#include "tests/design/identification/sim_logs.h"
#include "tests/testing/command_run.h"
#include "tests/testing/output_cases.h"

namespace wg2 {
namespace {

using testing::CommandRun;

std::string Dir() {
  static const std::string dir = [] {
    const std::string d = ::testing::TempDir() + "wg2_identify_" + std::to_string(::getpid());
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

// `model` with the friction of `friction` (everything else of `model`).
RobotModel ModelWithFrictionOf(RobotModel model, const RobotModel& friction) {
  for (int i = 0; i < model.dof(); ++i) model.joints[i].friction = friction.joints[i].friction;
  return model;
}

CommandRun RunCommand(const std::string& exe, const std::string& args) {
  static int calls = 0;
  return testing::RunCommand(exe, args, Dir() + "/run" + std::to_string(++calls));
}

// Constant-velocity logs of joint 2 (the paper's eq 11 truth) as files: the --log arguments.
const std::string& FrictionLogs() {
  static const std::string args = [] {
    std::string a;
    int k = 0;
    for (const RecordedLog& log : testing::ConstantVelocityLogs(
             BuiltinWg2Model(), 1, {0.05, 0.1, 0.2, 0.4, 0.8, 1.2, 1.6}, TrueFriction::kOriginal,
             0.005, 40)) {
      const std::string path = Dir() + "/cv" + std::to_string(k++) + ".csv";
      WriteRecordedLog(path, log);
      a += " --log " + path;
    }
    return a;
  }();
  return args;
}

TEST(IdentifyFrictionCommand, UpdatesOnlyTheFittedLinesAndDrawsFigureFour) {
  const std::string model = Dir() + "/friction_model.yaml";
  WriteFileAtomically(model, kBuiltinWg2ModelYaml);
  const std::string png = Dir() + "/fig4.png";
  const CommandRun run = RunCommand(WG2_IDENTIFY_FRICTION_EXE, FrictionLogs() + " --joint 2 --form smooth "
                                                        "--update-model " + model + " --plot " + png);
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("summary friction_fit joint2 form=smooth"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("coulomb = "), std::string::npos);
  const RobotModel updated = LoadRobotModelFile(model);
  ASSERT_TRUE(updated.joints[1].friction.has_smooth);
  EXPECT_FALSE(updated.joints[0].friction.has_smooth);
  EXPECT_EQ(updated.friction_form, FrictionForm::kSimplified);  // --select-form not given
  // Everything else as it was: the original text plus one inserted line.
  const std::string text = ReadTextFile(model), before(kBuiltinWg2ModelYaml);
  const size_t at = text.find("      smooth: {");
  ASSERT_NE(at, std::string::npos);
  const size_t eol = text.find('\n', at);
  EXPECT_EQ(text.substr(0, at - 1) + text.substr(eol), before.substr(0, before.size()));
  EXPECT_GT(std::filesystem::file_size(png), 10000u);
}

TEST(IdentifyFrictionCommand, PiecewiseFitReplacesTheCoefficientsInPlace) {
  const std::string model = Dir() + "/original_model.yaml";
  WriteFileAtomically(model, kBuiltinWg2ModelYaml);
  const CommandRun run = RunCommand(WG2_IDENTIFY_FRICTION_EXE, FrictionLogs() + " --joint 2 --form original "
                                                        "--select-form --update-model " + model);
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const RobotModel updated = LoadRobotModelFile(model);
  EXPECT_EQ(updated.friction_form, FrictionForm::kOriginal);
  const PiecewiseLinearFriction& f = updated.joints[1].friction.original;
  EXPECT_NEAR(f.intercepts[0], -0.0776, 0.05 * 0.0776);
  EXPECT_NEAR(f.intercepts[1], 0.0527, 0.05 * 0.0527);
  EXPECT_NEAR(f.slopes[1], -0.0077, 0.05 * 0.0077);
  EXPECT_NE(ReadTextFile(model).find("original:                             # paper eq 11"),
            std::string::npos);
}

TEST(IdentifyFrictionCommand, BadLogsAreRefusedWithFileLineAndReason) {
  const RecordedLog good = testing::ConstantVelocityLog(BuiltinWg2Model(), 1, 0.4,
                                                        TrueFriction::kOriginal, 0.005, 3);
  RecordedLog nan = good;
  nan.q(1, 700) = std::nan("");
  WriteRecordedLog(Dir() + "/nan.csv", nan);
  CommandRun run = RunCommand(WG2_IDENTIFY_FRICTION_EXE, "--log " + Dir() + "/nan.csv --joint 2");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("nan.csv:702: q2: non-finite value"), std::string::npos) << run.err;
  // A joint that does not move in its log.
  WriteRecordedLog(Dir() + "/good.csv", good);
  run = RunCommand(WG2_IDENTIFY_FRICTION_EXE, "--log " + Dir() + "/good.csv --joint 1");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("dq1: joint 1 does not move"), std::string::npos) << run.err;
  // Too short.
  std::string text = ReadTextFile(Dir() + "/good.csv");
  size_t cut = 0;
  for (int line = 0; line < 100; ++line) cut = text.find('\n', cut) + 1;
  WriteFileAtomically(Dir() + "/short.csv", text.substr(0, cut));
  run = RunCommand(WG2_IDENTIFY_FRICTION_EXE, "--log " + Dir() + "/short.csv --joint 2");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("log too short for friction identification"), std::string::npos) << run.err;
}

// Numbers and files in options (issue 15): refused before any fit, exit 1, naming the option (and
// the bad element of a list) or the file and the reason.
TEST(IdentificationCommands, RefuseBadNumbersEmptyPathsAndFilesThatAreNoLogOrModel) {
  const std::string dir = Dir() + "/adir";
  std::filesystem::create_directories(dir);
  const std::string log = " --log " + Dir() + "/cv0.csv";
  FrictionLogs();  // writes cv0.csv
  const std::vector<testing::Refusal> friction = {
      {log + " --joint 0x1", "--joint: '0x1' is not a whole decimal number"},
      {log + " --joint 1.5", "--joint: '1.5' is not a whole decimal number"},
      {log + " --joint 2 --breakpoints -0.1,,0.1", "--breakpoints: element 2 of '-0.1,,0.1': empty, not a number"},
      {log + " --joint 2 --breakpoints 0,inf", "--breakpoints: element 2 of '0,inf': 'inf' is not a decimal number"},
      {log + " --joint 2 --filter-hz nan", "--filter-hz: 'nan' is not a decimal number"},
      {log + " --joint 2 --loss-scale 1e999", "--loss-scale: '1e999' is beyond the range of a double"},
      {log + " --joint 2 --points ''", "--points: must not be empty"},
      {log + " --joint 2 --update-model ''", "--update-model: must not be empty"},
      // Refused as an output before it is read as the model to start from.
      {log + " --joint 2 --update-model /dev/zero", "/dev/zero: --update-model: is not a regular file"},
      {"--log /dev/zero --joint 2", "/dev/zero: is not a regular file (a device or a socket), not a log"},
      {"--log " + dir + " --joint 2", dir + ": is a directory, not a log"},
  };
  for (const std::string& unmet : testing::UnmetRefusals(WG2_IDENTIFY_FRICTION_EXE, friction, Dir() + "/refusal")) {
    ADD_FAILURE() << unmet;
  }
  const std::vector<testing::Refusal> inertia = {
      {log + " --decimate 0x2", "--decimate: '0x2' is not a whole decimal number"},
      {log + " --rest-speed inf", "--rest-speed: 'inf' is not a decimal number"},
      {log + " --prior-weight ''", "--prior-weight: empty, not a number"},
      {log + " --model /dev/zero", "/dev/zero: is not a regular file (a device or a socket), not a model"},
      {"--log " + dir, dir + ": is a directory, not a log"},
  };
  for (const std::string& unmet : testing::UnmetRefusals(WG2_IDENTIFY_INERTIA_EXE, inertia, Dir() + "/refusal")) {
    ADD_FAILURE() << unmet;
  }
}

// An exciting run of the perturbed WG2 as a file: the --log argument.
const std::string& ExcitingLogFile() {
  static const std::string path = [] {
    const std::string p = Dir() + "/exciting.csv";
    WriteRecordedLog(p, testing::ExcitingLog(testing::PerturbedWg2(), 30.0,
                                             TrueFriction::kSimplifiedPlusViscous, 0.005, 8));
    return p;
  }();
  return path;
}

TEST(IdentifyInertiaCommand, UpdatesTheLinksAndRefusesALogWhereAJointStandsStill) {
  const std::string log = ExcitingLogFile();
  const std::string model = Dir() + "/inertia_model.yaml";
  WriteFileAtomically(model, kBuiltinWg2ModelYaml);
  const std::string png = Dir() + "/inertia.png";
  CommandRun run = RunCommand(WG2_IDENTIFY_INERTIA_EXE, "--log " + log + " --update-model " + model +
                                                     " --plot " + png);
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("summary inertia joint1 rms_cad="), std::string::npos) << run.out;
  const RobotModel updated = LoadRobotModelFile(model);
  const RobotModel truth = testing::PerturbedWg2();
  // Link 2's mass moment along x (m2 + 20 m c_x2 with a2 = 0.05 m: what gravity sees of link 2).
  auto moment = [](const RobotModel& m) {
    const LinkInertia& l = m.joints[1].link;
    return l.mass + 20.0 * l.mass * l.com[0];
  };
  EXPECT_NEAR(moment(updated), moment(truth), 0.02 * std::abs(moment(truth)));
  EXPECT_NE(ReadTextFile(model).find("# Paper Table 2, second link."), std::string::npos);
  EXPECT_GT(std::filesystem::file_size(png), 10000u);

  const std::string hold = Dir() + "/hold.csv";
  WriteRecordedLog(hold, testing::ConstantVelocityLog(BuiltinWg2Model(), 0, 0.5,
                                                      TrueFriction::kSimplified, 0.0, 4, 2.0, 3));
  run = RunCommand(WG2_IDENTIFY_INERTIA_EXE, "--log " + hold);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("hold.csv: q2: joint 2 does not move enough for inertia identification"),
            std::string::npos)
      << run.err;
}

TEST(IdentifyInertiaCommand, PlotsAWindowOfTheLogThatHoldsSamples) {
  const std::string log = ExcitingLogFile();
  const std::string png = Dir() + "/inertia_window.png";
  std::filesystem::remove(png);
  // Not an interval: refused before any work, nothing drawn.
  CommandRun run = RunCommand(WG2_IDENTIFY_INERTIA_EXE, "--log " + log + " --plot " + png + " --plot-window 6,2");
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
  EXPECT_NE(run.err.find("--plot-window: must be START,END in seconds with START < END"), std::string::npos)
      << run.err;
  EXPECT_FALSE(std::filesystem::exists(png));
  // After the log's end: the message gives the log's time span.
  run = RunCommand(WG2_IDENTIFY_INERTIA_EXE, "--log " + log + " --plot " + png + " --plot-window 1000,1010");
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
  EXPECT_NE(run.err.find("--plot-window: [1000, 1010] s holds no sample of the log, which runs over ["),
            std::string::npos)
      << run.err;
  EXPECT_FALSE(std::filesystem::exists(png));
  run = RunCommand(WG2_IDENTIFY_INERTIA_EXE, "--log " + log + " --plot " + png + " --plot-window 2,6");
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_GT(std::filesystem::file_size(png), 10000u);
}

// Issue 15: one absurd torque in an exciting log was fitted (exit 0, with pages of Ceres on stderr);
// a fit that does not converge exited 2 with its reason on stdout. Now: the log is unusable (exit 1,
// file:line: column), and a fit without a valid model is the documented exit 2 with the reason on
// stderr (README "Commands").
TEST(IdentifyInertiaCommand, AnUnusableLogIsExitOneAndNoModelIsExitTwoOnStderr) {
  RecordedLog log = ReadRecordedLog(ExcitingLogFile(), 2);
  log.tau(0, 5000) = 1e300;
  const std::string absurd = Dir() + "/absurd_tau.csv";
  WriteRecordedLog(absurd, log);
  CommandRun run = RunCommand(WG2_IDENTIFY_INERTIA_EXE, "--log " + absurd);
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
  EXPECT_NE(run.err.find("absurd_tau.csv:5002: tau1: 1e+300 exceeds"), std::string::npos) << run.err;
  EXPECT_EQ(run.out, "");

  IdentifyInertiaArgs args;
  args.log_path = ExcitingLogFile();
  args.options.max_iterations = 1;  // Ceres stops before it converges
  std::ostringstream out, err;
  EXPECT_EQ(RunIdentifyInertia(args, out, err), kExitNotIdentified);
  EXPECT_EQ(err.str().rfind("wg2-identify-inertia: " + ExcitingLogFile() + ": identification did not converge", 0), 0u)
      << err.str();
  EXPECT_EQ(out.str().find("did not converge"), std::string::npos) << out.str();
}

TEST(IdentifyInertiaCommand, KeepsTheFilesFrictionFitUnlessAskedToRefitIt) {
  // Joint 2's simplified friction fitted by wg2-identify-friction, then the links by
  // wg2-identify-inertia --update-model: the friction fit stays (the summary says so); with
  // --refit-friction the friction identified with the links replaces it.
  const std::string model = Dir() + "/keep_friction.yaml";
  WriteFileAtomically(model, kBuiltinWg2ModelYaml);
  CommandRun run = RunCommand(WG2_IDENTIFY_FRICTION_EXE,
                              FrictionLogs() + " --joint 2 --form simplified --update-model " + model);
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const RobotModel fitted = LoadRobotModelFile(model);
  const PiecewiseLinearFriction& cad = BuiltinWg2Model().joints[1].friction.simplified;
  ASSERT_NE(fitted.joints[1].friction.simplified.intercepts, cad.intercepts);

  run = RunCommand(WG2_IDENTIFY_INERTIA_EXE, "--log " + ExcitingLogFile() + " --update-model " + model);
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("summary inertia update friction=kept"), std::string::npos) << run.out;
  const RobotModel kept = LoadRobotModelFile(model);
  EXPECT_EQ(RobotModelToYaml(ModelWithFrictionOf(kept, fitted)), RobotModelToYaml(kept));
  for (int i = 0; i < 2; ++i) {
    EXPECT_NE(kept.joints[i].link.mass, fitted.joints[i].link.mass);  // the links are written
  }

  run = RunCommand(WG2_IDENTIFY_INERTIA_EXE,
                   "--log " + ExcitingLogFile() + " --update-model " + model + " --refit-friction");
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("summary inertia update friction=refit"), std::string::npos) << run.out;
  const RobotModel refit = LoadRobotModelFile(model);
  EXPECT_NE(refit.joints[1].friction.simplified.intercepts, fitted.joints[1].friction.simplified.intercepts);
  EXPECT_EQ(refit.joints[1].friction.original.intercepts, fitted.joints[1].friction.original.intercepts);

  run = RunCommand(WG2_IDENTIFY_INERTIA_EXE, "--log " + ExcitingLogFile() + " --refit-friction");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("--refit-friction: needs --update-model"), std::string::npos) << run.err;
}

// The fenced block under "## Friction" of design/identification/README.md.
std::string FrictionRecipe() {
  const std::string readme = ReadTextFile(std::string(WG2_SOURCE_DIR) + "/design/identification/README.md");
  const size_t section = readme.find("\n## Friction");
  const size_t begin = readme.find("```\n", section) + 4;
  const size_t end = readme.find("```\n", begin);
  return readme.substr(begin, end - begin);
}

TEST(IdentifyFrictionCommand, TheReadmesRecipeGivesPlateausOfBothSignsAndAFit) {
  // Pasted into a shell as written (from a folder holding examples/wg2/wg2.yaml), the recipe runs
  // every velocity there and back, so that eq 10's negative pieces have their points, and writes
  // the fit into the model file.
  const std::string dir = Dir() + "/recipe";
  std::filesystem::create_directories(dir + "/examples/wg2");
  WriteFileAtomically(dir + "/examples/wg2/wg2.yaml", kBuiltinWg2ModelYaml);
  WriteFileAtomically(dir + "/recipe.sh", FrictionRecipe());
  const CommandRun run = RunCommand("cd " + dir + " && PATH=" WG2_COMMANDS_DIR ":$PATH sh", "recipe.sh");
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("summary friction_fit joint1 form=original"), std::string::npos) << run.out;
  for (const char* v : {"0.05", "0.1", "0.2", "0.4"}) {
    EXPECT_NE(run.out.find(std::string("  -") + v), std::string::npos) << "no negative point at " << v << "\n"
                                                                     << run.out;
  }
  const RobotModel fitted = LoadRobotModelFile(dir + "/my_wg2.yaml");
  const PiecewiseLinearFriction& f = fitted.joints[0].friction.original;
  const PiecewiseLinearFriction& truth = BuiltinWg2Model().joints[0].friction.original;
  for (size_t k = 0; k < truth.intercepts.size(); ++k) {
    EXPECT_NEAR(f.intercepts[k], truth.intercepts[k], 0.02 * std::abs(truth.intercepts[k])) << k;
  }
}


// ---- What the commands write (issue 15): tests/testing/output_cases.h ----------------------------

// Every case's folder: the model (and a hard link to it), one more constant-velocity log of joint 2
// (with FrictionLogs(), enough for a fit), the exciting run, earlier points, a folder. With logs
// that identify, the commands as they were wrote over their inputs; refused, they read no log.
const testing::CaseFolder& OutputInputs() {
  static const testing::CaseFolder folder = [] {
    testing::CaseFolder f;
    const RecordedLog log = testing::ConstantVelocityLog(BuiltinWg2Model(), 1, 0.4, TrueFriction::kOriginal,
                                                         0.005, 3);
    f.files = {{"m.yaml", std::string(kBuiltinWg2ModelYaml)},
               {"log.csv", RecordedLogText(log)},
               {"exciting.csv", ReadTextFile(ExcitingLogFile())},
               {"pts.csv", "points of an earlier run\n"}};
    f.hard_links = {{"m_link.yaml", "m.yaml"}};
    f.directories = {"adir"};
    return f;
  }();
  return folder;
}

std::string RunOutputCase(const testing::OutputCase& c) {
  static int cases = 0;
  return testing::RunRefusedOutputCase(c, OutputInputs(), Dir() + "/outputs" + std::to_string(++cases));
}

TEST(IdentificationCommandOutputs, AnOutputOverAnInputOrAnotherOutputIsRefusedBeforeTheLogsAreRead) {
  const std::string friction = WG2_IDENTIFY_FRICTION_EXE, inertia = WG2_IDENTIFY_INERTIA_EXE;
  const std::string joint2 = FrictionLogs() + " --log log.csv --joint 2 --form smooth ";
  const std::vector<testing::OutputCase> cases = {
      // --update-model rewrites its model in place: no other output may be that file.
      {friction, joint2 + "--update-model m.yaml --points m.yaml",
       {"--points: m.yaml is also the --update-model file, which it rewrites in place; choose another path"}},
      {friction, joint2 + "--update-model m.yaml --plot m.yaml", {"--plot: m.yaml is also the --update-model file"}},
      {friction, joint2 + "--update-model m_link.yaml --points m.yaml",
       {"--points: m.yaml is the same file as m_link.yaml, the --update-model file"}},
      {friction, joint2 + "--model m.yaml --points m.yaml", {"--points: m.yaml is also the --model input"}},
      {friction, joint2 + "--points log.csv", {"--points: log.csv is also the --log input"}},
      {friction, joint2 + "--plot log.csv", {"--plot: log.csv is also the --log input"}},
      {friction, joint2 + "--points pts.csv --plot pts.csv", {"--plot: pts.csv is also the --points output"}},
      {friction, joint2 + "--model m.yaml --update-model log.csv", {"--update-model: log.csv is also the --log input"}},
      {inertia, "--log exciting.csv --update-model m.yaml --plot m.yaml",
       {"--plot: m.yaml is also the --update-model file"}},
      {inertia, "--log exciting.csv --model m.yaml --plot m.yaml", {"--plot: m.yaml is also the --model input"}},
      {inertia, "--log exciting.csv --plot exciting.csv", {"--plot: exciting.csv is also the --log input"}},
      {inertia, "--log exciting.csv --update-model exciting.csv",
       {"--update-model: exciting.csv is also the --log input"}},
  };
  for (const testing::OutputCase& c : cases) EXPECT_EQ(RunOutputCase(c), "");
}

TEST(IdentificationCommandOutputs, EveryOutputIsCheckedFirstAndAFailedRunLeavesNone) {
  const std::string friction = WG2_IDENTIFY_FRICTION_EXE, inertia = WG2_IDENTIFY_INERTIA_EXE;
  const std::string joint2 = FrictionLogs() + " --joint 2 --form smooth ";
  const std::vector<testing::OutputCase> cases = {
      {friction, joint2 + "--points pts2.csv --plot /nonexistent/f.png",
       {"/nonexistent/f.png: --plot: the directory /nonexistent does not exist"}},
      {friction, joint2 + "--update-model m.yaml --plot /nonexistent/f.png",
       {"/nonexistent/f.png: --plot: the directory /nonexistent does not exist"}},
      {friction, joint2 + "--points adir", {"adir: --points: is a directory"}},
      // No gnuplot: the plot fails after the fit, with the points ready and the model about to be
      // updated; neither is written.
      {"PATH=/nonexistent " + friction, joint2 + "--points pts2.csv --update-model m.yaml --plot f.png",
       {"f.png: --plot: cannot run gnuplot"}},
      {inertia, "--log exciting.csv --update-model m.yaml --plot /nonexistent/i.png",
       {"/nonexistent/i.png: --plot: the directory /nonexistent does not exist"}},
  };
  for (const testing::OutputCase& c : cases) EXPECT_EQ(RunOutputCase(c), "");
}

TEST(IdentificationCommandOutputs, TheModelUpdatedMayBeTheModelItStartsFrom) {
  const std::string model = Dir() + "/start_and_update.yaml";
  WriteFileAtomically(model, kBuiltinWg2ModelYaml);
  const CommandRun run = RunCommand(WG2_IDENTIFY_FRICTION_EXE, FrictionLogs() + " --joint 2 --form simplified "
                                                                "--model " + model + " --update-model " +
                                                                Dir() + "/./start_and_update.yaml");
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_NE(LoadRobotModelFile(model).joints[1].friction.simplified.intercepts,
            BuiltinWg2Model().joints[1].friction.simplified.intercepts);
}

}  // namespace
}  // namespace wg2
