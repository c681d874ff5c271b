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

}  // namespace wg2::testing
