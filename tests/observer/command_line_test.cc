// The options layer every command declares its options on (observer/io/command_line.h) and the
// main() frame (observer/io/command_main.h): what a numeric or text option refuses, with the
// option and the bad element named, and which exit code each kind of failure gives.
#include "observer/io/command_line.h"

#include <gtest/gtest.h>

#include <functional>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include "observer/io/command_main.h"
#include "observer/io/input_error.h"

namespace wg2 {
namespace {

// What parsing one command line gave: the outcome and CLI11's message on stderr.
struct Parsed {
  CommandLineOutcome outcome;
  std::string err;
};

Parsed ParseArgs(CommandLine& command_line, std::vector<std::string> args) {
  args.insert(args.begin(), "cmd");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  ::testing::internal::CaptureStderr();
  const CommandLineOutcome outcome = command_line.Parse(static_cast<int>(argv.size()), argv.data());
  return {outcome, ::testing::internal::GetCapturedStderr()};
}

// One option of each kind, with the ranges commands give them.
struct Options {
  CommandLine command_line{"test"};
  double budget = 60.0;
  int priority = 0;
  unsigned long seed = 1;
  std::vector<double> q;
  std::string path;
  std::vector<std::string> logs;
  Options() {
    command_line.AddOption("--budget", budget, "[s]").Positive();
    command_line.AddOption("--priority", priority, "1-99").Range(1, 99);
    command_line.AddOption("--seed", seed, "seed");
    command_line.AddOption("--q", q, "per joint").Delimiter(',');
    command_line.AddOption("--path", path, "file");
    command_line.AddOption("--log", logs, "files");
  }
};

struct OptionRefusal {
  std::vector<std::string> args;
  std::string message;  // a part of CLI11's message on stderr
};

TEST(CommandLine, RefusesEveryMalformedOrOutOfRangeValueNamingTheOptionAndTheElement) {
  const std::vector<OptionRefusal> refusals = {
      {{"--q", "0,,0"}, "--q: element 2 of '0,,0': empty, not a number"},
      {{"--q", "0,0,"}, "--q: element 3 of '0,0,': empty, not a number"},
      {{"--q", ",0"}, "--q: element 1 of ',0': empty"},
      {{"--q", "0x10,0"}, "--q: element 1 of '0x10,0': '0x10' is not a decimal number"},
      {{"--q", "1e,0"}, "--q: element 1 of '1e,0': '1e' is not a decimal number"},
      {{"--q", " 1,0"}, "--q: element 1 of ' 1,0': ' 1' is not a decimal number"},
      {{"--q", "0, 1"}, "--q: element 2 of '0, 1': ' 1' is not a decimal number"},
      {{"--q", "inf,0"}, "--q: element 1 of 'inf,0': 'inf' is not a decimal number"},
      {{"--q", "0,nan"}, "--q: element 2 of '0,nan': 'nan' is not a decimal number"},
      {{"--q", "1e400,0"}, "--q: element 1 of '1e400,0': '1e400' is beyond the range of a double"},
      {{"--q", ""}, "--q: empty, not a number"},
      // CLI11's bracket form would drop the empty element (two values); it reaches the list's parser.
      {{"--q", "[0,,0]"}, "--q: element 1 of '[0,,0]': '[0' is not a decimal number"},
      {{"--budget", "nan"}, "--budget: 'nan' is not a decimal number"},
      {{"--budget", "-inf"}, "--budget: '-inf' is not a decimal number"},
      {{"--budget", "0"}, "--budget: must be > 0, got 0"},
      {{"--budget", "-1"}, "--budget: must be > 0, got -1"},
      {{"--budget", "1e999"}, "--budget: '1e999' is beyond the range of a double"},
      {{"--budget", "0x10"}, "--budget: '0x10' is not a decimal number"},
      {{"--budget", ""}, "--budget: empty, not a number"},
      {{"--budget", "5s"}, "--budget: '5s' is not a decimal number"},
      {{"--priority", "0"}, "--priority: must be in [1, 99], got 0"},
      {{"--priority", "100"}, "--priority: must be in [1, 99], got 100"},
      {{"--priority", "1.5"}, "--priority: '1.5' is not a whole decimal number"},
      {{"--priority", "0x10"}, "--priority: '0x10' is not a whole decimal number"},
      {{"--priority", "99999999999"}, "--priority: '99999999999' is beyond the range of an integer"},
      {{"--seed", "-1"}, "--seed: '-1' is not a whole decimal number of at least 0"},
      {{"--seed", "99999999999999999999999"}, "is beyond the range of an unsigned integer"},
      {{"--path", ""}, "--path: must not be empty"},
      {{"--log", "a.csv", "--log", ""}, "--log: must not be empty"},
  };
  for (const OptionRefusal& r : refusals) {
    Options o;
    const Parsed parsed = ParseArgs(o.command_line, r.args);
    EXPECT_EQ(parsed.outcome, CommandLineOutcome::kUsageError) << r.args[1];
    EXPECT_NE(parsed.err.find(r.message), std::string::npos) << r.args[1] << ": " << parsed.err;
  }
}

TEST(CommandLine, AcceptsPlainDecimalNumbersAndListsInBothForms) {
  Options o;
  const Parsed parsed = ParseArgs(o.command_line, {"--q", "-1.5e-3,.5,2.,+3", "--q", "4", "--budget",
                                                   "1e12", "--priority", "99", "--seed", "7", "--path", "x"});
  ASSERT_EQ(parsed.outcome, CommandLineOutcome::kRun) << parsed.err;
  EXPECT_EQ(o.q, (std::vector<double>{-1.5e-3, 0.5, 2.0, 3.0, 4.0}));
  EXPECT_EQ(o.budget, 1e12);
  EXPECT_EQ(o.priority, 99);
  EXPECT_EQ(o.seed, 7u);
  EXPECT_EQ(o.path, "x");
}

// A usage error names the command (argv[0]'s file name) before the option, as the commands' other
// errors do, and still points to --help.
TEST(CommandLine, AUsageErrorNamesTheCommand) {
  Options o;
  const Parsed parsed = ParseArgs(o.command_line, {"--budget", "0"});
  ASSERT_EQ(parsed.outcome, CommandLineOutcome::kUsageError);
  EXPECT_EQ(parsed.err.rfind("cmd: --budget: ", 0), 0u) << parsed.err;
  EXPECT_NE(parsed.err.find("Run with --help"), std::string::npos) << parsed.err;
  CommandLine other{"test"};
  std::string arg0 = "/usr/local/bin/wg2-tool", arg1 = "--nonsense";
  std::vector<char*> argv{arg0.data(), arg1.data()};
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(other.Parse(2, argv.data()), CommandLineOutcome::kUsageError);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(err.rfind("wg2-tool: ", 0), 0u) << err;
}

TEST(CommandLine, KeepsTheDefaultsOfOptionsNotGiven) {
  // Ranges apply to what is given: a default outside them (0: off) stays possible.
  Options o;
  ASSERT_EQ(ParseArgs(o.command_line, {}).outcome, CommandLineOutcome::kRun);
  EXPECT_EQ(o.budget, 60.0);
  EXPECT_EQ(o.priority, 0);
  EXPECT_TRUE(o.q.empty());
}

TEST(CommandLine, OpenAndHalfOpenRangesSayWhichEndIsIncluded) {
  CommandLine command_line{"test"};
  double tol = 1e-4, fraction = 0.1;
  command_line.AddOption("--tol", tol, "").Positive().Below(1.0);
  EXPECT_NE(ParseArgs(command_line, {"--tol", "1"}).err.find("--tol: must be in (0, 1), got 1"), std::string::npos);
  CommandLine again{"test"};
  again.AddOption("--fraction", fraction, "").NonNegative().AtMost(0.5);
  EXPECT_NE(ParseArgs(again, {"--fraction", "-0.1"}).err.find("--fraction: must be in [0, 0.5], got -0.1"),
            std::string::npos);
}

TEST(CommandLine, ARangeOnATextOptionIsAProgrammingError) {
  CommandLine command_line{"test"};
  std::string path;
  EXPECT_THROW(command_line.AddOption("--path", path, "").Positive(), std::logic_error);
}

int RunWithCommandLine(const std::function<int()>& body, std::string* err, std::vector<std::string> args = {}) {
  CommandLine command_line{"test"};
  double budget = 1.0;
  command_line.AddOption("--budget", budget, "").Positive();
  args.insert(args.begin(), "cmd");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  ::testing::internal::CaptureStderr();
  const int code = RunCommand("wg2-test", command_line, static_cast<int>(argv.size()), argv.data(), body);
  *err = ::testing::internal::GetCapturedStderr();
  return code;
}

TEST(RunCommand, EveryFailureBecomesItsExitCodeAndAMessage) {
  std::string err;
  EXPECT_EQ(RunWithCommandLine([] { return 0; }, &err, {"--budget", "nan"}), kExitBadInput);
  EXPECT_NE(err.find("--budget"), std::string::npos) << err;
  EXPECT_EQ(RunWithCommandLine([]() -> int { throw InputError("m.yaml", 3, "name", "not valid UTF-8"); }, &err), kExitBadInput);
  EXPECT_EQ(err, "wg2-test: m.yaml:3: name: not valid UTF-8\n");
  EXPECT_EQ(RunWithCommandLine([]() -> int { throw std::bad_alloc(); }, &err), kExitInternalError);
  EXPECT_EQ(err, "wg2-test: internal error: out of memory\n");
  EXPECT_EQ(RunWithCommandLine([]() -> int { throw std::runtime_error("boom"); }, &err), kExitInternalError);
  EXPECT_EQ(err, "wg2-test: internal error: boom\n");
  EXPECT_EQ(RunWithCommandLine([]() -> int { throw 42; }, &err), kExitInternalError);
  EXPECT_EQ(err, "wg2-test: internal error: an unknown exception\n");
}

}  // namespace
}  // namespace wg2
