// wg2-identify-friction: friction of one joint from logs of constant-velocity runs (paper section
// 3.3, Figure 4): points per constant-velocity segment, a Ceres fit of the chosen form with a
// robust loss and standard errors, optionally written into the model file.
//
//   wg2-identify-friction --log LOG [--log LOG2 ...] --joint J [--form original|simplified|smooth]
//       [--model FILE] [--update-model FILE] [--select-form] [--breakpoints a,b,..] [--fit-breakpoints]
//       [--plot PNG] [--points CSV]
// Exit codes: 0 identified, 1 bad input (an unusable log among them), 2 the fit did not converge
// (nothing written; the reason on stderr).
#include <iostream>

#include "design/identification/identify_commands.h"
#include "observer/io/command_main.h"

int main(int argc, char** argv) {
  wg2::CommandLine command_line{"Identify a joint's friction from constant-velocity runs (paper section 3.3)."};
  wg2::IdentifyFrictionArgs args;
  std::vector<double> breakpoints;
  command_line.AddOption("--log", args.log_paths, "recorded log CSV (repeat for several runs)").Required();
  command_line.AddOption("--joint", args.joint, "joint number, 1-based").Required();
  command_line.AddOption("--form", args.form, "original | simplified | smooth (default: the model's form)");
  command_line.AddOption("--model", args.model_path,
                         "robot model YAML for the rigid-body term (default: --update-model's file, else the built-in WG2)");
  command_line.AddOption("--update-model", args.update_model_path,
                         "model YAML to write the fitted law into (in place, atomically)");
  command_line.AddFlag("--select-form", args.select_form, "also make the fitted form the model's friction.form");
  command_line.AddOption("--breakpoints", breakpoints, "piecewise breakpoints [rad/s] (default: the model's)")
      .Delimiter(',');
  command_line.AddFlag("--fit-breakpoints", args.fit_breakpoints, "move the breakpoints other than 0 to fit");
  command_line.AddOption("--plot", args.plot_path, "PNG of points and fits (paper Figure 4)");
  command_line.AddOption("--points", args.points_path, "CSV of the friction points");
  command_line.AddOption("--filter-hz", args.segments.filter_hz, "zero-phase low-pass of q [Hz]").ShowDefault();
  command_line.AddOption("--min-duration", args.segments.min_duration, "shortest segment kept [s]").ShowDefault();
  command_line.AddOption("--trim-fraction", args.segments.trim_fraction, "fraction dropped at each end of a plateau")
      .ShowDefault();
  command_line.AddOption("--loss-scale", args.fit.loss_scale, "Huber scale [N*m] (0: automatic)").ShowDefault();
  command_line.AddFlag("!--no-robust", args.fit.robust, "plain least squares instead of the Huber loss");
  return wg2::RunCommand("wg2-identify-friction", command_line, argc, argv, [&] {
    if (!breakpoints.empty()) args.breakpoints = breakpoints;
    return wg2::RunIdentifyFriction(args, std::cout, std::cerr);
  });
}
