// The project's commands run as a user runs them, through the shell, for the tests of their exit
// codes and messages: what the command wrote goes to files and is read back, so that a test sees
// stdout and stderr apart.
#ifndef WG2_TESTS_TESTING_COMMAND_RUN_H_
#define WG2_TESTS_TESTING_COMMAND_RUN_H_

#include <string>

namespace wg2::testing {

struct CommandRun {
  int exit_code = -1;  // -1 when the command did not exit normally (a signal)
  std::string out, err;
};

// Runs `executable args` through the shell with stdout in `capture_stem`.out and stderr in
// `capture_stem`.err (the folder must exist), and reads both back.
CommandRun RunCommand(const std::string& executable, const std::string& args,
                      const std::string& capture_stem);

}  // namespace wg2::testing

#endif  // WG2_TESTS_TESTING_COMMAND_RUN_H_
