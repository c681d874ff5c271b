// Choosing omega_max from recordings (`wg2-tune-bandwidth`). At each cap of a grid, the certified
// design through the drivers' gate (design/gated_design.h) and the observer it certifies run over
// recorded logs in which the user applies no torque: at rest (the sensors' noise reaches the
// estimate) and moving (what the dynamic and friction models miss). A faster observer shows a
// user's torque sooner and more of it, and more of that noise. Per joint and cap:
//   noise    rms and peak of tau_int_hat, the worst over the logs, once the observer has settled
//            (after kSettlingTimeConstants / alpha; held and uninitialised samples left out);
//   lag      the joint's rate lambda_i = L(q_c)_ii (L = Y M^-1 at the centre of the q-box), its time
//            constant 1 / lambda_i, and the attenuation of a first-order filter of that rate at the
//            named frequency f, lambda_i / sqrt(lambda_i^2 + (2 pi f)^2): the fraction of a user's
//            torque at f that the estimate shows.
// With a noise target (one for every joint or one per joint), each joint gets the largest certified
// cap of the grid whose noise rms is within its target; those per-joint caps are then designed
// together (the joints couple through M) and measured again. Caps that the gate refuses at the
// model's rate (the discrete limit, docs/design.md section 5) are reported as such, never used.
//
//   const wg2::BandwidthTuning tuning = wg2::TuneBandwidth(model, {rest_log, motion_log}, options);
//   std::cout << wg2::TuningSummary(model, tuning, options);
#ifndef WG2_DESIGN_BANDWIDTH_TUNING_H_
#define WG2_DESIGN_BANDWIDTH_TUNING_H_

#include <optional>
#include <string>
#include <vector>

#include "design/gain_design.h"
#include "observer/io/log_files.h"
#include "observer/io/output_files.h"
#include "observer/robot_model.h"
#include "verify/verify_certificate.h"

namespace wg2 {

// The estimate is scored after this many time constants 1 / alpha of the certified design.
inline constexpr double kSettlingTimeConstants = 5.0;

struct BandwidthTuningOptions {
  std::vector<double> omega_grid = {5.0, 10.0, 20.0, 40.0, 80.0};  // caps, the same for every joint [rad/s]
  double frequency_hz = 0.5;        // where the attenuation is reported [Hz]
  std::vector<double> noise_target; // rms [N*m]: one for every joint or one per joint; empty: none
  DesignOptions design;             // objective, tolerance, time budget (omega_max is set per cap)
  VerifyOptions verify;             // the gate's verification
  bool progress = false;            // one line per cap on stderr

  // True when usable; otherwise *why says which field is wrong and why (dof: the model's joints).
  bool IsValid(int dof, std::string* why = nullptr) const;
};

struct JointTuning {
  double noise_rms = 0.0, noise_peak = 0.0;  // [N*m], the worst over the logs
  std::string worst_log;                     // the log of noise_rms
  std::vector<double> log_rms;               // noise rms on each log, in the order given [N*m]
  double rate = 0.0;                         // lambda_i [rad/s]
  double time_constant = 0.0;                // 1 / lambda_i [s]
  double attenuation = 0.0;                  // at frequency_hz, in (0, 1]
};

struct CapTuning {
  std::vector<double> omega_max;   // per joint [rad/s]
  bool certified = false;          // designed, and accepted by the gate
  std::string refusal;             // why not, in one line
  double alpha = 0.0;              // [1/s]
  std::vector<JointTuning> joints;
};

struct BandwidthTuning {
  std::vector<std::string> log_names;         // the logs' sources, in the order given
  std::vector<CapTuning> grid;                // in the order of options.omega_grid
  std::optional<CapTuning> recommended;       // with a noise target: the per-joint caps, designed
  std::vector<std::string> unmet;             // joints whose target no certified cap meets
};

// Throws InputError naming the log when one cannot run at the model's rate (CheckLogTiming), and
// std::invalid_argument for options that are not IsValid.
BandwidthTuning TuneBandwidth(const RobotModel& model, const std::vector<RecordedLog>& logs,
                              const BandwidthTuningOptions& options);

// The recommendation for options.noise_target from a grid already evaluated (TuneBandwidth's second
// half): tuning.grid is kept, recommended and unmet are filled (nothing when there is no target).
void Recommend(const RobotModel& model, const std::vector<RecordedLog>& logs,
               const BandwidthTuningOptions& options, BandwidthTuning* tuning);

// The table and the recommendation, by joint name.
std::string TuningSummary(const RobotModel& model, const BandwidthTuning& tuning,
                          const BandwidthTuningOptions& options);

// One panel per joint: noise rms and peak against the time constant 1 / omega_max of the certified
// caps, with the target when there is one; staged in `outputs`, where png_path is a declared output
// (observer/io/output_files.h). Throws InputError (png_path, its option, reason) as DrawPlot, and
// when no cap is certified.
void PlotTuning(const RobotModel& model, const BandwidthTuning& tuning,
                const BandwidthTuningOptions& options, const std::string& png_path,
                OutputFiles* outputs);

}  // namespace wg2

#endif  // WG2_DESIGN_BANDWIDTH_TUNING_H_
