// The robot model file: the WG2 example loads, equals docs/conventions.md typed in code, round-trips, and every
// refusal rule of the loader fires on a bad file with "file:line: field: reason".
#include "observer/io/model_yaml.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "observer/io/builtin_models.h"
#include "observer/io/input_error.h"
#include "observer/io/model_hash.h"
#include "tests/testing/test_models.h"

namespace wg2 {
namespace {

const std::string kExamplePath = std::string(WG2_SOURCE_DIR) + "/examples/wg2/wg2.yaml";

std::string Wg2Text() { return std::string(kBuiltinWg2ModelYaml); }

// 1-based line of the first occurrence of `needle` in `text`.
int LineOf(const std::string& text, const std::string& needle) {
  const size_t at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << "test setup: '" << needle << "' not in the text";
  int line = 1;
  for (size_t k = 0; k < at; ++k) line += text[k] == '\n';
  return line;
}

// The WG2 text with the first `from` replaced by `to` (which must exist); *line is the 1-based line
// of the last line of `to` in the result (where a refusal caused by `to` should point).
std::string Mutate(const std::string& from, const std::string& to, int* line = nullptr) {
  std::string text = Wg2Text();
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "test setup: '" << from << "' not in wg2.yaml";
  if (at == std::string::npos) return text;
  text.replace(at, from.size(), to);
  if (line) {
    // A `to` that ends with a newline ends its last line there; otherwise the last line starts after
    // its last newline.
    const std::string body = (!to.empty() && to.back() == '\n') ? to.substr(0, to.size() - 1) : to;
    const size_t newline = body.find_last_of('\n');
    const size_t last_line_start = at + (newline == std::string::npos ? 0 : newline + 1);
    *line = 1;
    for (size_t k = 0; k < last_line_start; ++k) *line += text[k] == '\n';
  }
  return text;
}

struct Refusal {
  int line;
  std::string field;
  std::string message;
};

Refusal ExpectRefused(const std::string& text) {
  try {
    ParseRobotModelYaml(text, "bad.yaml");
  } catch (const InputError& e) {
    return {e.line(), e.field(), e.what()};
  }
  ADD_FAILURE() << "the loader accepted a bad model";
  return {};
}

void ExpectRefusedAt(const std::string& from, const std::string& to, const std::string& field,
                     const std::string& reason_part) {
  SCOPED_TRACE("mutation '" + from + "' -> '" + to + "'");
  int line = 0;
  const std::string text = Mutate(from, to, &line);
  const Refusal r = ExpectRefused(text);
  EXPECT_EQ(r.field, field);
  EXPECT_EQ(r.line, line);
  EXPECT_NE(r.message.find(reason_part), std::string::npos) << r.message;
  EXPECT_EQ(r.message.rfind("bad.yaml:" + std::to_string(r.line) + ": " + field + ": ", 0), 0u)
      << r.message;
}

TEST(ModelYaml, ExampleFileLoadsAndEqualsTheBuiltInModel) {
  const RobotModel from_file = LoadRobotModelFile(kExamplePath);
  EXPECT_EQ(CanonicalModelText(from_file), CanonicalModelText(BuiltinWg2Model()));
  EXPECT_EQ(from_file.dof(), 2);
  EXPECT_EQ(from_file.name, "wg2");
}

TEST(ModelYaml, ExampleEqualsTheSpecTypedInCode) {
  const RobotModel& file = BuiltinWg2Model();
  const RobotModel spec = testing::Wg2ModelFromSpec();
  EXPECT_EQ(CanonicalModelText(file), CanonicalModelText(spec))
      << "examples/wg2/wg2.yaml and tests/testing/test_models.cc disagree";
  // Spot checks of the conventions the canonical text could hide behind a shared misreading.
  EXPECT_DOUBLE_EQ(file.joints[0].dh.theta, -M_PI / 2);
  EXPECT_DOUBLE_EQ(file.joints[1].direction, -1.0);
  EXPECT_DOUBLE_EQ(file.joints[0].link.ixz, -77e-4);
  EXPECT_DOUBLE_EQ(file.joints[1].link.com[2], 53.3e-3);
  EXPECT_DOUBLE_EQ(file.gravity[1], -9.81);
}

TEST(ModelYaml, WriterRoundTripsEveryModel) {
  for (const RobotModel& model :
       {BuiltinWg2Model(), testing::ThreeDofPrismaticArm(), testing::GearedThreeDofArm(),
        testing::FastHeavyArm(), testing::PlanarTwoLinkArm()}) {
    SCOPED_TRACE(model.name);
    const std::string yaml = RobotModelToYaml(model);
    const RobotModel back = ParseRobotModelYaml(yaml, "roundtrip");
    EXPECT_EQ(CanonicalModelText(back), CanonicalModelText(model));
    EXPECT_EQ(RobotModelToYaml(back), yaml);
  }
}

// The armature is optional (WG2's file has none) and lands on M's diagonal's joint; a model with
// one writes it and reads it back, and a model without writes none (its identity stays the same).
TEST(ModelYaml, ArmatureIsReadWrittenAndOnlyWhereThereIsOne) {
  const RobotModel m = ParseRobotModelYaml(
      Mutate("gear_ratio: 16                  # paper section 2: FE cable drive 16:1",
             "gear_ratio: 16\n    armature: 0.0123"),
      "armature.yaml");
  EXPECT_EQ(m.joints[0].armature, 0.0);
  EXPECT_EQ(m.joints[1].armature, 0.0123);
  EXPECT_NE(RobotModelToYaml(m).find("armature: 0.0123"), std::string::npos);
  EXPECT_EQ(RobotModelToYaml(BuiltinWg2Model()).find("armature"), std::string::npos);
  EXPECT_NE(ModelSha256(m), ModelSha256(BuiltinWg2Model()));
}

TEST(ModelYamlRefuses, NegativeOrNonFiniteArmature) {
  ExpectRefusedAt("gear_ratio: 16                  # paper section 2: FE cable drive 16:1",
                  "gear_ratio: 16\n    armature: -0.001", "joints[1].armature", "must be >= 0");
  ExpectRefusedAt("gear_ratio: 16                  # paper section 2: FE cable drive 16:1",
                  "gear_ratio: 16\n    armature: .nan", "joints[1].armature", "finite");
}

TEST(ModelYaml, PiExpressionsAreExactMultiples) {
  const RobotModel m = ParseRobotModelYaml(
      Mutate("position_limits: [-pi/2, pi/2]", "position_limits: [-0.5*pi, 2*pi/3]"), "pi.yaml");
  EXPECT_EQ(m.joints[0].q_min, -0.5 * M_PI);
  EXPECT_EQ(m.joints[0].q_max, 2 * M_PI / 3);
  const RobotModel spaced = ParseRobotModelYaml(
      Mutate("position_limits: [-pi/2, pi/2]", "position_limits: [-2 * pi / 3, +pi]"), "pi.yaml");
  EXPECT_EQ(spaced.joints[0].q_min, -(2 * M_PI / 3));
  EXPECT_EQ(spaced.joints[0].q_max, M_PI);
}

TEST(ModelYamlRefuses, MalformedPiExpressions) {
  for (const std::string bad : {"2pi", "pi/", "pi/-2", "pi*2", "--pi", "2**pi", "pie", "1e"}) {
    ExpectRefusedAt("a: 0.05", "a: " + bad, "joints[1].dh.a", "must be a number");
  }
  ExpectRefusedAt("a: 0.05", "a: pi/0", "joints[1].dh.a", "divides pi by zero");
}

TEST(ModelYaml, MissingFileNamesThePath) {
  try {
    LoadRobotModelFile("/nonexistent/dir/model.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/dir/model.yaml");
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

TEST(ModelYaml, ADirectoryIsNamedAsSuch) {
  try {
    LoadRobotModelFile(WG2_SOURCE_DIR);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), std::string(WG2_SOURCE_DIR) + ": is a directory, not a model");
  }
}

TEST(ModelYamlRefuses, NonPositiveMass) {
  ExpectRefusedAt("mass: 0.216", "mass: 0", "joints[1].link.mass", "must be positive");
  ExpectRefusedAt("mass: 2.176", "mass: -2.176", "joints[0].link.mass", "must be positive");
}

// A problem of the whole tensor is reported at the line of the link's "inertia:" key.
void ExpectInertiaRefused(const std::string& from, const std::string& to,
                          const std::string& reason_part) {
  SCOPED_TRACE("mutation '" + from + "' -> '" + to + "'");
  const std::string text = Mutate(from, to);
  const Refusal r = ExpectRefused(text);
  EXPECT_EQ(r.field, "joints[1].link.inertia");
  EXPECT_EQ(r.line, LineOf(text, "inertia:\n        xx: 0.0009"));
  EXPECT_NE(r.message.find(reason_part), std::string::npos) << r.message;
}

TEST(ModelYamlRefuses, InertiaNotPositiveDefinite) {
  ExpectInertiaRefused("xy: 0                               # 0", "xy: 0.005", "positive definite");
  ExpectInertiaRefused("zz: 0.0012", "zz: -0.0012", "positive definite");
}

TEST(ModelYamlRefuses, InertiaViolatingTheTriangleInequality) {
  // Principal moments 9, 9, 25 (kg*cm^2): positive definite, but 9 + 9 < 25.
  ExpectInertiaRefused("zz: 0.0012", "zz: 0.0025", "triangle inequality");
}

TEST(ModelYamlRefuses, NanAndInfinity) {
  ExpectRefusedAt("mass: 0.216", "mass: .nan", "joints[1].link.mass", "finite");
  ExpectRefusedAt("a: 0.05", "a: .inf", "joints[1].dh.a", "finite");
  ExpectRefusedAt("velocity_limit: 2.0             # docs/conventions.md section 4:",
                  "velocity_limit: nan             # docs/conventions.md section 4:", "joints[0].velocity_limit",
                  "finite");
  ExpectRefusedAt("gravity: [0, -9.81, 0]", "gravity: [0, -inf, 0]", "gravity[1]", "finite");
}

// Issue 15: dh.a = 1e300 loaded as "valid" and gave M = inf (eigenvalues [inf, -inf], ratio -nan).
// The bounds of docs/conventions.md section 2a are refused at the field's line, naming the bound.
TEST(ModelYamlRefuses, NumbersBeyondThePhysicalBounds) {
  ExpectRefusedAt("a: 0.05", "a: 1e300", "joints[1].dh.a", "exceeds the bound |x| <= 1000 m");
  ExpectRefusedAt("mass: 0.216", "mass: 2e6", "joints[1].link.mass", "exceeds the bound |x| <= 1e+06 kg");
  ExpectRefusedAt("xx: 0.0009", "xx: 1e13", "joints[1].link.inertia.xx", "exceeds the bound |x| <= 1e+12 kg*m^2");
  ExpectRefusedAt("velocity_limit: 2.0             # docs/conventions.md section 4:",
                  "velocity_limit: 1e300           # docs/conventions.md section 4:", "joints[0].velocity_limit",
                  "exceeds the bound |x| <= 1e+06 rad/s");
  ExpectRefusedAt("gravity: [0, -9.81, 0]", "gravity: [0, -1e200, 0]", "gravity[1]", "section 2a");
  const Refusal r = ExpectRefused(Mutate("a: 0.05", "a: 1e300"));
  EXPECT_NE(r.message.find("1e+300 m exceeds the bound |x| <= 1000 m of a physical model"), std::string::npos)
      << r.message;
}

TEST(ModelYamlRefuses, EmptyOrInvertedRanges) {
  ExpectRefusedAt("position_limits: [-pi/3, pi/3]", "position_limits: [pi/3, -pi/3]",
                  "joints[1].position_limits", "increasing range");
  ExpectRefusedAt("position_limits: [-pi/3, pi/3]", "position_limits: [0.5, 0.5]",
                  "joints[1].position_limits", "increasing range");
  ExpectRefusedAt("velocity_limit: 2.0             # docs/conventions.md section 4\n",
                  "velocity_limit: 0\n", "joints[1].velocity_limit", "must be positive");
  ExpectRefusedAt("rate_hz: 1000", "rate_hz: -1000", "rate_hz", "must be positive");
}

TEST(ModelYamlRefuses, UnknownKeys) {
  ExpectRefusedAt("rate_hz: 1000", "rate_hz: 1000\nrate: 1000", "rate", "unknown key");
  ExpectRefusedAt("mass: 0.216", "mass: 0.216\n      masss: 1", "joints[1].link.masss",
                  "unknown key");
  ExpectRefusedAt("xx: 0.0009", "xx: 0.0009\n        ix: 1", "joints[1].link.inertia.ix",
                  "unknown key");
}

TEST(ModelYamlRefuses, WrongLengths) {
  ExpectRefusedAt("gravity: [0, -9.81, 0]", "gravity: [0, -9.81]", "gravity", "3 entries");
  ExpectRefusedAt("com: [-0.0487, -0.0043, 0.0533]", "com: [-0.0487, -0.0043, 0.0533, 1]",
                  "joints[1].link.com", "3 entries");
  ExpectRefusedAt("slopes:      [-0.0065, -0.0077]", "slopes:      [-0.0065]",
                  "joints[1].friction.original.slopes", "2 entries");
  ExpectRefusedAt("position_limits: [-pi/3, pi/3]", "position_limits: [-pi/3]",
                  "joints[1].position_limits", "2 entries");
}

TEST(ModelYamlRefuses, MissingKeys) {
  const std::string text = Mutate("    torque_limit: 1.0               # assumed joint-side saturation\n", "");
  const Refusal r = ExpectRefused(text);
  EXPECT_EQ(r.field, "joints[1].torque_limit");
  EXPECT_NE(r.message.find("missing"), std::string::npos);
  EXPECT_EQ(r.line, LineOf(text, "- name: fe"));
}

TEST(ModelYamlRefuses, DuplicateKeys) {
  ExpectRefusedAt("mass: 0.216", "mass: 0.216\n      mass: 0.3", "joints[1].link.mass",
                  "appears twice");
}

TEST(ModelYamlRefuses, NonNumbersAndBadWords) {
  ExpectRefusedAt("mass: 0.216", "mass: heavy", "joints[1].link.mass", "must be a number");
  ExpectRefusedAt("mass: 0.216", "mass: [0.216]", "joints[1].link.mass", "must be a number");
  ExpectRefusedAt("flexion/extension\n    type: revolute", "flexion/extension\n    type: helical",
                  "joints[1].type", "revolute or prismatic");
  ExpectRefusedAt("form: simplified", "form: sticky", "friction.form", "original, simplified");
  ExpectRefusedAt("placement: inside", "placement: before", "friction.placement",
                  "inside or after");
  ExpectRefusedAt("format: wg2-robot-model/1", "format: wg2-robot-model/2", "format",
                  "wg2-robot-model/1");
}

TEST(ModelYamlRefuses, DirectionOtherThanPlusMinusOne) {
  ExpectRefusedAt("direction: -1", "direction: -2", "joints[1].direction", "1 or -1");
}

TEST(ModelYamlRefuses, FrictionBreakpointsNotIncreasing) {
  ExpectRefusedAt("breakpoints: [-0.5, 0, 0.5]", "breakpoints: [-0.5, 0.5, 0]",
                  "joints[0].friction.original.breakpoints[2]", "strictly increasing");
}

TEST(ModelYamlRefuses, DuplicateJointNames) {
  ExpectRefusedAt("- name: fe", "- name: ps", "joints[1].name", "already the name");
}

// A model's texts go into JSON (certificates, reports), whose writer throws on bytes that are not
// UTF-8: the loader refuses them, with the field and its line.
TEST(ModelYamlRefuses, TextsThatAreNotUtf8) {
  ExpectRefusedAt("name: wg2", "name: \"wg\xff" "2\"", "name", "not valid UTF-8");
  ExpectRefusedAt("- name: fe", "- name: f\xc3", "joints[1].name", "not valid UTF-8");
  ExpectRefusedAt("name: wg2", "name: \"\xc0\xaf\"", "name", "not valid UTF-8");      // overlong '/'
  ExpectRefusedAt("name: wg2", "name: \"\xed\xa0\x80\"", "name", "not valid UTF-8");  // a surrogate
  EXPECT_EQ(ParseRobotModelYaml(Mutate("name: wg2", "name: \"w\xc3\xa9g\xe2\x82\xac" "2\""), "ok.yaml").name,
            "w\xc3\xa9g\xe2\x82\xac" "2");  // é and €
}

TEST(ModelYamlRefuses, SmoothFormWithoutSmoothParameters) {
  const Refusal r = ExpectRefused(Mutate("form: simplified", "form: smooth"));
  EXPECT_EQ(r.field, "joints[0].friction.smooth");
  EXPECT_NE(r.message.find("required"), std::string::npos);
}

TEST(ModelYamlRefuses, SyntaxErrorsWithTheirLine) {
  const std::string text = Mutate("gravity: [0, -9.81, 0]", "gravity: [0, -9.81, 0");
  const Refusal r = ExpectRefused(text);
  EXPECT_NE(r.message.find("not valid YAML"), std::string::npos) << r.message;
  EXPECT_GT(r.line, 0);
}

TEST(ModelYamlRefuses, EmptyDocumentAndNoJoints) {
  EXPECT_EQ(ExpectRefused("").field, "(document)");
  const Refusal r = ExpectRefused("format: wg2-robot-model/1\nname: x\nrate_hz: 1\ngravity: [0,0,0]\njoints: []\n");
  EXPECT_EQ(r.field, "joints");
  EXPECT_EQ(r.line, 5);
}

}  // namespace
}  // namespace wg2
