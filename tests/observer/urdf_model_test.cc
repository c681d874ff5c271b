// The URDF importer (observer/io/urdf_model.h, docs/conventions.md section 1b): dynamics of URDF chains
// against KDL chains that the test builds from urdfdom itself (tests/testing/kdl_oracle.h), fixed
// joints at base, middle and tip and on a side branch, the defaults, the YAML wrapper and the refusals.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <regex>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "observer/dynamics.h"
#include "observer/io/input_error.h"
#include "observer/io/model_hash.h"
#include "observer/io/model_yaml.h"
#include "observer/io/urdf_model.h"
#include "tests/testing/kdl_oracle.h"
#include "tests/testing/test_models.h"

namespace wg2 {
namespace urdf_model_test {  // named: the unity build joins this file with the other io tests
namespace {

std::string Inertial(const char* xyz, const char* rpy, double mass, const char* inertia) {
  return std::string("<inertial><origin xyz=\"") + xyz + "\" rpy=\"" + rpy + "\"/><mass value=\"" +
         std::to_string(mass) + "\"/><inertia " + inertia + "/></inertial>";
}

// A 4-DOF chain with everything the importer must get right: a fixed, tilted mount at the base (its
// link's mass does not move), rpy origins, an axis -y, a fixed joint between moving ones whose link
// has mass, an oblique prismatic axis with negative z, a continuous joint about x, inertial origins
// with rpy and products of inertia, and a fixed tool with mass at the tip. `side_branch` adds a fixed
// camera with mass on the second body, off the path to the tool.
std::string TestArmUrdf(bool side_branch = false) {
  std::string xml = R"(<?xml version="1.0"?>
<robot name="test_arm">
  <link name="world"/>
  <joint name="mount" type="fixed">
    <parent link="world"/><child link="base_plate"/>
    <origin xyz="0.1 0 0.05" rpy="0.2 -0.1 0.4"/>
  </joint>
  <link name="base_plate">)" +
                    Inertial("0 0 0.02", "0 0 0", 5.0, R"(ixx="0.05" iyy="0.05" izz="0.08" ixy="0" ixz="0" iyz="0")") +
                    R"(</link>
  <joint name="shoulder" type="revolute">
    <parent link="base_plate"/><child link="upper"/>
    <origin xyz="0 0 0.1" rpy="0 0 0.3"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" velocity="2" effort="50"/>
    <dynamics damping="0.1" friction="0.2"/>
  </joint>
  <link name="upper">)" +
                    Inertial("0.02 0.01 0.15", "0.3 0.2 0.1", 2.0,
                             R"(ixx="0.03" iyy="0.025" izz="0.012" ixy="0.001" ixz="-0.002" iyz="0.0015")") +
                    R"(</link>
  <joint name="elbow" type="revolute">
    <parent link="upper"/><child link="fore"/>
    <origin xyz="0 0.05 0.3" rpy="1.5707963267948966 0 0"/><axis xyz="0 -1 0"/>
    <limit lower="-2.5" upper="2.5" velocity="2.5" effort="30"/>
  </joint>
  <link name="fore">)" +
                    Inertial("0.12 0 0.01", "0 0 0.2", 1.2,
                             R"(ixx="0.002" iyy="0.02" izz="0.021" ixy="0" ixz="0.0003" iyz="0")") +
                    R"(</link>
  <joint name="fore_sensor_mount" type="fixed">
    <parent link="fore"/><child link="fore_sensor"/>
    <origin xyz="0.25 0 0" rpy="0 0.3 0"/>
  </joint>
  <link name="fore_sensor">)" +
                    Inertial("0 0.01 0", "0.5 0 0", 0.3, R"(ixx="0.0002" iyy="0.0003" izz="0.0004" ixy="0" ixz="0" iyz="0")") +
                    R"(</link>
  <joint name="slide" type="prismatic">
    <parent link="fore_sensor"/><child link="slider"/>
    <origin xyz="0.05 0 0" rpy="0 0 0.2"/><axis xyz="0.6 0 -0.8"/>
    <limit lower="-0.05" upper="0.1" velocity="0.5" effort="100"/>
  </joint>
  <link name="slider">)" +
                    Inertial("0 0 0.03", "0 0 0", 0.6, R"(ixx="0.001" iyy="0.0012" izz="0.0008" ixy="0.0001" ixz="0" iyz="0")") +
                    R"(</link>
  <joint name="wrist" type="continuous">
    <parent link="slider"/><child link="hand"/>
    <origin xyz="0 0 0.04" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/>
    <limit velocity="3" effort="10"/>
  </joint>
  <link name="hand">)" +
                    Inertial("0.03 0 0", "0 0.4 0", 0.4, R"(ixx="0.0004" iyy="0.0006" izz="0.0005" ixy="0" ixz="0.00005" iyz="0")") +
                    R"(</link>
  <joint name="tool_mount" type="fixed">
    <parent link="hand"/><child link="tool0"/>
    <origin xyz="0.08 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
  <link name="tool0">)" +
                    Inertial("0 0 0.02", "0 0 0", 0.25, R"(ixx="0.0001" iyy="0.0001" izz="0.00005" ixy="0" ixz="0" iyz="0")") +
                    "</link>\n";
  if (side_branch) {
    xml += R"(  <joint name="camera_mount" type="fixed">
    <parent link="fore"/><child link="camera"/>
    <origin xyz="0.1 0.04 0.02" rpy="0.3 0 -0.2"/>
  </joint>
  <link name="camera">)" +
           Inertial("0.01 0 0", "0 0 0.5", 0.35, R"(ixx="0.0003" iyy="0.0002" izz="0.00025" ixy="0" ixz="0" iyz="0")") +
           "</link>\n";
  }
  return xml + "</robot>\n";
}

RobotModel LoadUrdf(const std::string& xml, const UrdfChainSelection& selection = {}) {
  UrdfChain chain = ReadUrdfChain(xml, "test.urdf", selection);
  ValidateUrdfChain(chain, "test.urdf");
  return chain.model;
}

struct Evaluated {
  Eigen::MatrixXd M, Mdot;
  Eigen::VectorXd C_dq, G;
};

Evaluated Evaluate(const RobotModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& dq) {
  const ChainXd chain = MakeChain<double, Eigen::Dynamic>(model);
  DynamicsData<double, Eigen::Dynamic> data(chain.dof());
  ComputeDynamics(chain, q, dq, &data);
  return {data.M, data.Mdot, data.C_dq, data.G};
}

double Relative(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

TEST(UrdfImport, DynamicsMatchKdlBuiltFromUrdfdomAtRandomStates) {
  const std::string xml = TestArmUrdf();
  const RobotModel model = LoadUrdf(xml);
  ASSERT_EQ(model.dof(), 4);
  testing::KdlOracle kdl(xml, "tool0", Eigen::Vector3d(0.0, 0.0, -9.81));
  ASSERT_EQ(kdl.dof(), 4);
  double worst_m = 0.0, worst_c = 0.0, worst_g = 0.0, worst_mdot = 0.0;
  for (const testing::JointState& state : testing::RandomStates(model, 40, 1.0, 7)) {
    const Evaluated ours = Evaluate(model, state.q, state.dq);
    const testing::KdlDynamics theirs = kdl.Evaluate(state.q, state.dq);
    worst_m = std::max(worst_m, Relative(ours.M, theirs.M));
    worst_c = std::max(worst_c, Relative(ours.C_dq, theirs.C_dq));
    worst_g = std::max(worst_g, Relative(ours.G, theirs.G));
    // dM/dt against a central difference along dq.
    const double h = 1e-6;
    const Eigen::MatrixXd difference =
        (kdl.Evaluate(state.q + h * state.dq, state.dq).M - kdl.Evaluate(state.q - h * state.dq, state.dq).M) /
        (2 * h);
    worst_mdot = std::max(worst_mdot, Relative(ours.Mdot, difference));
  }
  EXPECT_LE(worst_m, 1e-12);
  EXPECT_LE(worst_c, 1e-12);
  EXPECT_LE(worst_g, 1e-12);
  EXPECT_LE(worst_mdot, 1e-7);
}

// A fixed side branch adds its link to the body it hangs from. M and G are linear in the masses, so the
// arm with the camera is the arm without it plus the camera alone, which KDL gives on the chain from
// the root to the camera (shoulder, elbow, then the fixed camera_mount).
TEST(UrdfImport, FixedSideBranchAddsItsMassToItsBody) {
  const RobotModel with_camera = LoadUrdf(TestArmUrdf(true));
  const RobotModel without = LoadUrdf(TestArmUrdf(false));
  const std::string xml = TestArmUrdf(true);
  testing::KdlOracle to_camera(xml, "camera", Eigen::Vector3d(0.0, 0.0, -9.81));
  testing::KdlOracle to_fore(xml, "fore", Eigen::Vector3d(0.0, 0.0, -9.81));
  ASSERT_EQ(to_camera.dof(), 2);
  double worst = 0.0;
  for (const testing::JointState& state : testing::RandomStates(without, 20, 1.0, 3)) {
    const Evaluated a = Evaluate(with_camera, state.q, state.dq);
    const Evaluated b = Evaluate(without, state.q, state.dq);
    const Eigen::VectorXd q2 = state.q.head(2), dq2 = state.dq.head(2);
    // KDL's chain to the camera holds upper, fore and camera; the one to fore takes upper and fore off.
    const Eigen::MatrixXd camera_M = to_camera.Evaluate(q2, dq2).M - to_fore.Evaluate(q2, dq2).M;
    const Eigen::VectorXd camera_G = to_camera.Evaluate(q2, dq2).G - to_fore.Evaluate(q2, dq2).G;
    Eigen::MatrixXd expected_M = b.M;
    expected_M.topLeftCorner(2, 2) += camera_M;
    Eigen::VectorXd expected_G = b.G;
    expected_G.head(2) += camera_G;
    worst = std::max({worst, Relative(a.M, expected_M), Relative(a.G, expected_G)});
    EXPECT_GT((a.M - b.M).cwiseAbs().maxCoeff(), 1e-4) << "the camera must change M";
  }
  EXPECT_LE(worst, 1e-12);
}

TEST(UrdfImport, ReadsTheDefaults) {
  const RobotModel model = LoadUrdf(TestArmUrdf());
  EXPECT_EQ(model.name, "test_arm");
  EXPECT_EQ(model.rate_hz, 1000.0);
  EXPECT_EQ(model.gravity, (std::array<double, 3>{0.0, 0.0, -9.81}));
  EXPECT_EQ(model.friction_form, FrictionForm::kSmooth);
  const JointSpec& shoulder = model.joints[0];
  EXPECT_EQ(shoulder.q_min, -2.0);
  EXPECT_EQ(shoulder.q_max, 2.0);
  EXPECT_EQ(shoulder.dq_max, 2.0);
  EXPECT_EQ(shoulder.torque_limit, 50.0);
  EXPECT_EQ(shoulder.armature, 0.0);
  EXPECT_EQ(shoulder.friction.smooth.coulomb, 0.2);
  EXPECT_EQ(shoulder.friction.smooth.viscous, 0.1);
  EXPECT_EQ(shoulder.friction.original.intercepts, (std::vector<double>{-0.2, 0.2}));
  EXPECT_EQ(model.joints[2].type, JointType::kPrismatic);
  const JointSpec& wrist = model.joints[3];
  EXPECT_EQ(wrist.type, JointType::kRevolute);
  EXPECT_DOUBLE_EQ(wrist.q_min, -M_PI);
  EXPECT_DOUBLE_EQ(wrist.q_max, M_PI);
  // The axis is kept unit and in the joint frame: the prismatic one as written, normalized.
  EXPECT_DOUBLE_EQ(model.joints[2].placement->axis[0], 0.6);
  EXPECT_DOUBLE_EQ(model.joints[2].placement->axis[2], -0.8);
  // Fixed joints merged: the tool's mass is in the hand's body, the sensor's in the forearm's.
  EXPECT_DOUBLE_EQ(model.joints[3].link.mass, 0.65);
  EXPECT_DOUBLE_EQ(model.joints[1].link.mass, 1.5);
}

TEST(UrdfImport, TheModelIdentityCoversTheUrdfContent) {
  const std::string xml = TestArmUrdf();
  const std::string heavier = std::regex_replace(xml, std::regex("mass value=\"0.600000\""), "mass value=\"0.600001\"");
  ASSERT_NE(heavier, xml);
  EXPECT_EQ(ModelSha256(LoadUrdf(xml)), ModelSha256(LoadUrdf(xml)));
  EXPECT_NE(ModelSha256(LoadUrdf(xml)), ModelSha256(LoadUrdf(heavier)));
}

// Refusals name the element. Each replaces one piece of the valid arm.
void ExpectRefused(const std::string& xml, const std::string& field_part, const std::string& reason_part,
                   const UrdfChainSelection& selection = {}) {
  try {
    LoadUrdf(xml, selection);
    ADD_FAILURE() << "accepted; expected a refusal naming " << field_part;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(field_part), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(reason_part), std::string::npos) << e.what();
  }
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(UrdfImport, RefusesBadUrdfsNamingTheElement) {
  const std::string xml = TestArmUrdf();
  ExpectRefused("<robot name='x'><link name='a'/>", "", "not a valid URDF");
  // Two branches with moving joints and no tip.
  ExpectRefused(Replace(xml, "</robot>", R"(<joint name="finger" type="revolute"><parent link="fore"/>
    <child link="finger_link"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
    <link name="finger_link"/></robot>)"),
                "link 'fore'", "branches into joints");
  ExpectRefused(Replace(xml, R"(<link name="slider">)" + Inertial("0 0 0.03", "0 0 0", 0.6,
                                                                   R"(ixx="0.001" iyy="0.0012" izz="0.0008" ixy="0.0001" ixz="0" iyz="0")") +
                                 "</link>",
                        R"(<link name="slider"/>)"),
                "link 'slider'", "has no <inertial>");
  // Izz > Ixx + Iyy: no body has it.
  ExpectRefused(Replace(xml, R"(ixx="0.002" iyy="0.02" izz="0.021")", R"(ixx="0.002" iyy="0.02" izz="0.03")"),
                "link 'fore' <inertial>", "triangle");
  ExpectRefused(Replace(xml, R"(name="elbow" type="revolute")", R"(name="elbow" type="floating")"), "joint 'elbow'",
                "is floating");
  ExpectRefused(Replace(xml, R"(name="elbow" type="revolute")", R"(name="elbow" type="planar")"), "joint 'elbow'",
                "is planar");
  ExpectRefused(Replace(xml, R"(<limit velocity="3" effort="10"/>)", ""), "joint 'wrist' <limit velocity>",
                "must be positive");
  ExpectRefused(Replace(xml, R"(mass value="1.200000")", R"(mass value="-1.200000")"), "link 'fore' <inertial>.mass",
                "positive");
  // A joint whose parent is its own child (the URDF fuzzer's find: urdfdom leaves the loop out of the
  // tree, and the chain would have dropped it silently).
  ExpectRefused(Replace(xml, "</robot>", R"(<joint name="loop" type="fixed"><parent link="island"/>
    <child link="island"/></joint><link name="island"/></robot>)"),
                "joint 'loop'", "makes a loop: link 'island' is its own ancestor");
  ExpectRefused(Replace(xml, "</robot>", R"(<joint name="back" type="fixed"><parent link="hand"/>
    <child link="upper"/></joint></robot>)"),
                "link 'upper'", "is the child of joints 'shoulder' and 'back'");
  ExpectRefused(xml, "tip", "no link 'hand2'", {"", "hand2"});
  ExpectRefused(xml, "base", "no link 'plate'", {"plate", ""});
  ExpectRefused(xml, "tip", "is not below the base link 'hand'", {"hand", "upper"});
}

// With a tip, what hangs off the chain merges rigidly with its joints at 0: the wrist and its hand and
// tool below the tip `slider`, and a finger on the forearm.
TEST(UrdfImport, BaseAndTipSelectAPartOfTheChain) {
  const std::string xml = Replace(TestArmUrdf(), "</robot>", R"(<joint name="finger" type="revolute">
    <parent link="fore"/><child link="finger_link"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
    <link name="finger_link"><inertial><mass value="0.1"/>
    <inertia ixx="0.0001" iyy="0.0001" izz="0.0001" ixy="0" ixz="0" iyz="0"/></inertial></link></robot>)");
  const RobotModel model = LoadUrdf(xml, {"upper", "slider"});
  ASSERT_EQ(model.dof(), 2);
  EXPECT_EQ(model.joints[0].name, "elbow");
  EXPECT_EQ(model.joints[1].name, "slide");
  EXPECT_DOUBLE_EQ(model.joints[0].link.mass, 1.6);  // fore, its sensor, the finger
  EXPECT_DOUBLE_EQ(model.joints[1].link.mass, 1.25);  // slider, hand, tool
}

class UrdfWrapper : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("wg2_urdf_wrapper_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_ / "robots");
    std::ofstream(dir_ / "robots" / "arm.urdf") << TestArmUrdf();
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Write(const std::string& yaml) {
    const std::filesystem::path path = dir_ / "arm.yaml";
    std::ofstream(path) << yaml;
    return path.string();
  }
  std::filesystem::path dir_;
};

TEST_F(UrdfWrapper, OverridesTheDefaultsAndLoadsBesideItself) {
  const std::string path = Write(R"(format: wg2-robot-model/1
urdf: robots/arm.urdf
tip: hand
name: arm_on_a_table
rate_hz: 500
gravity: [0, 0, -9.8]
friction: {form: original}
joints:
  shoulder: {position_limits: [-1, 1], velocity_limit: 1.5, armature: 0.2}
  wrist: {torque_limit: 5}
)");
  const RobotModel model = LoadRobotModelFile(path);
  EXPECT_EQ(model.name, "arm_on_a_table");
  EXPECT_EQ(model.rate_hz, 500.0);
  EXPECT_EQ(model.gravity[2], -9.8);
  EXPECT_EQ(model.friction_form, FrictionForm::kOriginal);
  EXPECT_EQ(model.joints[0].q_min, -1.0);
  EXPECT_EQ(model.joints[0].dq_max, 1.5);
  EXPECT_EQ(model.joints[0].armature, 0.2);
  EXPECT_EQ(model.joints[3].torque_limit, 5.0);
  // The tool below the tip `hand` is still carried by the last body.
  EXPECT_DOUBLE_EQ(model.joints[3].link.mass, 0.65);
  // The armature reaches M's diagonal.
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(4);
  RobotModel no_armature = model;
  no_armature.joints[0].armature = 0.0;
  EXPECT_NEAR(Evaluate(model, zero, zero).M(0, 0) - Evaluate(no_armature, zero, zero).M(0, 0), 0.2, 1e-15);
}

TEST_F(UrdfWrapper, RefusesAtTheWrappersLineWhatTheWrapperGave) {
  const std::string head = "format: wg2-robot-model/1\n";
  const std::vector<std::pair<std::string, std::string>> refusals = {  // wrapper text, message part
      {head + "urdf: robots/arm.urdf\njoints:\n  elbow:\n    velocity_limit: -2\n",
       "arm.yaml:5: joints.elbow.velocity_limit: must be positive"},
      {head + "urdf: robots/arm.urdf\njoints:\n  knee: {armature: 1}\n",
       "no moving joint 'knee' in the chain (shoulder, elbow, slide, wrist)"},
      {head + "urdf: robots/arm.urdf\ntip: nowhere\n", "arm.yaml:3: tip: no link 'nowhere'"},
      // Found by the fuzz run: an empty path named no file (it was opened as the wrapper's directory).
      {head + "urdf: \"\"\n", "arm.yaml:2: urdf: must name the URDF file (it is empty)"},
      // Also from the fuzz run: a NUL cut the path short where open(2) and the message read it.
      {head + "urdf: \"robots/arm.urdf" + '\0' + "x\"\n", "arm.yaml:2: urdf: contains a NUL character"},
  };
  for (const auto& [text, message] : refusals) {
    try {
      LoadRobotModelFile(Write(text));
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  }
}

// examples/ur5e/ur5e.urdf against KDL from urdfdom, and against UR's DH table typed in here (DH rows,
// COMs in DH frame {i}, the tensors in its axes): the URDF's placed joints and the DH rows give one
// robot, through the two placements of the one dynamics.
RobotModel Ur5eFromDhTable() {
  const double d[6] = {0.1625, 0.0, 0.0, 0.1333, 0.0997, 0.0996};
  const double a[6] = {0.0, -0.425, -0.3922, 0.0, 0.0, 0.0};
  const double alpha[6] = {M_PI / 2, 0.0, 0.0, M_PI / 2, -M_PI / 2, 0.0};
  const double mass[6] = {3.761, 8.058, 2.846, 1.37, 1.3, 0.365};
  const double com[6][3] = {{0, -0.02561, 0.00193}, {0.2125, 0, 0.11336}, {0.15, 0.0, 0.0265},
                            {0, -0.0018, 0.01634}, {0, 0.0018, 0.01634}, {0, 0, -0.001159}};
  const double tensor[6][6] = {  // xx yy zz xy yz xz
      {0.00700210, 0.00648091, 0.00657286, 0.00000073, 0.00049994, -0.00001053},
      {0.01505885, 0.33388086, 0.33247207, -0.00005400, -0.00000181, 0.00000563},
      {0.00399632, 0.07879254, 0.07848510, -0.00001365, -0.00000660, 0.00137272},
      {0.00165491, 0.00135962, 0.00126279, -0.00000282, 0.00010157, -0.00000438},
      {0.00135617, 0.00127827, 0.00096614, -0.00000274, -0.00005048, 0.00000444},
      {0.00018694, 0.00018908, 0.00025756, 0.00000006, -0.00000092, -0.00000017}};
  RobotModel model;
  model.name = "ur5e_dh";
  model.gravity = {0.0, 0.0, -9.81};
  for (int i = 0; i < 6; ++i) {
    JointSpec joint;
    joint.name = "j" + std::to_string(i + 1);
    joint.dh = {a[i], alpha[i], d[i], 0.0};
    joint.q_min = -M_PI;
    joint.q_max = M_PI;
    joint.dq_max = M_PI;
    joint.torque_limit = 100.0;
    joint.link.mass = mass[i];
    joint.link.com = {com[i][0], com[i][1], com[i][2]};
    joint.link.ixx = tensor[i][0], joint.link.iyy = tensor[i][1], joint.link.izz = tensor[i][2];
    joint.link.ixy = tensor[i][3], joint.link.iyz = tensor[i][4], joint.link.ixz = tensor[i][5];
    joint.friction.original = joint.friction.simplified = {{}, {0.0}, {0.0}};
    model.joints.push_back(joint);
  }
  return model;
}

TEST(UrdfImport, Ur5eExampleMatchesKdlAndUrsDhTable) {
  const std::string path = std::string(WG2_SOURCE_DIR) + "/examples/ur5e/ur5e.urdf";
  const RobotModel model = LoadRobotModelFile(path);
  ASSERT_EQ(model.dof(), 6);
  std::ifstream file(path);
  const std::string xml((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  testing::KdlOracle kdl(xml, "tool0", Eigen::Vector3d(0.0, 0.0, -9.81));
  const RobotModel dh = Ur5eFromDhTable();
  double worst_kdl = 0.0, worst_dh = 0.0;
  for (const testing::JointState& state : testing::RandomStates(dh, 30, 1.0, 11)) {
    const Evaluated ours = Evaluate(model, state.q, state.dq);
    const testing::KdlDynamics theirs = kdl.Evaluate(state.q, state.dq);
    const Evaluated table = Evaluate(dh, state.q, state.dq);
    worst_kdl = std::max({worst_kdl, Relative(ours.M, theirs.M), Relative(ours.C_dq, theirs.C_dq),
                          Relative(ours.G, theirs.G)});
    // The base's half turn about z turns gravity's frame only about z: G, M and C dq are those of the
    // DH table (its base frame is base_link_inertia's).
    worst_dh = std::max({worst_dh, Relative(ours.M, table.M), Relative(ours.C_dq, table.C_dq),
                         Relative(ours.G, table.G), Relative(ours.Mdot, table.Mdot)});
  }
  EXPECT_LE(worst_kdl, 1e-12);
  EXPECT_LE(worst_dh, 1e-12);
}

TEST(PlacedJointsYaml, RoundTripsAndRefusesAMixedPlacement) {
  const RobotModel model = testing::PlacedFiveDofArm();
  ASSERT_TRUE(ValidateRobotModel(model).empty());
  const RobotModel back = ParseRobotModelYaml(RobotModelToYaml(model), "round trip");
  EXPECT_EQ(ModelSha256(back), ModelSha256(model));
  const std::string yaml = RobotModelToYaml(model);
  const std::string both = std::regex_replace(yaml, std::regex("(\n *)axis: \\[0, 0, 1\\]"), "$1axis: [0, 0, 1]$1dh: {a: 0, alpha: 0, d: 0, theta: 0}",
                                              std::regex_constants::format_first_only);
  ASSERT_NE(both, yaml);
  EXPECT_THROW(ParseRobotModelYaml(both, "both"), InputError);
  const std::string skewed = std::regex_replace(yaml, std::regex("axis: \\[0, 0, 1\\]"), "axis: [0, 0, 1.1]",
                                                std::regex_constants::format_first_only);
  try {
    ParseRobotModelYaml(skewed, "skewed");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("joints[0].axis: must be a unit vector"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace urdf_model_test
}  // namespace wg2
