// What every command of the project shares: its exit codes and the frame of its main(). A command
// parses its options into a struct with CLI11 and hands RunCommand the body that does the work:
//
//   int main(int argc, char** argv) {
//     CLI::App app{"..."};
//     wg2::ReplayArgs args;
//     app.add_option("--log", args.log_path, "...")->required();
//     return wg2::RunCommand("wg2-replay", app, argc, argv, [&] { return wg2::RunReplay(args, std::cout); });
//   }
//
// RunCommand is the one place where options errors, bad input and anything unexpected become a
// message on stderr and an exit code (README.md, "Exit codes"); no exception leaves a main.
#ifndef WG2_OBSERVER_IO_COMMAND_MAIN_H_
#define WG2_OBSERVER_IO_COMMAND_MAIN_H_

#include <functional>

#include <CLI/CLI.hpp>

namespace wg2 {

// The exit codes of every command.
enum ExitCode : int {
  kExitOk = 0,              // done (also --help)
  kExitBadInput = 1,        // bad input or usage: file, line, field and reason on stderr
  kExitInfeasibleDesign = 2,  // wg2-design-gains: no certified design (the blocking constraint named)
  kExitNotCertified = 3,    // wg2-verify-gains: a hypothesis is refuted or undecided
  kExitInternalError = 4,   // a bug or an exhausted resource (out of memory): the message says what
};

// Parses argc/argv with `app` (CLI11 prints its own usage errors, and --help; exit kExitBadInput or
// kExitOk), then returns body(). An InputError or std::invalid_argument thrown by the body is printed
// as "<command>: <what>" and gives kExitBadInput; any other exception "<command>: internal error:
// <what>" and kExitInternalError.
int RunCommand(const char* command, CLI::App& app, int argc, char** argv,
               const std::function<int()>& body);

}  // namespace wg2

#endif  // WG2_OBSERVER_IO_COMMAND_MAIN_H_
