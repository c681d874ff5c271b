#include "observer/io/model_yaml.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "observer/io/atomic_file.h"
#include "observer/io/input_error.h"
#include "observer/io/urdf_model.h"
#include "observer/math/constants.h"

namespace wg2 {
namespace {

// Parses a plain decimal number ("0.05", "-1e-3", ".5"; no hex, no "nan", no "inf") spanning all
// of `text`. Returns false when `text` is not one.
bool ParseDecimal(const std::string& text, double* value) {
  size_t k = 0;
  if (k < text.size() && (text[k] == '+' || text[k] == '-')) ++k;
  size_t digits = 0;
  while (k < text.size() && std::isdigit(static_cast<unsigned char>(text[k]))) ++k, ++digits;
  if (k < text.size() && text[k] == '.') {
    ++k;
    while (k < text.size() && std::isdigit(static_cast<unsigned char>(text[k]))) ++k, ++digits;
  }
  if (digits == 0) return false;
  if (k < text.size() && (text[k] == 'e' || text[k] == 'E')) {
    ++k;
    if (k < text.size() && (text[k] == '+' || text[k] == '-')) ++k;
    size_t exponent_digits = 0;
    while (k < text.size() && std::isdigit(static_cast<unsigned char>(text[k]))) {
      ++k, ++exponent_digits;
    }
    if (exponent_digits == 0) return false;
  }
  if (k != text.size()) return false;
  *value = std::strtod(text.c_str(), nullptr);
  return true;
}

// Parses [sign] [factor '*'] "pi" ['/' divisor] ("-pi/2", "2*pi/3", "0.5*pi"), spaces allowed
// around '*' and '/'. Returns false when `text` is not of that form; *divisor_zero is set for "pi/0".
bool ParsePiMultiple(std::string text, double* value, bool* divisor_zero) {
  text.erase(std::remove(text.begin(), text.end(), ' '), text.end());
  const size_t at = text.find("pi");
  if (at == std::string::npos) return false;
  double sign = 1.0;
  std::string factor = text.substr(0, at);
  if (!factor.empty() && (factor[0] == '-' || factor[0] == '+')) {
    sign = factor[0] == '-' ? -1.0 : 1.0;
    factor.erase(0, 1);
  }
  double scale = 1.0;
  if (!factor.empty()) {
    if (factor.back() != '*') return false;
    factor.pop_back();
    if (factor.empty() || factor[0] == '+' || factor[0] == '-' || !ParseDecimal(factor, &scale)) {
      return false;
    }
  }
  double result = scale * kPi;
  const std::string rest = text.substr(at + 2);
  if (!rest.empty()) {
    double divisor = 0.0;
    if (rest[0] != '/' || rest.size() < 2 || rest[1] == '+' || rest[1] == '-' ||
        !ParseDecimal(rest.substr(1), &divisor)) {
      return false;
    }
    if (divisor == 0.0) {
      *divisor_zero = true;
      return false;
    }
    result /= divisor;
  }
  *value = sign * result;
  return true;
}

std::string Trim(const std::string& s) {
  const size_t begin = s.find_first_not_of(" \t");
  if (begin == std::string::npos) return "";
  const size_t end = s.find_last_not_of(" \t");
  return s.substr(begin, end - begin + 1);
}

// Whether `text` is well-formed UTF-8 (RFC 3629: no overlong forms, no surrogates, at most
// U+10FFFF). The model's texts go into JSON (certificates, reports), whose writer aborts on
// anything else, so the loader refuses them with the field's line instead.
bool IsValidUtf8(const std::string& text) {
  std::size_t i = 0;
  while (i < text.size()) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    int length = 0;
    unsigned min = 0, code = 0;
    if (c < 0x80) {
      ++i;
      continue;
    } else if ((c & 0xE0) == 0xC0) {
      length = 2, min = 0x80, code = c & 0x1F;
    } else if ((c & 0xF0) == 0xE0) {
      length = 3, min = 0x800, code = c & 0x0F;
    } else if ((c & 0xF8) == 0xF0) {
      length = 4, min = 0x10000, code = c & 0x07;
    } else {
      return false;
    }
    if (i + length > text.size()) return false;
    for (int k = 1; k < length; ++k) {
      const unsigned char next = static_cast<unsigned char>(text[i + k]);
      if ((next & 0xC0) != 0x80) return false;
      code = (code << 6) | (next & 0x3F);
    }
    if (code < min || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return false;
    i += length;
  }
  return true;
}

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) out += (i ? ", " : "") + items[i];
  return out;
}

// The mappings of numbers whose keys are all required (a joint's dh, its link's inertia, its smooth
// friction): each key of the file with the member it fills, in the file's order. One table per
// mapping serves the reader and the writer.
template <typename Struct>
struct NumberField {
  const char* key;
  double Struct::*member;
};
constexpr NumberField<DhRow> kDhFields[] = {
    {"a", &DhRow::a}, {"alpha", &DhRow::alpha}, {"d", &DhRow::d}, {"theta", &DhRow::theta}};
constexpr NumberField<LinkInertia> kInertiaFields[] = {
    {"xx", &LinkInertia::ixx}, {"yy", &LinkInertia::iyy}, {"zz", &LinkInertia::izz},
    {"xy", &LinkInertia::ixy}, {"yz", &LinkInertia::iyz}, {"xz", &LinkInertia::ixz}};
constexpr NumberField<SmoothFriction> kSmoothFields[] = {
    {"coulomb", &SmoothFriction::coulomb},
    {"stiction", &SmoothFriction::stiction},
    {"stribeck_velocity", &SmoothFriction::stribeck_velocity},
    {"smoothing_velocity", &SmoothFriction::smoothing_velocity},
    {"viscous", &SmoothFriction::viscous}};

// Reads the YAML tree into a RobotModel, remembering the line of every field it visits so that the
// physical checks of ValidateRobotModel can be reported at the right place in the file.
class ModelReader {
 public:
  explicit ModelReader(std::string source) : source_(std::move(source)) {}

  RobotModel Read(const YAML::Node& root) {
    ExpectMap(root, "");
    if (root["urdf"]) return ReadUrdfWrapper(root);
    CheckKeys(root, "", {"format", "name", "rate_hz", "gravity", "friction", "joints"},
              {"format", "name", "rate_hz", "gravity", "joints"});
    CheckFormat(root);
    RobotModel model;
    model.name = Text(root["name"], "name");
    model.rate_hz = Number(root["rate_hz"], "rate_hz");
    const std::vector<double> gravity = Numbers(root["gravity"], "gravity", 3);
    for (int k = 0; k < 3; ++k) model.gravity[k] = gravity[k];
    if (root["friction"]) ReadFrictionChoice(root["friction"], &model);

    const YAML::Node joints = root["joints"];
    ExpectSequence(joints, "joints");
    if (joints.size() == 0) Fail(joints, "joints", "must list at least one joint");
    for (size_t i = 0; i < joints.size(); ++i) {
      model.joints.push_back(ReadJoint(joints[i], "joints[" + std::to_string(i) + "]"));
    }

    const std::vector<ModelProblem> problems = ValidateRobotModel(model);
    if (!problems.empty()) {
      std::string reason = problems.front().reason;
      if (problems.size() > 1) {
        reason += " (and " + std::to_string(problems.size() - 1) + " more: ";
        for (size_t k = 1; k < problems.size(); ++k) {
          reason += (k > 1 ? "; " : "") + problems[k].field + ": " + problems[k].reason;
        }
        reason += ")";
      }
      throw InputError(source_, LineOf(problems.front().field), problems.front().field, reason);
    }
    return model;
  }

 private:
  void CheckFormat(const YAML::Node& root) {
    const std::string format = Text(root["format"], "format");
    if (format != kRobotModelFormat) {
      Fail(root["format"], "format",
           "expected '" + std::string(kRobotModelFormat) + "', got '" + format + "'");
    }
  }

  // A URDF with what the tool needs besides it (docs/conventions.md section 1b): `urdf` (relative to
  // this file), optional `base` and `tip` links, and overrides of the URDF's defaults: `name`,
  // `rate_hz`, `gravity`, `friction` (form, placement) and per joint, by name, `position_limits`,
  // `velocity_limit`, `torque_limit`, `armature`, `gear_ratio` and `friction`.
  RobotModel ReadUrdfWrapper(const YAML::Node& root) {
    CheckKeys(root, "", {"format", "urdf", "base", "tip", "name", "rate_hz", "gravity", "friction", "joints"},
              {"format", "urdf"});
    CheckFormat(root);
    std::filesystem::path urdf_path = Text(root["urdf"], "urdf");
    // An empty path would be opened as the wrapper's own directory, and its error would name no file.
    if (urdf_path.empty()) Fail(root["urdf"], "urdf", "must name the URDF file (it is empty)");
    if (urdf_path.is_relative()) urdf_path = std::filesystem::path(source_).parent_path() / urdf_path;
    UrdfChainSelection selection;
    if (root["base"]) selection.base = Text(root["base"], "base");
    if (root["tip"]) selection.tip = Text(root["tip"], "tip");
    UrdfChain chain;
    try {
      chain = ReadUrdfChain(ReadTextFile(urdf_path.string(), kModelFile), urdf_path.string(), selection);
    } catch (const InputError& e) {
      if (e.field() == "base" || e.field() == "tip") Fail(root[e.field()], e.field(), e.reason());
      throw;
    }
    RobotModel& model = chain.model;
    if (root["name"]) model.name = Text(root["name"], "name");
    if (root["rate_hz"]) model.rate_hz = Number(root["rate_hz"], "rate_hz");
    if (root["gravity"]) {
      const std::vector<double> gravity = Numbers(root["gravity"], "gravity", 3);
      std::copy(gravity.begin(), gravity.end(), model.gravity.begin());
    }
    if (root["friction"]) ReadFrictionChoice(root["friction"], &model);
    // Model field prefix -> the wrapper's field that set it, for the messages of the checks below.
    std::map<std::string, std::string> overridden = {{"name", "name"}, {"rate_hz", "rate_hz"}, {"gravity", "gravity"}};
    if (root["joints"]) {
      ExpectMap(root["joints"], "joints");
      for (const auto& entry : root["joints"]) {
        const std::string name = Text(entry.first, "joints");
        const std::string field = "joints." + name;
        int index = -1;
        std::string names;
        for (int i = 0; i < model.dof(); ++i) {
          if (model.joints[i].name == name) index = i;
          names += (i ? ", " : "") + model.joints[i].name;
        }
        if (index < 0) Fail(entry.first, field, "no moving joint '" + name + "' in the chain (" + names + ")");
        const YAML::Node node = entry.second;
        ExpectMap(node, field);
        CheckKeys(node, field,
                  {"position_limits", "velocity_limit", "torque_limit", "armature", "gear_ratio", "friction"}, {});
        JointSpec& joint = model.joints[index];
        const std::string target = "joints[" + std::to_string(index) + "].";
        if (node["position_limits"]) {
          const std::vector<double> limits = Numbers(node["position_limits"], field + ".position_limits", 2);
          joint.q_min = limits[0];
          joint.q_max = limits[1];
        }
        if (node["velocity_limit"]) joint.dq_max = Number(node["velocity_limit"], field + ".velocity_limit");
        if (node["torque_limit"]) joint.torque_limit = Number(node["torque_limit"], field + ".torque_limit");
        if (node["armature"]) joint.armature = Number(node["armature"], field + ".armature");
        if (node["gear_ratio"]) joint.gear_ratio = Number(node["gear_ratio"], field + ".gear_ratio");
        if (node["friction"]) joint.friction = ReadJointFriction(node["friction"], field + ".friction");
        for (const char* key : {"position_limits", "velocity_limit", "torque_limit", "armature", "gear_ratio", "friction"}) {
          if (node[key]) overridden[target + key] = field + "." + key;
        }
      }
    }
    const std::vector<ModelProblem> problems = ValidateRobotModel(model);
    if (problems.empty()) return std::move(model);
    const ModelProblem& first = problems.front();
    std::string reason = first.reason;
    if (problems.size() > 1) reason += " (and " + std::to_string(problems.size() - 1) + " more)";
    for (const auto& [prefix, wrapper_field] : overridden) {
      if (first.field.rfind(prefix, 0) == 0) {
        const std::string field = wrapper_field + first.field.substr(prefix.size());
        throw InputError(source_, LineOf(field), field, reason);
      }
    }
    throw InputError(urdf_path.string(), 0, UrdfFieldName(chain, first.field), reason);
  }

  [[noreturn]] void Fail(const YAML::Node& node, const std::string& field,
                         const std::string& reason) const {
    int line = 0;
    if (node.IsDefined() && node.Mark().line >= 0) line = node.Mark().line + 1;
    throw InputError(source_, line, field, reason);
  }

  // Keeps the first line seen for a field: CheckKeys records the key's own line, which for a nested
  // mapping is the line a reader looks for ("inertia:"), not that of its first entry.
  void Record(const YAML::Node& node, const std::string& field) {
    if (node.IsDefined() && node.Mark().line >= 0) lines_.emplace(field, node.Mark().line + 1);
  }

  // The line of `field` or of its nearest recorded parent ("a.b[2].c" -> "a.b[2]" -> "a.b" -> "a").
  int LineOf(std::string field) const {
    while (!field.empty()) {
      const auto it = lines_.find(field);
      if (it != lines_.end()) return it->second;
      const size_t cut = field.find_last_of(".[");
      if (cut == std::string::npos) break;
      field.resize(cut);
    }
    return 0;
  }

  void ExpectMap(const YAML::Node& node, const std::string& field) {
    if (!node.IsMap()) Fail(node, field.empty() ? "(document)" : field, "must be a mapping of keys to values");
    Record(node, field);
  }

  void ExpectSequence(const YAML::Node& node, const std::string& field) {
    if (!node.IsSequence()) Fail(node, field, "must be a list");
    Record(node, field);
  }

  // Refuses keys outside `allowed`, duplicated keys, and missing `required` ones.
  void CheckKeys(const YAML::Node& node, const std::string& field,
                 const std::vector<std::string>& allowed, const std::vector<std::string>& required) {
    const std::string prefix = field.empty() ? "" : field + ".";
    std::set<std::string> seen;
    for (const auto& entry : node) {
      const std::string key = entry.first.Scalar();
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        Fail(entry.first, prefix + key, "unknown key; expected one of: " + Join(allowed));
      }
      if (!seen.insert(key).second) Fail(entry.first, prefix + key, "appears twice");
      Record(entry.first, prefix + key);
    }
    for (const std::string& key : required) {
      if (!seen.count(key)) Fail(node, prefix + key, "missing");
    }
  }

  std::string Text(const YAML::Node& node, const std::string& field) {
    if (!node.IsScalar()) Fail(node, field, "must be a text value");
    Record(node, field);
    if (!IsValidUtf8(node.Scalar())) Fail(node, field, "not valid UTF-8");
    // A NUL would cut a name or a path short wherever it is used as a C string (open(2), messages).
    if (node.Scalar().find('\0') != std::string::npos) Fail(node, field, "contains a NUL character");
    return node.Scalar();
  }

  double Number(const YAML::Node& node, const std::string& field) {
    if (!node.IsScalar()) Fail(node, field, "must be a number");
    Record(node, field);
    const std::string text = Trim(node.Scalar());
    double value = 0.0;
    bool divisor_zero = false;
    if (ParseDecimal(text, &value) || ParsePiMultiple(text, &value, &divisor_zero)) return value;
    if (divisor_zero) Fail(node, field, "divides pi by zero in '" + text + "'");
    std::string lower = text;
    for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (lower.find("nan") != std::string::npos || lower.find("inf") != std::string::npos) {
      Fail(node, field, "must be a finite number, got '" + text + "'");
    }
    Fail(node, field, "must be a number (e.g. 0.05, -1e-3, pi/2), got '" + text + "'");
  }

  std::vector<double> Numbers(const YAML::Node& node, const std::string& field, int expected) {
    ExpectSequence(node, field);
    if (expected >= 0 && static_cast<int>(node.size()) != expected) {
      Fail(node, field, "must have " + std::to_string(expected) + " entries, got " +
                            std::to_string(node.size()));
    }
    std::vector<double> values;
    for (size_t k = 0; k < node.size(); ++k) {
      values.push_back(Number(node[k], field + "[" + std::to_string(k) + "]"));
    }
    return values;
  }

  // A mapping with exactly the keys of `fields`, each a number, into *out.
  template <typename Struct, size_t N>
  void ReadNumberMap(const YAML::Node& node, const std::string& field,
                     const NumberField<Struct> (&fields)[N], Struct* out) {
    ExpectMap(node, field);
    std::vector<std::string> keys;
    for (const NumberField<Struct>& f : fields) keys.push_back(f.key);
    CheckKeys(node, field, keys, keys);
    for (const NumberField<Struct>& f : fields) {
      const std::string key = f.key;
      out->*f.member = Number(node[key], field + "." + key);
    }
  }

  // A value of a choice (friction form, placement) from its name.
  template <typename Choice>
  Choice ReadChoice(const YAML::Node& node, const std::string& field,
                    std::optional<Choice> (*from_string)(std::string_view), const char* allowed) {
    const std::string text = Text(node, field);
    const std::optional<Choice> choice = from_string(text);
    if (!choice) Fail(node, field, std::string("must be ") + allowed + ", got '" + text + "'");
    return *choice;
  }

  void ReadFrictionChoice(const YAML::Node& node, RobotModel* model) {
    ExpectMap(node, "friction");
    CheckKeys(node, "friction", {"form", "placement"}, {});
    if (node["form"]) {
      model->friction_form = ReadChoice(node["form"], "friction.form", &FrictionFormFromString,
                                        "original, simplified or smooth");
    }
    if (node["placement"]) {
      model->friction_placement = ReadChoice(node["placement"], "friction.placement",
                                             &FrictionPlacementFromString, "inside or after");
    }
  }

  JointSpec ReadJoint(const YAML::Node& node, const std::string& field) {
    ExpectMap(node, field);
    CheckKeys(node, field,
              {"name", "type", "dh", "origin", "axis", "direction", "gear_ratio", "armature",
               "position_limits", "velocity_limit", "torque_limit", "link", "friction"},
              {"name", "type", "position_limits", "velocity_limit", "torque_limit", "link"});
    JointSpec joint;
    joint.name = Text(node["name"], field + ".name");
    const std::string type = Text(node["type"], field + ".type");
    if (type == "revolute") {
      joint.type = JointType::kRevolute;
    } else if (type == "prismatic") {
      joint.type = JointType::kPrismatic;
    } else {
      Fail(node["type"], field + ".type", "must be revolute or prismatic, got '" + type + "'");
    }

    // A joint is placed either by its DH row or, as in URDF, by origin and axis
    // (docs/conventions.md section 1b).
    if (node["dh"]) {
      if (node["origin"] || node["axis"]) {
        Fail(node[node["origin"] ? "origin" : "axis"], field + (node["origin"] ? ".origin" : ".axis"),
             "a joint is placed by dh or by origin and axis, not both");
      }
      ReadNumberMap(node["dh"], field + ".dh", kDhFields, &joint.dh);
    } else if (node["origin"] || node["axis"]) {
      if (!node["axis"]) Fail(node, field + ".axis", "is required with origin");
      if (!node["origin"]) Fail(node, field + ".origin", "is required with axis");
      if (node["direction"]) {
        Fail(node["direction"], field + ".direction",
             "must be absent for a joint placed by origin and axis (the axis has the sign)");
      }
      joint.placement = ReadPlacement(node["origin"], node["axis"], field);
    } else {
      Fail(node, field + ".dh", "is required (or origin and axis)");
    }

    if (node["direction"]) joint.direction = Number(node["direction"], field + ".direction");
    if (node["gear_ratio"]) joint.gear_ratio = Number(node["gear_ratio"], field + ".gear_ratio");
    if (node["armature"]) joint.armature = Number(node["armature"], field + ".armature");
    const std::vector<double> limits =
        Numbers(node["position_limits"], field + ".position_limits", 2);
    joint.q_min = limits[0];
    joint.q_max = limits[1];
    joint.dq_max = Number(node["velocity_limit"], field + ".velocity_limit");
    joint.torque_limit = Number(node["torque_limit"], field + ".torque_limit");
    joint.link = ReadLink(node["link"], field + ".link");
    if (node["friction"]) {
      joint.friction = ReadJointFriction(node["friction"], field + ".friction");
    } else {
      joint.friction.original = ZeroFriction();
      joint.friction.simplified = ZeroFriction();
    }
    return joint;
  }

  JointPlacement ReadPlacement(const YAML::Node& origin, const YAML::Node& axis_node,
                               const std::string& field) {
    JointPlacement placement;
    ExpectMap(origin, field + ".origin");
    CheckKeys(origin, field + ".origin", {"xyz", "rpy", "rotation"}, {"xyz"});
    const std::vector<double> xyz = Numbers(origin["xyz"], field + ".origin.xyz", 3);
    std::copy(xyz.begin(), xyz.end(), placement.xyz.begin());
    if (origin["rpy"] && origin["rotation"]) {
      Fail(origin["rotation"], field + ".origin.rotation", "give rpy or rotation, not both");
    }
    if (origin["rpy"]) {
      const std::vector<double> rpy = Numbers(origin["rpy"], field + ".origin.rpy", 3);
      for (double angle : rpy) {
        if (!std::isfinite(angle)) Fail(origin["rpy"], field + ".origin.rpy", "must be finite");
      }
      placement.rotation = RotationFromRpy({rpy[0], rpy[1], rpy[2]});
    } else if (origin["rotation"]) {
      const YAML::Node rows = origin["rotation"];
      ExpectSequence(rows, field + ".origin.rotation");
      if (rows.size() != 3) Fail(rows, field + ".origin.rotation", "must have 3 rows");
      for (int r = 0; r < 3; ++r) {
        const std::vector<double> row =
            Numbers(rows[r], field + ".origin.rotation[" + std::to_string(r) + "]", 3);
        std::copy(row.begin(), row.end(), placement.rotation.begin() + 3 * r);
      }
    }
    const std::vector<double> axis = Numbers(axis_node, field + ".axis", 3);
    std::copy(axis.begin(), axis.end(), placement.axis.begin());
    return placement;
  }

  LinkInertia ReadLink(const YAML::Node& node, const std::string& field) {
    ExpectMap(node, field);
    CheckKeys(node, field, {"mass", "com", "inertia"}, {"mass", "com", "inertia"});
    LinkInertia link;
    link.mass = Number(node["mass"], field + ".mass");
    const std::vector<double> com = Numbers(node["com"], field + ".com", 3);
    for (int k = 0; k < 3; ++k) link.com[k] = com[k];
    ReadNumberMap(node["inertia"], field + ".inertia", kInertiaFields, &link);
    return link;
  }

  static PiecewiseLinearFriction ZeroFriction() { return {{}, {0.0}, {0.0}}; }

  JointFriction ReadJointFriction(const YAML::Node& node, const std::string& field) {
    ExpectMap(node, field);
    CheckKeys(node, field, {"original", "simplified", "smooth"}, {});
    JointFriction friction;
    friction.original = node["original"] ? ReadPiecewise(node["original"], field + ".original")
                                         : ZeroFriction();
    friction.simplified = node["simplified"]
                              ? ReadPiecewise(node["simplified"], field + ".simplified")
                              : ZeroFriction();
    if (node["smooth"]) {
      ReadNumberMap(node["smooth"], field + ".smooth", kSmoothFields, &friction.smooth);
      friction.has_smooth = true;
    }
    return friction;
  }

  PiecewiseLinearFriction ReadPiecewise(const YAML::Node& node, const std::string& field) {
    ExpectMap(node, field);
    CheckKeys(node, field, {"breakpoints", "slopes", "intercepts"},
              {"breakpoints", "slopes", "intercepts"});
    PiecewiseLinearFriction friction;
    friction.breakpoints = Numbers(node["breakpoints"], field + ".breakpoints", -1);
    const int pieces = static_cast<int>(friction.breakpoints.size()) + 1;
    friction.slopes = Numbers(node["slopes"], field + ".slopes", pieces);
    friction.intercepts = Numbers(node["intercepts"], field + ".intercepts", pieces);
    return friction;
  }

  std::string source_;
  std::map<std::string, int> lines_;
};

// Round-trip formatting of a double for the writer.
std::string Exact(double v) {
  std::ostringstream out;
  out.precision(17);
  out << v;
  return out.str();
}

void EmitNumbers(YAML::Emitter& out, const std::vector<double>& values) {
  out << YAML::Flow << YAML::BeginSeq;
  for (double v : values) out << Exact(v);
  out << YAML::EndSeq;
}

// A flow mapping of the `fields` of s.
template <typename Struct, size_t N>
void EmitNumberMap(YAML::Emitter& out, const Struct& s, const NumberField<Struct> (&fields)[N]) {
  out << YAML::Flow << YAML::BeginMap;
  for (const NumberField<Struct>& f : fields) {
    out << YAML::Key << f.key << YAML::Value << Exact(s.*f.member);
  }
  out << YAML::EndMap;
}

void EmitPiecewise(YAML::Emitter& out, const PiecewiseLinearFriction& f) {
  out << YAML::BeginMap;
  out << YAML::Key << "breakpoints" << YAML::Value;
  EmitNumbers(out, f.breakpoints);
  out << YAML::Key << "slopes" << YAML::Value;
  EmitNumbers(out, f.slopes);
  out << YAML::Key << "intercepts" << YAML::Value;
  EmitNumbers(out, f.intercepts);
  out << YAML::EndMap;
}

}  // namespace

RobotModel ParseRobotModelYaml(std::string_view text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    throw InputError(source, e.mark.line >= 0 ? e.mark.line + 1 : 0, "",
                     "not valid YAML: " + e.msg);
  }
  try {
    return ModelReader(source).Read(root);
  } catch (const YAML::Exception& e) {
    throw InputError(source, e.mark.line >= 0 ? e.mark.line + 1 : 0, "",
                     "unexpected YAML structure: " + e.msg);
  }
}

RobotModel LoadRobotModelFile(const std::string& path) {
  const std::string extension = std::filesystem::path(path).extension().string();
  if (extension == ".urdf" || extension == ".URDF") return LoadUrdfModelFile(path);
  return ParseRobotModelYaml(ReadTextFile(path, kModelFile), path);
}

std::string RobotModelToYaml(const RobotModel& model) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "format" << YAML::Value << kRobotModelFormat;
  out << YAML::Key << "name" << YAML::Value << YAML::DoubleQuoted << model.name;
  out << YAML::Key << "rate_hz" << YAML::Value << Exact(model.rate_hz);
  out << YAML::Key << "gravity" << YAML::Value;
  EmitNumbers(out, {model.gravity.begin(), model.gravity.end()});
  out << YAML::Key << "friction" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "form" << YAML::Value << ToString(model.friction_form);
  out << YAML::Key << "placement" << YAML::Value << ToString(model.friction_placement);
  out << YAML::EndMap;
  out << YAML::Key << "joints" << YAML::Value << YAML::BeginSeq;
  for (const JointSpec& joint : model.joints) {
    out << YAML::BeginMap;
    out << YAML::Key << "name" << YAML::Value << YAML::DoubleQuoted << joint.name;
    out << YAML::Key << "type" << YAML::Value << ToString(joint.type);
    if (joint.placement) {
      const JointPlacement& placement = *joint.placement;
      out << YAML::Key << "origin" << YAML::Value << YAML::BeginMap;
      out << YAML::Key << "xyz" << YAML::Value;
      EmitNumbers(out, {placement.xyz.begin(), placement.xyz.end()});
      out << YAML::Key << "rotation" << YAML::Value << YAML::BeginSeq;
      for (int r = 0; r < 3; ++r) {
        EmitNumbers(out, {placement.rotation.begin() + 3 * r, placement.rotation.begin() + 3 * r + 3});
      }
      out << YAML::EndSeq << YAML::EndMap;
      out << YAML::Key << "axis" << YAML::Value;
      EmitNumbers(out, {placement.axis.begin(), placement.axis.end()});
    } else {
      out << YAML::Key << "dh" << YAML::Value;
      EmitNumberMap(out, joint.dh, kDhFields);
      out << YAML::Key << "direction" << YAML::Value << Exact(joint.direction);
    }
    out << YAML::Key << "gear_ratio" << YAML::Value << Exact(joint.gear_ratio);
    if (joint.armature != 0.0) out << YAML::Key << "armature" << YAML::Value << Exact(joint.armature);
    out << YAML::Key << "position_limits" << YAML::Value;
    EmitNumbers(out, {joint.q_min, joint.q_max});
    out << YAML::Key << "velocity_limit" << YAML::Value << Exact(joint.dq_max);
    out << YAML::Key << "torque_limit" << YAML::Value << Exact(joint.torque_limit);
    const LinkInertia& link = joint.link;
    out << YAML::Key << "link" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "mass" << YAML::Value << Exact(link.mass);
    out << YAML::Key << "com" << YAML::Value;
    EmitNumbers(out, {link.com.begin(), link.com.end()});
    out << YAML::Key << "inertia" << YAML::Value;
    EmitNumberMap(out, link, kInertiaFields);
    out << YAML::EndMap;
    out << YAML::Key << "friction" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "original" << YAML::Value;
    EmitPiecewise(out, joint.friction.original);
    out << YAML::Key << "simplified" << YAML::Value;
    EmitPiecewise(out, joint.friction.simplified);
    if (joint.friction.has_smooth) {
      out << YAML::Key << "smooth" << YAML::Value;
      EmitNumberMap(out, joint.friction.smooth, kSmoothFields);
    }
    out << YAML::EndMap;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace wg2
