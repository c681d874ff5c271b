#include "drivers/observer_command_options.h"

#include "observer/robot_model.h"

namespace wg2 {

void ObserverCommandOptions::Add(CommandLine* command_line, ObserverArgs* observer,
                                 const FrictionOptionHelp& help) {
  command_line->AddOption("--plot-quantity", plot_quantity_, "auto, interaction or friction")
      .ShowDefault();
  command_line->AddOption("--friction-form", friction_form_, help.friction_form);
  command_line->AddOption("--friction-placement", friction_placement_, help.friction_placement);
  command_line->AddOption("--verify-budget", observer->verify_budget_seconds,
                          "time budget of the certificate's verification [s]")
      .ShowDefault()
      .Positive();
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
