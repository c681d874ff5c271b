// Inertial-parameter identification: the regressor against the dynamics, the parametrization, and
// the headline figures: with a simulated WG2 whose masses and inertias are 10-30% off the CAD
// values, the identifiable combinations come back within 2%, the validation RMS and the observer's
// interaction-torque error (a Figure-6 style run) fall against the CAD model.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "design/identification/inertia_identification.h"
#include "drivers/analysis.h"
#include "drivers/model_validation.h"
#include "drivers/observer_loop.h"
#include "drivers/simulated_robot.h"
#include "observer/chain.h"
#include "observer/dynamics.h"
#include "observer/io/builtin_models.h"
#include "observer/io/input_error.h"
#include "tests/design/identification/sim_logs.h"
#include "tests/testing/ndo_test_support.h"

namespace wg2 {
namespace {

constexpr double kBaseTolerance = 0.02;     // the bound on identifiable combinations
constexpr double kExcitingSeconds = 60.0;   // [s]

// The truth's theta in the identification's layout: links of the plant, simplified friction plus
// the plant's unmodelled viscous term (which the simplified form's slopes absorb exactly).
Eigen::VectorXd TrueParameters(const RobotModel& plant) {
  RobotModel truth = plant;
  for (int i = 0; i < truth.dof(); ++i) {
    for (double& s : truth.joints[i].friction.simplified.slopes) s += testing::kTrueViscous[i];
  }
  return StandardParameters(truth, FrictionForm::kSimplified);
}

TEST(RigidBodyRegressor, TimesTheStandardParametersIsTheDynamics) {
  // W(q, dq, ddq) pi = M ddq + C dq + G for any model with the same kinematics: the regressor is
  // built from one model's chain and applied to another's parameters.
  const RobotModel& cad = BuiltinWg2Model();
  const RobotModel other = testing::PerturbedWg2();
  const Eigen::VectorXd pi = StandardParameters(other, FrictionForm::kOriginal).head(20);
  const ChainXd chain = MakeChain<double, Eigen::Dynamic>(other);
  DynamicsData<double, Eigen::Dynamic> data(2);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector2d q(u(rng), u(rng)), dq(u(rng), u(rng)), ddq(3 * u(rng), 3 * u(rng));
    ComputeDynamics(chain, Eigen::VectorXd(q), Eigen::VectorXd(dq), &data);
    const Eigen::VectorXd tau = data.M * ddq + data.C_dq + data.G;
    const Eigen::VectorXd tau_w = RigidBodyRegressor(cad, q, dq, ddq) * pi;
    EXPECT_LT((tau - tau_w).norm(), 1e-12 * (1.0 + tau.norm())) << tau.transpose() << " vs " << tau_w.transpose();
  }
}

TEST(StandardParameters, RoundTripThroughTheModel) {
  const RobotModel m = testing::PerturbedWg2();
  for (FrictionForm form : {FrictionForm::kOriginal, FrictionForm::kSimplified}) {
    std::vector<std::string> names;
    const Eigen::VectorXd theta = StandardParameters(m, form, &names);
    EXPECT_EQ(names.size(), static_cast<size_t>(theta.size()));
    const RobotModel back = ModelFromParameters(m, form, theta);
    EXPECT_LT((StandardParameters(back, form) - theta).norm(), 1e-15);
    EXPECT_NEAR(back.joints[1].link.com[2], m.joints[1].link.com[2], 1e-15);
    EXPECT_NEAR(back.joints[0].link.ixz, m.joints[0].link.ixz, 1e-15);
  }
}

struct Scenario {
  RobotModel plant = testing::PerturbedWg2();
  RecordedLog log = testing::ExcitingLog(plant, kExcitingSeconds, TrueFriction::kSimplifiedPlusViscous,
                                         testing::kTorqueNoise, 7);
  InertiaIdentification id = IdentifyInertia(BuiltinWg2Model(), log);
};

const Scenario& TheScenario() {
  static const Scenario* s = [] {
    auto* p = new Scenario;
    std::printf("%s", DescribeIdentification(p->id).c_str());
    return p;
  }();
  return *s;
}

TEST(InertiaIdentification, PerturbedPlantIsTenToThirtyPercentOffTheCad) {
  const RobotModel& cad = BuiltinWg2Model();
  const RobotModel& plant = TheScenario().plant;
  EXPECT_TRUE(ValidateRobotModel(plant).empty());
  for (int i = 0; i < 2; ++i) {
    const double r = plant.joints[i].link.mass / cad.joints[i].link.mass;
    EXPECT_GE(std::abs(r - 1.0), 0.1 - 1e-12);
    EXPECT_LE(std::abs(r - 1.0), 0.3 + 1e-12);
  }
}

TEST(InertiaIdentification, RecoversTheBaseParametersWithinTwoPercent) {
  // Every base parameter the log determines (standard error at most 0.5% of its value, so that 2%
  // is 4 standard errors) comes back within 2% of the truth's; every base parameter at all, weak
  // ones included, is off by less than 2% of the torque RMS in the torque it produces. The
  // dominant combinations (inertia about the PS axis, the first moments gravity sees, link 2's
  // mass moment) must be among the determined ones.
  const Scenario& s = TheScenario();
  const Eigen::VectorXd truth = s.id.Base(TrueParameters(s.plant));
  const Eigen::VectorXd cad = s.id.Base(s.id.theta_cad);
  const Eigen::VectorXd got = s.id.Base(s.id.theta);
  ASSERT_GT(s.id.rank, 0);
  const double tau_rms = std::sqrt(s.id.y.squaredNorm() / s.id.y.size());
  double worst = 0.0, worst_cad = 0.0, worst_torque = 0.0;
  int determined = 0;
  std::vector<std::string> determined_names;
  for (int j = 0; j < s.id.rank; ++j) {
    const BaseParameter& b = s.id.base[j];
    const double e = std::abs(got(j) - truth(j)) / std::abs(truth(j));
    const double e_cad = std::abs(cad(j) - truth(j)) / std::abs(truth(j));
    const double e_torque = std::abs(got(j) - truth(j)) * b.torque_rms / tau_rms;
    std::printf("[ inertia ] beta%-2d %-6s true %-11.5g identified %-11.5g (%6.3f%%, se %6.3f%%, "
                "torque %.3f%%)  CAD %-11.5g (%6.2f%%) = %s\n",
                j + 1, b.determined ? "" : "(weak)", truth(j), got(j), 100 * e,
                100 * b.std_error / std::abs(got(j)), 100 * e_torque, cad(j), 100 * e_cad,
                b.expression.c_str());
    worst_torque = std::max(worst_torque, e_torque);
    EXPECT_LT(e_torque, kBaseTolerance) << b.expression;
    if (!b.determined) continue;
    ++determined;
    determined_names.push_back(b.expression);
    worst = std::max(worst, e);
    worst_cad = std::max(worst_cad, e_cad);
    EXPECT_LT(e, kBaseTolerance) << b.expression;
  }
  std::printf("[ inertia ] %d of %d base parameters determined; worst error of those: identified "
              "%.3f%%, CAD %.2f%%; worst torque-equivalent error of all: %.3f%% of the torque rms\n",
              determined, s.id.rank, 100 * worst, 100 * worst_cad, 100 * worst_torque);
  for (const char* must : {"Iyy1 + Ixx2", "mcz1 + mcz2", "m2 + 20 mcx2"}) {
    EXPECT_NE(std::find(determined_names.begin(), determined_names.end(), must),
              determined_names.end())
        << must << " should be determined by the exciting log";
  }
  EXPECT_GT(worst_cad, 0.1);  // the test starts far from the truth
  EXPECT_TRUE(ValidateRobotModel(s.id.model).empty());
}

TEST(InertiaIdentification, ReducesTheValidationRmsOnAFreshLog) {
  // Paper Figure 5 on another exciting run (other phases, other noise): the identified model
  // predicts the motor torque better than the CAD model with its paper friction.
  const Scenario& s = TheScenario();
  const RecordedLog validation = testing::ExcitingLog(
      s.plant, 20.0, TrueFriction::kSimplifiedPlusViscous, testing::kTorqueNoise, 99);
  const ModelTorquePrediction cad = PredictMotorTorque(BuiltinWg2Model(), validation);
  const ModelTorquePrediction identified = PredictMotorTorque(s.id.model, validation);
  ASSERT_EQ(cad.forms[1].form, FrictionForm::kSimplified);
  for (int i = 0; i < 2; ++i) {
    const double before = cad.forms[1].errors[i].rms_error;
    const double after = identified.forms[1].errors[i].rms_error;
    std::printf("[ inertia ] validation joint %d: rms CAD %.5f N*m -> identified %.5f N*m (%.1f%% "
                "lower)\n",
                i + 1, before, after, 100 * (1 - after / before));
    // The floor is the validation's own: the recorded torque's noise and its differentiated ddq.
    EXPECT_LT(after, 0.75 * before);
  }
}

TEST(InertiaIdentification, LowersTheObserversInteractionErrorInAFigureSixRun) {
  // The observer on the perturbed robot tracking its sinusoid while the user pushes (steps), with
  // the same gains Y and, as its model, either the CAD one or the identified one.
  const Scenario& s = TheScenario();
  const double omega_max = 20.0;
  const RobotModel& cad = BuiltinWg2Model();
  const Certificate cert_cad = testing::SampledCertificate(cad, omega_max);
  const std::vector<double> t = {0, 2, 2.01, 4, 4.01, 7, 7.01, 9, 9.01, 11, 11.01, 14, 14.01, 16,
                                 16.01, 20};
  Eigen::MatrixXd v(2, t.size());
  v.row(0) << 0, 0, 0.3, 0.3, 0.3, 0.3, 0, 0, 0, 0, -0.3, -0.3, -0.3, -0.3, 0, 0;
  v.row(1) << 0, 0, 0, 0, 0.1, 0.1, 0.1, 0.1, -0.1, -0.1, -0.1, -0.1, 0, 0, 0, 0;
  auto run = [&](const RobotModel& observer_model) {
    const Certificate cert = testing::CertificateWithY(observer_model, cert_cad.Y, omega_max);
    NdoXd ndo(testing::NdoTestAccess::Gains(observer_model, cert));
    SimulatedRobotOptions o;
    o.duration = 20.0;
    o.profile = TorqueProfile(t, v);
    o.trajectory.kind = TrajectoryKind::kSinusoid;
    o.viscous = testing::kTrueViscous;
    o.torque_noise = testing::kTorqueNoise;
    SimulatedRobot robot(s.plant, cert.rate_hz, o);
    const ObserverRun r = RunObserver(&robot, &ndo);
    Eigen::MatrixXd truth(2, r.log.samples());
    truth.row(0) = r.log.extra.row(r.log.FindExtra("tau_int1"));
    truth.row(1) = r.log.extra.row(r.log.FindExtra("tau_int2"));
    return CompareToReference(r.estimates.tau_int_hat, truth);
  };
  const std::vector<JointError> with_cad = run(cad), with_identified = run(s.id.model);
  for (int i = 0; i < 2; ++i) {
    std::printf("[ inertia ] observer joint %d: tau_int rms error CAD %.5f N*m (%.2f%% of peak) "
                "-> identified %.5f N*m (%.2f%%)\n",
                i + 1, with_cad[i].rms_error, with_cad[i].percent_of_peak(),
                with_identified[i].rms_error, with_identified[i].percent_of_peak());
    EXPECT_LT(with_identified[i].rms_error, with_cad[i].rms_error);
  }
}

// ---- bad logs -----------------------------------------------------------------------------------

RecordedLog Short(const RecordedLog& log, int samples) {
  RecordedLog out = log;
  out.t.resize(samples);
  out.lines.resize(samples);
  out.q.conservativeResize(Eigen::NoChange, samples);
  out.dq.conservativeResize(Eigen::NoChange, samples);
  out.tau.conservativeResize(Eigen::NoChange, samples);
  out.extra.conservativeResize(Eigen::NoChange, samples);
  return out;
}

void ExpectRefusal(const RecordedLog& log, const std::string& field, const std::string& words,
                   int line = -1) {
  try {
    IdentifyInertia(BuiltinWg2Model(), log);
    ADD_FAILURE() << "expected InputError containing '" << words << "'";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), log.source) << e.what();
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    if (line >= 0) {
      EXPECT_EQ(e.line(), line) << e.what();
    }
  }
}

// A good exciting log, with file lines as a CSV would have them (header on line 1).
const RecordedLog& BadLogBase() {
  static const RecordedLog log = [] {
    RecordedLog l = testing::ExcitingLog(BuiltinWg2Model(), 8.0, TrueFriction::kSimplified, 0.0, 5);
    l.source = "bad.csv";
    l.lines.resize(l.t.size());
    for (size_t k = 0; k < l.lines.size(); ++k) l.lines[k] = static_cast<int>(k) + 2;
    return l;
  }();
  return log;
}

TEST(InertiaIdentificationBadLogs, TheBaseLogIsAccepted) {
  EXPECT_NO_THROW(IdentifyInertia(BuiltinWg2Model(), BadLogBase()));
}

TEST(InertiaIdentificationBadLogs, TooShort) {
  ExpectRefusal(Short(BadLogBase(), 300), "", "log too short for inertia identification");
}

TEST(InertiaIdentificationBadLogs, NoMotion) {
  RecordedLog log = BadLogBase();
  for (int k = 0; k < log.samples(); ++k) log.q.col(k) = log.q.col(0), log.dq.col(k).setZero();
  ExpectRefusal(log, "q1", "joint 1 does not move enough");
}

TEST(InertiaIdentificationBadLogs, OneJointOnlyWhenBothAreNeeded) {
  RecordedLog log = BadLogBase();
  for (int k = 0; k < log.samples(); ++k) log.q(1, k) = log.q(1, 0), log.dq(1, k) = 0.0;
  ExpectRefusal(log, "q2", "joint 2 does not move enough");
}

TEST(InertiaIdentificationBadLogs, NaNNamesItsLine) {
  RecordedLog log = BadLogBase();
  log.tau(1, 1234) = std::nan("");
  ExpectRefusal(log, "tau2", "non-finite value", 1236);
}

TEST(InertiaIdentificationBadLogs, UnsortedTime) {
  RecordedLog log = BadLogBase();
  std::swap(log.t[500], log.t[501]);
  ExpectRefusal(log, "t", "times must increase strictly", 503);
}

}  // namespace
}  // namespace wg2
