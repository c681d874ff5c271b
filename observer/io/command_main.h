// What every command of the project shares: its exit codes and the frame of its main(). A command
// declares its options on a CommandLine (observer/io/command_line.h) and hands RunCommand the body
// that does the work:
//
//   int main(int argc, char** argv) {
//     wg2::CommandLine command_line{"..."};
//     wg2::ReplayArgs args;
//     command_line.AddOption("--log", args.log_path, "...").Required();
//     return wg2::RunCommand("wg2-replay", command_line, argc, argv,
//                            [&] { return wg2::RunReplay(args, std::cout); });
//   }
//
// RunCommand is the one place where options errors, bad input and anything unexpected become a
// message on stderr and an exit code (README.md, "Exit codes"); no exception leaves a main.
#ifndef WG2_OBSERVER_IO_COMMAND_MAIN_H_
#define WG2_OBSERVER_IO_COMMAND_MAIN_H_

#include <functional>

#include "observer/io/command_line.h"

namespace wg2 {

// The exit codes of every command.
enum ExitCode : int {
  kExitOk = 0,              // done (also --help)
  kExitBadInput = 1,        // bad input or usage: file, line, field and reason on stderr
  kExitInfeasibleDesign = 2,  // wg2-design-gains: no certified design (the blocking constraint named)
  kExitNotIdentified = 2,   // wg2-identify-friction/-inertia: no valid converged fit (nothing written)
  kExitNotCertified = 3,    // wg2-verify-gains: a hypothesis is refuted or undecided
  kExitInternalError = 4,   // a bug or an exhausted resource (out of memory): the message says what
};

// Parses argc/argv with `command_line` (which prints its own usage errors, and --help; exit
// kExitBadInput or kExitOk), then returns body(). An InputError or std::invalid_argument thrown by the body is printed
// as "<command>: <what>" and gives kExitBadInput; any other exception "<command>: internal error:
// <what>" and kExitInternalError.
int RunCommand(const char* command, CommandLine& command_line, int argc, char** argv,
               const std::function<int()>& body);

}  // namespace wg2

#endif  // WG2_OBSERVER_IO_COMMAND_MAIN_H_
