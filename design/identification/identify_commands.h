// The library calls behind wg2-identify-friction and wg2-identify-inertia (their mains only parse
// options into these structs). Each prints a report to `out` and returns the exit code
// (observer/io/command_main.h, README.md "Commands"):
//   0  identified (and the model file updated when asked);
//   2  kExitNotIdentified: the fit did not converge or gave a model that does not validate; nothing
//      written, the reason on `err` ("wg2-identify-...: file: reason", as every command's errors).
// Bad input (files, options, logs, among them a log with a sample beyond the observer's sanity
// limits, RequireSaneSamples) throws InputError, which the mains print and turn into exit 1.
//
// The model: --model FILE, else the --update-model FILE when given (the file being improved), else
// the built-in WG2. --update-model FILE rewrites only the identified fields of FILE, in place, and
// checks that the result reloads to the identified model (model_update.h). Every file written is
// checked before the logs are read, and the files are written together at the end or not at all
// (observer/io/output_files.h); a run that exits 2 leaves the model as it was, and still writes its
// --points and --plot.
#ifndef WG2_DESIGN_IDENTIFICATION_IDENTIFY_COMMANDS_H_
#define WG2_DESIGN_IDENTIFICATION_IDENTIFY_COMMANDS_H_

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "design/identification/friction_fit.h"
#include "design/identification/friction_points.h"
#include "design/identification/inertia_identification.h"

namespace wg2 {


struct IdentifyFrictionArgs {
  std::vector<std::string> log_paths;  // --log (repeatable: one log per run velocity is common)
  int joint = 0;                       // --joint, 1-based
  std::string form;                    // --form (empty: the model's friction.form)
  std::string model_path;              // --model
  std::string update_model_path;       // --update-model
  bool select_form = false;            // --select-form: also set friction.form in the model file
  std::optional<std::vector<double>> breakpoints;  // --breakpoints (empty: the model's)
  bool fit_breakpoints = false;        // --fit-breakpoints
  std::string plot_path;               // --plot (paper Figure 4)
  std::string points_path;             // --points: CSV of the friction points
  SegmentOptions segments;
  FrictionFitOptions fit;
};
int RunIdentifyFriction(const IdentifyFrictionArgs& args, std::ostream& out, std::ostream& err);

struct IdentifyInertiaArgs {
  std::string log_path;                // --log
  std::string model_path;              // --model
  std::string update_model_path;       // --update-model
  std::string friction_form;           // --friction-form (empty: the model's)
  // --refit-friction: --update-model also writes the friction identified with the links; without
  // it the file's friction (e.g. fitted by wg2-identify-friction) is kept.
  bool refit_friction = false;
  std::string plot_path;               // --plot: measured against CAD and identified torques
  // --plot-window START,END [s]: the stretch of the log the plot shows (empty: its first 10 s, so
  // that single periods stay readable).
  std::vector<double> plot_window;
  InertiaIdentificationOptions options;
};
int RunIdentifyInertia(const IdentifyInertiaArgs& args, std::ostream& out, std::ostream& err);

}  // namespace wg2

#endif  // WG2_DESIGN_IDENTIFICATION_IDENTIFY_COMMANDS_H_
