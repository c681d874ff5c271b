// The model-file update: identified values go into the file in place, every other byte (comments,
// other fields, layout) stays, and the result reloads through the loader to the identified model.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "design/identification/model_update.h"
#include "observer/io/atomic_file.h"
#include "observer/io/builtin_models.h"
#include "observer/io/input_error.h"
#include "observer/io/model_yaml.h"

namespace wg2 {
namespace {

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

// Lines of `after` that are not in `before`: its length minus the longest common subsequence of
// lines (a replaced line counts once, an inserted line once).
int ChangedLines(const std::string& before, const std::string& after) {
  const std::vector<std::string> a = Lines(before), b = Lines(after);
  std::vector<std::vector<int>> lcs(a.size() + 1, std::vector<int>(b.size() + 1, 0));
  for (size_t i = 1; i <= a.size(); ++i) {
    for (size_t j = 1; j <= b.size(); ++j) {
      lcs[i][j] = a[i - 1] == b[j - 1] ? lcs[i - 1][j - 1] + 1 : std::max(lcs[i - 1][j], lcs[i][j - 1]);
    }
  }
  return static_cast<int>(b.size()) - lcs[a.size()][b.size()];
}

TEST(ModelUpdate, FrictionIsRewrittenInPlaceAndEverythingElseIsKept) {
  const std::string text(kBuiltinWg2ModelYaml);
  RobotModel updated = ParseRobotModelYaml(text, "wg2.yaml");
  PiecewiseLinearFriction& f = updated.joints[0].friction.original;
  f.slopes = {-0.00421, 0.0481, 0.0519, -0.0037};
  f.intercepts = {-0.12705, -0.100978, 0.110069, 0.138307};
  ModelFields fields;
  fields.joints.resize(2);
  fields.joints[0].original = true;
  const std::string out = UpdateModelText(text, "wg2.yaml", updated, fields);
  // Two lines change (slopes, intercepts; breakpoints are rewritten to the same text).
  EXPECT_EQ(ChangedLines(text, out), 2) << out;
  EXPECT_NE(out.find("slopes:      [-0.00421, 0.0481, 0.0519, -0.0037]"), std::string::npos) << out;
  EXPECT_NE(out.find("original:                             # paper eq 10"), std::string::npos);
  EXPECT_NE(out.find("# 1161 kg*cm^2"), std::string::npos);
  const RobotModel reloaded = ParseRobotModelYaml(out, "updated");
  EXPECT_EQ(RobotModelToYaml(reloaded), RobotModelToYaml(updated));
}

TEST(ModelUpdate, SmoothFrictionIsInsertedWhereTheFileHasNone) {
  const std::string text(kBuiltinWg2ModelYaml);
  RobotModel updated = ParseRobotModelYaml(text, "wg2.yaml");
  for (JointSpec& j : updated.joints) {
    j.friction.has_smooth = true;
    j.friction.smooth = {0.11, 0.15, 0.08, 0.02, 0.01};
  }
  updated.friction_form = FrictionForm::kSmooth;
  ModelFields fields;
  fields.joints.resize(2);
  fields.joints[0].smooth = fields.joints[1].smooth = true;
  fields.friction_form = true;
  const std::string out = UpdateModelText(text, "wg2.yaml", updated, fields);
  EXPECT_EQ(ChangedLines(text, out), 3) << out;  // two inserted, the form replaced
  EXPECT_NE(out.find("  form: smooth" + std::string(9, ' ') + "# paper eqs 12-13"),
            std::string::npos)
      << out;  // the comment keeps its column
  EXPECT_NE(out.find("      smooth: {coulomb: 0.11, stiction: 0.15, stribeck_velocity: 0.08, "
                     "smoothing_velocity: 0.02, viscous: 0.01}"),
            std::string::npos)
      << out;
  const RobotModel reloaded = ParseRobotModelYaml(out, "updated");
  EXPECT_EQ(RobotModelToYaml(reloaded), RobotModelToYaml(updated));
  // And once there, a second update rewrites it in place.
  updated.joints[1].friction.smooth.viscous = 0.02;
  const std::string again = UpdateModelText(out, "updated", updated, fields);
  EXPECT_EQ(ChangedLines(out, again), 1) << again;
  EXPECT_EQ(RobotModelToYaml(ParseRobotModelYaml(again, "again")), RobotModelToYaml(updated));
}

TEST(ModelUpdate, ArmatureIsInsertedThenRewrittenInPlace) {
  const std::string text(kBuiltinWg2ModelYaml);
  RobotModel updated = ParseRobotModelYaml(text, "wg2.yaml");
  updated.joints[1].armature = 0.00215;
  ModelFields fields;
  fields.joints.resize(2);
  fields.joints[1].armature = true;
  const std::string inserted = UpdateModelText(text, "wg2.yaml", updated, fields);
  EXPECT_EQ(ChangedLines(text, inserted), 1) << inserted;
  EXPECT_NE(inserted.find("\n    armature: 0.00215\n"), std::string::npos) << inserted;
  EXPECT_EQ(RobotModelToYaml(ParseRobotModelYaml(inserted, "updated")), RobotModelToYaml(updated));
  // A second identification finds the key and rewrites its value only.
  updated.joints[1].armature = 0.0021;
  const std::string rewritten = UpdateModelText(inserted, "wg2.yaml", updated, fields);
  EXPECT_EQ(ChangedLines(inserted, rewritten), 1);
  EXPECT_NE(rewritten.find("\n    armature: 0.0021\n"), std::string::npos) << rewritten;
}

TEST(ModelUpdate, LinkParametersKeepTheirComments) {
  const std::string text(kBuiltinWg2ModelYaml);
  RobotModel updated = ParseRobotModelYaml(text, "wg2.yaml");
  LinkInertia& l = updated.joints[1].link;
  l.mass = 0.25;
  l.com = {-0.05, -0.004, 0.055};
  l.ixx = 0.001;
  ModelFields fields;
  fields.joints.resize(2);
  fields.joints[1].link = true;
  const std::string out = UpdateModelText(text, "wg2.yaml", updated, fields);
  EXPECT_EQ(ChangedLines(text, out), 3) << out;
  EXPECT_NE(out.find("      mass: 0.25" + std::string(28, ' ') + "# 0.216 kg"), std::string::npos) << out;
  EXPECT_EQ(RobotModelToYaml(ParseRobotModelYaml(out, "updated")), RobotModelToYaml(updated));
}

TEST(ModelUpdate, AJointWithoutFrictionGetsAFrictionBlock) {
  std::string text(kBuiltinWg2ModelYaml);
  // Drop joint 2's friction block (the file's last lines).
  text = text.substr(0, text.rfind("    friction:\n")) + "\n# end of file\n";
  RobotModel updated = ParseRobotModelYaml(text, "short.yaml");
  updated.joints[1].friction.original = {{0.0}, {-0.0065, -0.0077}, {-0.0776, 0.0527}};
  ModelFields fields;
  fields.joints.resize(2);
  fields.joints[1].original = true;
  const std::string out = UpdateModelText(text, "short.yaml", updated, fields);
  EXPECT_NE(out.find("    friction:\n      original: {breakpoints: [0], slopes: [-0.0065, -0.0077], "
                     "intercepts: [-0.0776, 0.0527]}\n"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("\n# end of file\n"), std::string::npos);
  EXPECT_EQ(RobotModelToYaml(ParseRobotModelYaml(out, "updated")), RobotModelToYaml(updated));
}

TEST(ModelUpdate, BlockStyleSequenceIsAClearError) {
  std::string text(kBuiltinWg2ModelYaml);
  const std::string flow = "slopes:      [-0.0065, -0.0077]";
  const size_t at = text.find(flow);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, flow.size(), "slopes:\n          - -0.0065\n          - -0.0077");
  RobotModel updated = ParseRobotModelYaml(text, "block.yaml");
  updated.joints[1].friction.original.slopes = {-0.006, -0.007};
  ModelFields fields;
  fields.joints.resize(2);
  fields.joints[1].original = true;
  try {
    UpdateModelText(text, "block.yaml", updated, fields);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "block.yaml");
    EXPECT_EQ(e.field(), "joints[1].friction.original.slopes");
    EXPECT_GT(e.line(), 0);
    EXPECT_NE(e.reason().find("block style"), std::string::npos) << e.what();
  }
}

TEST(ModelUpdate, FileIsReplacedAtomicallyAndReloads) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "wg2_model_update_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "wg2.yaml").string();
  WriteFileAtomically(path, kBuiltinWg2ModelYaml);
  RobotModel updated = LoadRobotModelFile(path);
  updated.joints[0].friction.simplified.slopes[2] = 1.2;
  ModelFields fields;
  fields.joints.resize(2);
  fields.joints[0].simplified = true;
  UpdateModelFile(path, updated, fields);
  EXPECT_EQ(LoadRobotModelFile(path).joints[0].friction.simplified.slopes[2], 1.2);
  // A bad update (a non-physical value) leaves the file as it was.
  RobotModel bad = updated;
  bad.joints[1].link.mass = -1.0;
  ModelFields link;
  link.joints.resize(2);
  link.joints[1].link = true;
  const std::string before = ReadTextFile(path);
  EXPECT_THROW(UpdateModelFile(path, bad, link), InputError);
  EXPECT_EQ(ReadTextFile(path), before);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace wg2
