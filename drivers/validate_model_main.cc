// wg2-validate-model: the recorded motor torque of a log against the torque the dynamic model
// predicts with each friction form (paper Figure 5), with the RMS difference per joint.
//
//   wg2-validate-model --log LOG [--model FILE] [--out CSV] [--plot PNG] [--filter-hz F]
// Exit codes: 0 ok, 1 bad input.
#include <iostream>

#include <CLI/CLI.hpp>

#include "drivers/commands.h"
#include "observer/io/command_main.h"

int main(int argc, char** argv) {
  CLI::App app{"Compare a log's motor torque with M ddq + C dq + G + friction model (paper Fig. 5)."};
  wg2::ValidateModelArgs args;
  app.add_option("--log", args.log_path, "recorded log CSV t,q1..,dq1..,tau1.. (the user applying nothing)")
      ->required();
  app.add_option("--model", args.model_path, "robot model YAML (default: the built-in WG2)");
  app.add_option("--out", args.out_path, "CSV of the recorded and predicted torques");
  app.add_option("--plot", args.plot_path, "PNG in the layout of the paper's Figure 5");
  app.add_option("--filter-hz", args.acceleration_filter_hz,
                 "zero-phase low-pass of the differentiated velocity [Hz]")->capture_default_str();
  return wg2::RunCommand("wg2-validate-model", app, argc, argv, [&] {
    return wg2::RunValidateModel(args, std::cout);
  });
}
