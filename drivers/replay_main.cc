// wg2-replay: run the certified observer over a recorded log (spec section 8), row by row at the
// certificate's rate, and write its estimates (and a plot).
//
//   wg2-replay --cert CERT [--model FILE] --log LOG --out EST [--plot PNG]
// Exit codes: 0 ok, 1 bad input (a log at another rate or with irregular steps, a refused certificate).
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "drivers/commands.h"
#include "observer/io/command_main.h"

int main(int argc, char** argv) {
  CLI::App app{"Replay a recorded log through the certified nonlinear disturbance observer."};
  wg2::ReplayArgs args;
  std::string form, placement, plot_quantity = "auto";
  app.add_option("--cert", args.observer.cert_path, "gain certificate JSON")->required();
  app.add_option("--model", args.model_path, "robot model YAML (default: the built-in WG2)");
  app.add_option("--log", args.log_path, "recorded log CSV t,q1..,dq1..,tau1..")->required();
  app.add_option("--out", args.out_path, "estimates CSV to write")->required();
  app.add_option("--plot", args.plot_path, "PNG of the estimates against the truth or the friction model");
  app.add_option("--plot-quantity", plot_quantity, "auto, interaction or friction")->capture_default_str();
  app.add_option("--friction-form", form, "original, simplified, smooth (default: the model's)");
  app.add_option("--friction-placement", placement, "inside or after (default: the model's)");
  app.add_option("--verify-budget", args.observer.verify_budget_seconds,
                 "time budget of the certificate's verification [s]")->capture_default_str();
  return wg2::RunCommand("wg2-replay", app, argc, argv, [&] {
    wg2::SetObserverFriction(form, placement, &args.observer);
    args.plot_quantity = wg2::ParsePlotQuantity(plot_quantity, "--plot-quantity");
    return wg2::RunReplay(args, std::cout);
  });
}
