// libFuzzer target: the robot model loader (observer/io/model_yaml.h) on arbitrary bytes.
// The contract under test (issue 15, bad input): any input either loads or throws wg2::InputError
// naming the file; nothing else may escape (an uncaught exception aborts, which libFuzzer reports as
// a crash), and ASan/UBSan find memory errors and undefined behaviour. A model that loads must
//   - be valid (ValidateRobotModel finds nothing),
//   - survive the writer: RobotModelToYaml read back gives the same text again,
//   - have finite dynamics at the corners of its workspace at full speed: the loader's bounds
//     (docs/conventions.md section 2a) exist so that M, C dq, G and dM/dt cannot overflow.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "observer/chain.h"
#include "observer/dynamics.h"
#include "observer/io/input_error.h"
#include "observer/io/model_yaml.h"
#include "observer/robot_model.h"

namespace {

// M, C dq, G and dM/dt at q = each joint's lower (then upper) limit and dq = +-velocity_limit.
void RequireFiniteDynamics(const wg2::RobotModel& model) {
  const int n = model.dof();
  const wg2::ChainXd chain = wg2::MakeChain<double, Eigen::Dynamic>(model);
  wg2::DynamicsData<double, Eigen::Dynamic> data(n);
  Eigen::VectorXd q(n), dq(n);
  for (int corner = 0; corner < 2; ++corner) {
    for (int i = 0; i < n; ++i) {
      const wg2::JointSpec& j = model.joints[i];
      q(i) = corner == 0 ? j.q_min : j.q_max;
      dq(i) = (i % 2 == corner ? 1.0 : -1.0) * j.dq_max;
    }
    wg2::ComputeDynamics(chain, q, dq, &data);
    if (!(data.M.allFinite() && data.C_dq.allFinite() && data.G.allFinite() && data.Mdot.allFinite())) {
      std::abort();  // a loaded model whose dynamics overflow: the bounds do not hold
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  wg2::RobotModel model;
  try {
    model = wg2::ParseRobotModelYaml(text, "fuzz-input");
  } catch (const wg2::InputError& e) {
    if (std::string(e.what()).rfind("fuzz-input", 0) != 0) std::abort();  // the message names the file
    return 0;
  }
  if (!wg2::ValidateRobotModel(model).empty()) std::abort();
  const std::string written = wg2::RobotModelToYaml(model);
  try {
    const wg2::RobotModel again = wg2::ParseRobotModelYaml(written, "round-trip");
    if (wg2::RobotModelToYaml(again) != written) std::abort();
  } catch (const wg2::InputError&) {
    std::abort();  // what the writer writes, the reader must read
  }
  RequireFiniteDynamics(model);
  return 0;
}
