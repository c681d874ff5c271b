// wg2-validate-model: the recorded motor torque of a log against the torque the dynamic model
// predicts with each friction form (paper Figure 5), with the RMS difference per joint.
//
//   wg2-validate-model --log LOG [--model FILE] [--out CSV] [--plot PNG] [--filter-hz F]
// Exit codes: 0 ok, 1 bad input.
#include <iostream>

#include "drivers/commands.h"
#include "observer/io/command_main.h"

int main(int argc, char** argv) {
  wg2::CommandLine command_line{"Compare a log's motor torque with M ddq + C dq + G + friction model (paper Fig. 5)."};
  wg2::ValidateModelArgs args;
  command_line.AddOption("--log", args.log_path, "recorded log CSV t,q1..,dq1..,tau1.. (the user applying nothing)")
      .Required();
  command_line.AddOption("--model", args.model_path, "robot model YAML (default: the built-in WG2)");
  command_line.AddOption("--out", args.out_path, "CSV of the recorded and predicted torques");
  command_line.AddOption("--plot", args.plot_path, "PNG in the layout of the paper's Figure 5");
  command_line.AddOption("--filter-hz", args.acceleration_filter_hz,
                         "zero-phase low-pass of the differentiated velocity [Hz]").ShowDefault();
  return wg2::RunCommand("wg2-validate-model", command_line, argc, argv, [&] {
    return wg2::RunValidateModel(args, std::cout);
  });
}
