// The project's commands run as a user runs them, through the shell, for the tests of their exit
// codes and messages: what the command wrote goes to files and is read back, so that a test sees
// stdout and stderr apart.
#ifndef WG2_TESTS_TESTING_COMMAND_RUN_H_
#define WG2_TESTS_TESTING_COMMAND_RUN_H_

#include <string>
#include <vector>

namespace wg2::testing {

struct CommandRun {
  int exit_code = -1;  // -1 when the command did not exit normally (a signal)
  std::string out, err;
};

// Runs `executable args` through the shell with stdout in `capture_stem`.out and stderr in
// `capture_stem`.err (the folder must exist), and reads both back.
CommandRun RunCommand(const std::string& executable, const std::string& args,
                      const std::string& capture_stem);

// A command line that the command must refuse as bad input (exit 1) with `named` on stderr: the
// option or file and the reason, as the user should read them.
struct Refusal {
  std::string args;
  std::string named;
};

// Runs `executable refusal.args` for each refusal, each limited to `timeout_seconds` (a hang fails
// the case instead of blocking the suite), and returns one line per refusal that did not happen as
// expected (the arguments, the exit code and stderr); empty when all did.
std::vector<std::string> UnmetRefusals(const std::string& executable, const std::vector<Refusal>& refusals,
                                       const std::string& capture_stem, int timeout_seconds = 30);

}  // namespace wg2::testing

#endif  // WG2_TESTS_TESTING_COMMAND_RUN_H_
