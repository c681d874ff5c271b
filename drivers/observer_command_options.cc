#include "drivers/observer_command_options.h"

#include <CLI/CLI.hpp>

#include "observer/robot_model.h"

namespace wg2 {

void ObserverCommandOptions::Add(CLI::App* app, ObserverArgs* observer,
                                 const FrictionOptionHelp& help) {
  app->add_option("--plot-quantity", plot_quantity_, "auto, interaction or friction")
      ->capture_default_str();
  app->add_option("--friction-form", friction_form_, help.friction_form);
  app->add_option("--friction-placement", friction_placement_, help.friction_placement);
  app->add_option("--verify-budget", observer->verify_budget_seconds,
                  "time budget of the certificate's verification [s]")
      ->capture_default_str();
}

void ObserverCommandOptions::SetFriction(ObserverArgs* observer) const {
  if (!friction_form_.empty()) {
    observer->friction_form = ParseFrictionForm(friction_form_, "--friction-form");
  }
  if (!friction_placement_.empty()) {
    observer->friction_placement = ParseFrictionPlacement(friction_placement_, "--friction-placement");
  }
}

PlotQuantity ObserverCommandOptions::plot_quantity() const {
  return ParsePlotQuantity(plot_quantity_, "--plot-quantity");
}

}  // namespace wg2
