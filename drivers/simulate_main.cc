// wg2-simulate: run the simulated WG2 (drivers/simulated_robot.h) and, with --cert, the certified
// observer online on its samples; write the recorded log (docs/conventions.md section 8), the estimates and a plot.
//
//   wg2-simulate [--model FILE] [--cert CERT] [--profile CSV] [--duration S] --out LOG
//                [--estimates EST] [--plot PNG] [simulation options]
// Exit codes: 0 ok, 1 bad input (including a certificate the verification refuses).
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "drivers/commands.h"
#include "drivers/observer_command_options.h"
#include "observer/io/command_main.h"

int main(int argc, char** argv) {
  CLI::App app{"Simulate the WG2 under PD control (RK4 plant, encoder quantization, filtered velocity, "
               "true friction with an unmodelled term) and run the certified observer on it."};
  wg2::SimulateArgs args;
  wg2::SimulatedRobotOptions& sim = args.simulation;
  wg2::ObserverCommandOptions observer_options;
  std::string true_friction = "simplified+viscous", trajectory = "sinusoid";
  bool no_quantization = false;
  app.add_option("--model", args.model_path, "robot model YAML of the observer (default: the built-in WG2)");
  app.add_option("--plant-model", args.plant_model_path,
                 "robot model YAML of the simulated robot's truth (default: --model)");
  app.add_option("--cert", args.observer.cert_path, "gain certificate JSON: runs the observer online");
  app.add_option("--profile", args.profile_path, "user torque profile CSV t,tau_int1,tau_int2 (default: none)");
  app.add_option("--duration", sim.duration, "simulated time [s]")->capture_default_str();
  app.add_option("--out", args.out_path, "recorded log CSV to write")->required();
  app.add_option("--estimates", args.estimates_path, "observer estimates CSV to write (needs --cert)");
  app.add_option("--plot", args.plot_path, "PNG of the estimates against the truth (needs --cert)");
  // Worded for the observer: --true-friction is the simulated robot's.
  observer_options.Add(&app, &args.observer,
                       {"observer's friction model: original, simplified, smooth (default: the model's)",
                        "inside or after the observer (default: the model's)"});
  app.add_option("--trajectory", trajectory, "hold, sinusoid, constant-velocity or exciting")->capture_default_str();
  app.add_option("--offset", sim.trajectory.offset, "trajectory centre per joint [rad]")->delimiter(',');
  app.add_option("--amplitude", sim.trajectory.amplitude, "trajectory amplitude per joint [rad]")->delimiter(',');
  app.add_option("--frequency", sim.trajectory.frequency, "sinusoid (exciting: base) frequency per joint [Hz]")->delimiter(',');
  app.add_option("--phase", sim.trajectory.phase, "sinusoid phase per joint [rad] (default -pi/2: start at rest)")->delimiter(',');
  app.add_option("--velocity", sim.trajectory.velocity, "constant-velocity speed per joint [rad/s] (0: hold)")->delimiter(',');
  app.add_option("--acceleration", sim.trajectory.acceleration, "constant-velocity turnaround acceleration per joint [rad/s^2]")->delimiter(',');
  app.add_option("--harmonics", sim.trajectory.harmonics, "exciting trajectory: sinusoids per joint")->capture_default_str();
  app.add_option("--true-friction", true_friction, "simplified+viscous, simplified, original, smooth or none")->capture_default_str();
  app.add_option("--viscous", sim.viscous, "unmodelled viscous friction per joint [N*m*s/rad]")->delimiter(',');
  app.add_option("--kp", sim.kp, "PD position gain per joint [N*m/rad]")->delimiter(',');
  app.add_option("--kd", sim.kd, "PD velocity gain per joint [N*m*s/rad]")->delimiter(',');
  app.add_option("--pd-bandwidth", sim.pd_bandwidth, "default PD gains' bandwidth [rad/s]")->capture_default_str();
  app.add_flag("--no-quantization", no_quantization, "exact encoder positions");
  app.add_option("--counts-per-rev", sim.counts_per_motor_rev, "encoder counts per motor revolution")->capture_default_str();
  app.add_flag("--exact-velocity", sim.exact_velocity, "measured velocity = true velocity (no difference, no filter)");
  app.add_option("--velocity-filter", sim.velocity_filter_hz, "velocity low-pass cutoff [Hz] (0: none)")->capture_default_str();
  app.add_option("--torque-noise", sim.torque_noise, "standard deviation of the recorded torque's noise [N*m]")->capture_default_str();
  app.add_option("--substeps", sim.substeps, "RK4 steps per sample period")->capture_default_str();
  app.add_option("--seed", sim.seed, "random seed (encoder phase, noise, exciting phases)")->capture_default_str();
  return wg2::RunCommand("wg2-simulate", app, argc, argv, [&] {
    observer_options.SetFriction(&args.observer);
    sim.true_friction = wg2::ParseTrueFriction(true_friction, "--true-friction");
    sim.trajectory.kind = wg2::ParseTrajectoryKind(trajectory, "--trajectory");
    args.plot_quantity = observer_options.plot_quantity();
    sim.quantize = !no_quantization;
    return wg2::RunSimulate(args, std::cout);
  });
}
