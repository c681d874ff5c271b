// The command-line options wg2-simulate and wg2-replay share: how the certified observer runs
// (--friction-form, --friction-placement, --verify-budget) and what --plot draws (--plot-quantity).
// Add() declares them on the command's CommandLine, where --help lists them; once the command line is
// parsed, SetFriction() and plot_quantity() turn the text given into values, throwing InputError
// naming the option for a value that is not one of its choices.
#ifndef WG2_DRIVERS_OBSERVER_COMMAND_OPTIONS_H_
#define WG2_DRIVERS_OBSERVER_COMMAND_OPTIONS_H_

#include <string>

#include "drivers/commands.h"
#include "observer/io/command_line.h"

namespace wg2 {

// The --help text of the friction options, which each command words for what it runs.
struct FrictionOptionHelp {
  std::string friction_form = "original, simplified, smooth (default: the model's)";
  std::string friction_placement = "inside or after (default: the model's)";
};

class ObserverCommandOptions {
 public:
  // Declares the four options on *command_line, bound to this object and to observer->verify_budget_seconds
  // (whose current value --help shows as the default): both must stay in place until parsing.
  void Add(CommandLine* command_line, ObserverArgs* observer, const FrictionOptionHelp& help = {});

  // --friction-form and --friction-placement as given (empty: the model's) into *observer.
  void SetFriction(ObserverArgs* observer) const;
  // --plot-quantity.
  PlotQuantity plot_quantity() const;

 private:
  std::string friction_form_, friction_placement_, plot_quantity_ = "auto";
};

}  // namespace wg2

#endif  // WG2_DRIVERS_OBSERVER_COMMAND_OPTIONS_H_
