// The model's identity: SHA-256 of a canonical text that follows the values, not the file's spelling.
#include "observer/io/model_hash.h"

#include <gtest/gtest.h>

#include <functional>
#include <set>
#include <string>

#include "observer/io/builtin_models.h"
#include "observer/io/model_yaml.h"

namespace wg2 {
namespace {

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(Sha256Hex, MatchesTheFips180Vectors) {
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST(ModelSha256, IgnoresCommentsLayoutKeyOrderAndNumberSpelling) {
  const std::string text(kBuiltinWg2ModelYaml);
  const std::string reference = ModelSha256(BuiltinWg2Model());
  const std::string respelled =
      Replace(Replace(Replace(text, "# Paper Table 2, second link.", "# another comment"),
                      "theta: -pi/2}\n    direction: -1",
                      "theta: -1.5707963267948966}\n    direction: -1.0"),
              "dh: {a: 0.05, alpha: 0, d: 0, theta",
              "dh: {d: 0, alpha: 0.0, a: 5e-2, theta");
  EXPECT_EQ(ModelSha256(ParseRobotModelYaml(respelled, "respelled")), reference);
  EXPECT_EQ(ModelSha256(ParseRobotModelYaml(RobotModelToYaml(BuiltinWg2Model()), "written")),
            reference);
}

TEST(ModelSha256, ChangesWithEveryValue) {
  const RobotModel base = BuiltinWg2Model();
  const std::vector<std::pair<const char*, std::function<void(RobotModel&)>>> edits = {
      {"mass", [](RobotModel& m) { m.joints[1].link.mass *= 1.0 + 1e-15; }},
      {"com", [](RobotModel& m) { m.joints[0].link.com[2] += 1e-12; }},
      {"inertia", [](RobotModel& m) { m.joints[0].link.ixz += 1e-12; }},
      {"dh", [](RobotModel& m) { m.joints[1].dh.a += 1e-9; }},
      {"direction", [](RobotModel& m) { m.joints[1].direction = 1.0; }},
      {"gravity", [](RobotModel& m) { m.gravity[1] = -9.80665; }},
      {"limits", [](RobotModel& m) { m.joints[1].q_max = 1.05; }},
      {"velocity", [](RobotModel& m) { m.joints[0].dq_max = 2.5; }},
      {"rate", [](RobotModel& m) { m.rate_hz = 500; }},
      {"friction", [](RobotModel& m) { m.joints[0].friction.simplified.slopes[2] = 1.2; }},
      {"form", [](RobotModel& m) { m.friction_form = FrictionForm::kOriginal; }},
      {"placement", [](RobotModel& m) { m.friction_placement = FrictionPlacement::kAfter; }},
      {"gear", [](RobotModel& m) { m.joints[0].gear_ratio = 16; }},
      {"armature", [](RobotModel& m) { m.joints[1].armature = 1e-4; }},
  };
  std::set<std::string> hashes = {ModelSha256(base)};
  for (const auto& [what, edit] : edits) {
    RobotModel changed = base;
    edit(changed);
    EXPECT_TRUE(hashes.insert(ModelSha256(changed)).second) << what << " did not change the hash";
  }
}

}  // namespace
}  // namespace wg2
