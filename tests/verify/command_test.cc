// wg2-verify-gains, run as a program (docs/conventions.md section 8): exit 0 when every hypothesis is proven, 3
// when one is refuted or undecided (named, with its counterexample state), 1 for bad input with the
// file and field named; --json, --progress and --time-budget.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "observer/io/atomic_file.h"
#include "observer/io/certificate_json.h"
#include "tests/testing/command_run.h"
#include "tests/testing/test_models.h"
#include "tests/testing/test_certificates.h"
#include "tests/verify/verify_test_support.h"

namespace wg2::testing {
namespace {

constexpr int kExitCertified = 0;
constexpr int kExitBadInput = 1;
constexpr int kExitNotCertified = 3;

const char* const kIds[] = {"model", "x_invertible", "gamma", "zeta", "mass_bounds", "lmi",
                            "eq8", "bandwidth", "alpha", "ultimate_bound", "discrete"};

namespace fs = std::filesystem;

class CommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("wg2_verify_command_" + std::to_string(::getpid()) + "_" + info->name());
    fs::create_directories(dir_);
    good_ = Wg2Certificates().front().certificate;
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Write(const std::string& name, const std::string& text) {
    const fs::path path = dir_ / name;
    std::ofstream(path) << text;
    return path.string();
  }
  std::string WriteCertificate(const std::string& name, const Certificate& c) {
    return Write(name, CertificateToJson(c));
  }

  CommandRun Execute(const std::string& args) {
    return RunCommand(WG2_VERIFY_GAINS_EXE, args, (dir_ / "run").string());
  }
  // The good certificate's JSON with one edit.
  std::string Edited(const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json j = nlohmann::json::parse(CertificateToJson(good_));
    edit(j);
    return j.dump(2);
  }
  // Exit 1, and stderr names the certificate file and `field`.
  void ExpectBadInput(const std::string& text, const std::string& field) {
    const std::string path = Write("bad.json", text);
    const CommandRun run = Execute(path);
    EXPECT_EQ(run.exit_code, kExitBadInput) << run.out << run.err;
    EXPECT_NE(run.err.find(path), std::string::npos) << run.err;
    EXPECT_NE(run.err.find(field), std::string::npos) << "field '" << field << "' in: " << run.err;
  }

  fs::path dir_;
  Certificate good_;
};

TEST_F(CommandTest, ExitsZeroForTheWg2Certificate) {
  const CommandRun run = Execute(WriteCertificate("good.json", good_));
  EXPECT_EQ(run.exit_code, kExitCertified) << run.out << run.err;
  EXPECT_EQ(run.out.rfind("CERTIFIED", 0), 0u) << run.out;
  for (const char* id : kIds) EXPECT_NE(run.out.find(std::string("[proven] ") + id + ":"), std::string::npos) << id;
}

TEST_F(CommandTest, JsonReportHasEveryHypothesisWithItsStatus) {
  const CommandRun run = Execute(WriteCertificate("good.json", good_) + " --json");
  ASSERT_EQ(run.exit_code, kExitCertified) << run.err;
  const nlohmann::json report = nlohmann::json::parse(run.out);
  EXPECT_EQ(report["format"], "wg2-verify-report/1");
  EXPECT_TRUE(report["certified"].get<bool>());
  ASSERT_EQ(report["hypotheses"].size(), std::size(kIds));
  for (size_t k = 0; k < std::size(kIds); ++k) {
    EXPECT_EQ(report["hypotheses"][k]["id"], kIds[k]);
    EXPECT_EQ(report["hypotheses"][k]["status"], "proven");
    EXPECT_GT(report["hypotheses"][k]["margin"].get<double>(), 0.0);
  }
  EXPECT_GT(report["zeta_upper"].get<double>(), 0.0);
  EXPECT_GT(report["figures"]["discrete_rho"].get<double>(), 0.0);
}

TEST_F(CommandTest, ProgressGoesToStderr) {
  const CommandRun run = Execute(WriteCertificate("good.json", good_) + " --progress");
  EXPECT_EQ(run.exit_code, kExitCertified);
  EXPECT_NE(run.err.find("[wg2-verify]"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("discrete"), std::string::npos);
}

TEST_F(CommandTest, ExitsThreeAndNamesTheRefutedHypothesisWithItsCounterexample) {
  Certificate c = good_;
  c.zeta_upper *= 0.9;
  c.zeta_lower = std::min(c.zeta_lower, c.zeta_upper);
  const CommandRun run = Execute(WriteCertificate("low_zeta.json", c));
  EXPECT_EQ(run.exit_code, kExitNotCertified) << run.out << run.err;
  EXPECT_NE(run.out.find("[refuted] zeta:"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("counterexample: q = ("), std::string::npos) << run.out;
  EXPECT_NE(run.err.find("not certified"), std::string::npos) << run.err;
  // The same in JSON, with the state.
  const CommandRun json = Execute(WriteCertificate("low_zeta.json", c) + " --json");
  EXPECT_EQ(json.exit_code, kExitNotCertified);
  const nlohmann::json report = nlohmann::json::parse(json.out);
  EXPECT_FALSE(report["certified"].get<bool>());
  EXPECT_EQ(report["hypotheses"][3]["id"], "zeta");
  EXPECT_EQ(report["hypotheses"][3]["status"], "refuted");
  EXPECT_EQ(report["hypotheses"][3]["counterexample"]["dq"].size(), 2u);
}

TEST_F(CommandTest, ExitsThreeWhenTheTimeBudgetRunsOut) {
  const CommandRun run = Execute(WriteCertificate("good.json", good_) + " --time-budget 1e-9");
  EXPECT_EQ(run.exit_code, kExitNotCertified) << run.out << run.err;
  EXPECT_NE(run.out.find("[undecided]"), std::string::npos) << run.out;
}

TEST_F(CommandTest, ExitsThreeForAModelFileChangedAfterDesign) {
  std::string yaml = ReadTextFile(std::string(WG2_SOURCE_DIR) + "/examples/wg2/wg2.yaml");
  const std::string from = "d: 0.085";
  ASSERT_NE(yaml.find(from), std::string::npos);
  yaml.replace(yaml.find(from), from.size(), "d: 0.1");
  const std::string cert = WriteCertificate("good.json", good_);
  const CommandRun same =
      Execute(cert + " --model " + std::string(WG2_SOURCE_DIR) + "/examples/wg2/wg2.yaml");
  EXPECT_EQ(same.exit_code, kExitCertified) << same.out << same.err;
  const CommandRun run = Execute(cert + " --model " + Write("changed.yaml", yaml));
  EXPECT_EQ(run.exit_code, kExitNotCertified) << run.out << run.err;
  EXPECT_NE(run.out.find("[refuted] model:"), std::string::npos) << run.out;
}

// ---- Bad input: exit 1, the file and the field named, never a crash ----

TEST_F(CommandTest, RefusesTruncatedJson) {
  const std::string text = CertificateToJson(good_);
  ExpectBadInput(text.substr(0, text.size() / 2), "not valid JSON");
}

TEST_F(CommandTest, RefusesMalformedJson) {
  ExpectBadInput("{\"format\": \"wg2-ndo-certificate/1\",, }", "not valid JSON");
  ExpectBadInput("", "not valid JSON");
}

TEST_F(CommandTest, RefusesAWrongFormatTag) {
  ExpectBadInput(Edited([](nlohmann::json& j) { j["format"] = "wg2-ndo-certificate/2"; }), "format");
}

TEST_F(CommandTest, RefusesWrongMatrixSizes) {
  ExpectBadInput(Edited([](nlohmann::json& j) { j["Y"].push_back({1.0, 2.0}); }), "Y");
  ExpectBadInput(Edited([](nlohmann::json& j) { j["Gamma_inv"][1].push_back(3.0); }), "Gamma_inv[1]");
  ExpectBadInput(Edited([](nlohmann::json& j) { j["M_star"] = 1.0; }), "M_star");
}

TEST_F(CommandTest, RefusesNaNInEveryJsonSpelling) {
  // JSON has no NaN: the literal is a syntax error (the message shows the field it was read in),
  // and serializers write NaN as null, which is refused by name.
  std::string text = CertificateToJson(good_);
  const std::string key = "\"alpha\": ";
  const size_t at = text.find(key) + key.size();
  text.replace(at, text.find(',', at) - at, "NaN");
  ExpectBadInput(text, "alpha");
  ExpectBadInput(Edited([](nlohmann::json& j) { j["alpha"] = nullptr; }), "alpha: must be a number");
  ExpectBadInput(Edited([](nlohmann::json& j) { j["Y"][0][1] = nullptr; }), "Y[0][1]");
  ExpectBadInput(Edited([](nlohmann::json& j) { j["zeta"]["upper"] = nullptr; }), "zeta.upper");
}

TEST_F(CommandTest, RefusesACertificateForAnotherJointCount) {
  const Certificate three = BuildTestCertificate(ThreeDofPrismaticArm(), [] {
    TestCertificateOptions o;
    o.grid = 21;
    return o;
  }());
  const std::string path = WriteCertificate("three.json", three);
  const CommandRun run = Execute(path);
  EXPECT_EQ(run.exit_code, kExitBadInput) << run.out << run.err;
  EXPECT_NE(run.err.find("workspace.q_min"), std::string::npos) << run.err;
}

// Every number of --time-budget that is not a positive decimal, and inputs that are not files of
// their kind, are option or input errors (exit 1), not a certificate "refused" (exit 3).
TEST_F(CommandTest, RefusesBadBudgetsAndUnreadableInputsAsBadInput) {
  const std::string cert = WriteCertificate("good.json", good_);
  std::string yaml = ReadTextFile(std::string(WG2_SOURCE_DIR) + "/examples/wg2/wg2.yaml");
  yaml.replace(yaml.find("name: wg2"), 9, "name: \"wg\xe9" "2\"");  // Latin-1, not UTF-8
  const std::string latin1 = Write("latin1.yaml", yaml);
  const std::vector<Refusal> refusals = {
      {cert + " --time-budget 0", "--time-budget: must be > 0, got 0"},
      {cert + " --time-budget -1", "--time-budget: must be > 0, got -1"},
      {cert + " --time-budget nan", "--time-budget: 'nan' is not a decimal number"},
      {cert + " --time-budget inf", "--time-budget: 'inf' is not a decimal number"},
      {cert + " --time-budget 0x10", "--time-budget: '0x10' is not a decimal number"},
      {cert + " --time-budget ''", "--time-budget: empty, not a number"},
      {"/dev/zero", "/dev/zero: is not a regular file (a device or a socket), not a certificate"},
      {dir_.string(), dir_.string() + ": is a directory, not a certificate"},
      {cert + " --model /dev/zero", "/dev/zero: is not a regular file (a device or a socket), not a model"},
      {cert + " --model ''", "--model: must not be empty"},
      {cert + " --model " + latin1, latin1 + ":8: name: not valid UTF-8"},
  };
  for (const std::string& unmet : UnmetRefusals(WG2_VERIFY_GAINS_EXE, refusals, (dir_ / "refusal").string())) {
    ADD_FAILURE() << unmet;
  }
}

// A budget beyond the 64-bit nanosecond clock's range (9.2e9 s) once wrapped the deadline into the
// past: every search "ran out of time" and a valid certificate was not certified.
TEST_F(CommandTest, AHugeTimeBudgetStillCertifies) {
  const CommandRun run = Execute(WriteCertificate("good.json", good_) + " --time-budget 1e10");
  EXPECT_EQ(run.exit_code, kExitCertified) << run.out << run.err;
}

TEST_F(CommandTest, RefusesBadOptionsAndFiles) {
  const std::string cert = WriteCertificate("good.json", good_);
  CommandRun run = Execute(cert + " --time-budget -1");
  EXPECT_EQ(run.exit_code, kExitBadInput);
  EXPECT_NE(run.err.find("--time-budget"), std::string::npos) << run.err;
  run = Execute("");
  EXPECT_EQ(run.exit_code, kExitBadInput) << "CERT is required";
  run = Execute(cert + " --no-such-option");
  EXPECT_EQ(run.exit_code, kExitBadInput);
  run = Execute((dir_ / "missing.json").string());
  EXPECT_EQ(run.exit_code, kExitBadInput);
  EXPECT_NE(run.err.find("missing.json"), std::string::npos) << run.err;
  run = Execute(cert + " --model " + Write("bad.yaml", "format: wg2-robot-model/1\nname: [unclosed\n"));
  EXPECT_EQ(run.exit_code, kExitBadInput);
  EXPECT_NE(run.err.find("bad.yaml"), std::string::npos) << run.err;
}

}  // namespace
}  // namespace wg2::testing
