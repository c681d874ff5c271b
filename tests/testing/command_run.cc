#include "tests/testing/command_run.h"

#include <sys/wait.h>

#include <cstdlib>

#include "observer/io/atomic_file.h"

namespace wg2::testing {

CommandRun RunCommand(const std::string& executable, const std::string& args,
                      const std::string& capture_stem) {
  const std::string out = capture_stem + ".out", err = capture_stem + ".err";
  const std::string command = executable + " " + args + " > " + out + " 2> " + err;
  const int status = std::system(command.c_str());
  CommandRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = ReadTextFile(out);
  run.err = ReadTextFile(err);
  return run;
}

std::vector<std::string> UnmetRefusals(const std::string& executable, const std::vector<Refusal>& refusals,
                                       const std::string& capture_stem, int timeout_seconds) {
  std::vector<std::string> unmet;
  for (const Refusal& r : refusals) {
    const CommandRun run =
        RunCommand("timeout " + std::to_string(timeout_seconds) + " " + executable, r.args, capture_stem);
    if (run.exit_code != 1 || run.err.find(r.named) == std::string::npos) {
      unmet.push_back("'" + r.args + "': exit " + std::to_string(run.exit_code) +
                      (run.exit_code == 124 ? " (timed out)" : "") + ", expected 1 naming '" + r.named +
                      "'; stderr: " + run.err);
    }
  }
  return unmet;
}

}  // namespace wg2::testing
