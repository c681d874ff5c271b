// wg2-identify-inertia: the links' mass, first moments and inertia together with the joints'
// friction, from a log of an exciting trajectory (e.g. wg2-simulate --trajectory exciting), kept
// physically consistent, with the base parameters the log determines; optionally written into the
// model file.
//
//   wg2-identify-inertia --log LOG [--model FILE] [--update-model FILE [--refit-friction]]
//       [--friction-form original|simplified|smooth] [--identify-armature] [--filter-hz F] [--rest-speed V]
//       [--plot PNG [--plot-window START,END]]
// --update-model writes the links; the file's friction (e.g. a wg2-identify-friction fit) is kept
// unless --refit-friction asks for the friction identified here.
// Exit codes: 0 identified, 1 bad input (an unusable log among them), 2 no valid converged model
// (nothing written; the reason on stderr).
#include <iostream>

#include "design/identification/identify_commands.h"
#include "observer/io/command_main.h"

int main(int argc, char** argv) {
  wg2::CommandLine command_line{"Identify the links' inertial parameters and the friction from an exciting run."};
  wg2::IdentifyInertiaArgs args;
  command_line.AddOption("--log", args.log_path, "recorded log CSV of an exciting trajectory, every joint moving")
      .Required();
  command_line.AddOption("--model", args.model_path,
                         "starting robot model YAML (default: --update-model's file, else the built-in WG2)");
  command_line.AddOption("--update-model", args.update_model_path,
                         "model YAML to write the identified parameters into (in place, atomically)");
  command_line.AddOption("--friction-form", args.friction_form,
                         "friction form identified with the links (default: the model's)");
  command_line.AddFlag("--identify-armature", args.options.identify_armature,
                       "also identify each joint's armature (rotor inertia at the joint, >= 0); else the model's is used");
  command_line.AddFlag("--refit-friction", args.refit_friction,
                       "with --update-model, also write the friction identified with the links (default: keep the file's)");
  command_line.AddOption("--filter-hz", args.options.filter_hz, "parallel zero-phase filter [Hz]").ShowDefault();
  command_line.AddOption("--state-filter-hz", args.options.state_filter_hz,
                         "zero-phase low-pass of q before differentiation [Hz]").ShowDefault();
  command_line.AddOption("--decimate", args.options.decimation, "use every n-th sample after filtering")
      .ShowDefault();
  command_line.AddOption("--prior-weight", args.options.prior_weight, "weight of the starting model's values")
      .ShowDefault();
  command_line.AddOption("--rest-speed", args.options.rest_speed,
                         "a joint rests below this |dq| [rad/s]: its rows there are left out (static friction)")
      .ShowDefault();
  command_line.AddOption("--rest-seconds", args.options.rest_seconds,
                         "shortest rest [s] (a joint whose friction law fails at its turnarounds has them all left out)")
      .ShowDefault();
  command_line.AddOption("--plot", args.plot_path,
                         "PNG per joint: the filtered torque against the CAD and identified models, and their residuals");
  command_line.AddOption("--plot-window", args.plot_window, "START,END [s]: the part of the log the plot shows "
                         "(default: its first 10 s)").Delimiter(',');
  return wg2::RunCommand("wg2-identify-inertia", command_line, argc, argv,
                         [&] { return wg2::RunIdentifyInertia(args, std::cout, std::cerr); });
}
