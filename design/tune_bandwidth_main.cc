// wg2-tune-bandwidth: which omega_max to pick, from recordings without user torque (a thin main over
// wg2::TuneBandwidth, design/bandwidth_tuning.h).
//
//   wg2-tune-bandwidth [--model FILE] --log REST_LOG [--log MOTION_LOG ...] [--omega-grid 5,10,20,40,80]
//                      [--frequency HZ] [--noise-target N | n1,n2,...] [--plot PNG] [--time-budget S]
//
// For each cap of the grid (the same for every joint): the certified design, accepted by the gate the
// drivers use, and per joint the noise of tau_int_hat on the logs (rms, peak) and the lag (rate, time
// constant, attenuation at --frequency). With --noise-target, the largest certified cap per joint
// within it, designed together and measured again, and the wg2-design-gains line to use. Exit codes:
// 0 done; 1 bad input (a log at another rate than the model's, an option out of range).
#include <iostream>
#include <string>
#include <vector>

#include "design/bandwidth_tuning.h"
#include "design/ceres_logging.h"
#include "observer/io/builtin_models.h"
#include "observer/io/command_main.h"
#include "observer/io/input_error.h"
#include "observer/io/log_files.h"
#include "observer/io/output_files.h"

int main(int argc, char** argv) {
  wg2::QuietCeresLogging(argv[0]);
  wg2::CommandLine command_line{"Noise against lag of the certified observer at a grid of bandwidth caps, on recorded "
                                "logs without user torque, and the per-joint caps for a noise target (docs/design.md)."};
  std::string model_path, plot_path;
  std::vector<std::string> log_paths;
  wg2::BandwidthTuningOptions options;
  double time_budget = 60.0;
  command_line.AddOption("--model", model_path, "robot model YAML (default: the built-in WG2)");
  command_line.AddOption("--log", log_paths,
                         "recorded log without user torque: at rest first, then moving (repeat --log)")
      .Required();
  command_line.AddOption("--omega-grid", options.omega_grid, "caps to try [rad/s] (default 5,10,20,40,80)")
      .Delimiter(',')
      .Positive()
      .AtMost(wg2::kMaxOmegaMax);
  command_line.AddOption("--frequency", options.frequency_hz,
                         "frequency of a user's torque for the attenuation [Hz] (default 0.5)")
      .Positive();
  command_line.AddOption("--noise-target", options.noise_target,
                         "largest acceptable noise rms [N*m]: one value, or one per joint (n1,n2,...)")
      .Delimiter(',')
      .Positive();
  command_line.AddOption("--plot", plot_path, "PNG: noise against the time constant, one panel per joint");
  command_line.AddOption("--time-budget", time_budget,
                         "time limit of each design's searches together, and of each verification [s] (default 60)")
      .Positive();
  return wg2::RunCommand("wg2-tune-bandwidth", command_line, argc, argv, [&] {
    // The plot's place is checked before the designs, and the plot is never drawn over a log.
    wg2::OutputFiles outputs;
    outputs.Input("--model", model_path);
    for (const std::string& path : log_paths) outputs.Input("--log", path);
    outputs.Output("--plot", plot_path);
    const wg2::RobotModel model = wg2::LoadModelOrBuiltin(model_path);
    std::string why;
    if (!options.IsValid(model.dof(), &why)) {
      const std::string field = why.substr(0, why.find(':'));
      const std::string option = field == "omega_grid" ? "--omega-grid"
                                 : field == "noise_target" ? "--noise-target"
                                                           : "--frequency";
      throw wg2::InputError("", 0, option, why);
    }
    options.design.time_budget_seconds = time_budget;
    options.verify.time_budget_seconds = time_budget;
    options.progress = true;
    std::vector<wg2::RecordedLog> logs;
    for (const std::string& path : log_paths) logs.push_back(wg2::ReadRecordedLog(path, model.dof()));
    const wg2::BandwidthTuning tuning = wg2::TuneBandwidth(model, logs, options);
    std::cout << wg2::TuningSummary(model, tuning, options);
    if (!plot_path.empty()) {
      wg2::PlotTuning(model, tuning, options, plot_path, &outputs);
      outputs.Commit();
      std::cout << "wrote " << plot_path << "\n";
    }
    return wg2::kExitOk;
  });
}
