// wg2-replay: run the certified observer over a recorded log (docs/conventions.md section 8), row by row at the
// certificate's rate, and write its estimates (and a plot).
//
//   wg2-replay --cert CERT [--model FILE] --log LOG --out EST [--plot PNG]
// Exit codes: 0 ok, 1 bad input (a log recorded at another rate, a refused certificate). Jitter within
// kTimeStepTolerance (observer/ndo.h) is run; a dropped row or an irregular step is held and counted.
#include <iostream>

#include "drivers/commands.h"
#include "drivers/observer_command_options.h"
#include "observer/io/command_main.h"

int main(int argc, char** argv) {
  wg2::CommandLine command_line{"Replay a recorded log through the certified nonlinear disturbance observer."};
  wg2::ReplayArgs args;
  wg2::ObserverCommandOptions observer_options;
  command_line.AddOption("--cert", args.observer.cert_path, "gain certificate JSON").Required();
  command_line.AddOption("--model", args.model_path, "robot model YAML (default: the built-in WG2)");
  command_line.AddOption("--log", args.log_path, "recorded log CSV t,q1..,dq1..,tau1..").Required();
  command_line.AddOption("--out", args.out_path, "estimates CSV to write").Required();
  command_line.AddOption("--plot", args.plot_path, "PNG of the estimates against the truth or the friction model");
  observer_options.Add(&command_line, &args.observer);
  return wg2::RunCommand("wg2-replay", command_line, argc, argv, [&] {
    observer_options.SetFriction(&args.observer);
    args.plot_quantity = observer_options.plot_quantity();
    return wg2::RunReplay(args, std::cout);
  });
}
