// The certificate file: round trip, and a named refusal for every kind of bad input.
#include "observer/io/certificate_json.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <Eigen/LU>
#include <nlohmann/json.hpp>

#include "observer/io/atomic_file.h"
#include "observer/io/input_error.h"

namespace wg2 {
namespace {

Certificate SampleCertificate() {
  Certificate c;
  c.model_name = "wg2";
  c.model_sha256 = std::string(64, 'a');
  c.q_min = {-1.5, -1.0};
  c.q_max = {1.5, 1.0};
  c.dq_max = {2.0, 2.0};
  c.rate_hz = 1000;
  c.zeta_upper = 4.2621e-4;
  c.zeta_lower = 4.2620e-4;
  c.M_star = Eigen::Matrix2d{{0.0343, 0.0002}, {0.0002, 0.0013}};
  c.m_min = 0.0012;
  c.omega_max = {20, 20};
  c.alpha = 17.6;
  c.Y = Eigen::Matrix2d{{0.68, 0.003}, {0.003, 0.024}};
  c.X = c.Y.inverse();
  c.Gamma = 2 * c.alpha * c.X.transpose() * c.M_star * c.X;
  c.Gamma_inv = c.Gamma.inverse();
  c.lmi_min_eigenvalue = 1e-9;
  c.L_eigenvalue_min = 18.1;
  c.L_eigenvalue_max = 20.0;
  c.ultimate_bound_per_kappa = 0.3;
  c.solver = {"ipopt", "Solve_Succeeded", 42, 0.25};
  return c;
}

std::string Field(const std::string& text) {
  try {
    ParseCertificateJson(text, "cert.json");
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "cert.json");
    return e.field().empty() ? std::string("(syntax) ") + e.what() : e.field();
  }
  ADD_FAILURE() << "accepted: " << text.substr(0, 200);
  return "";
}

std::string Edited(const std::function<void(nlohmann::json&)>& edit) {
  nlohmann::json j = nlohmann::json::parse(CertificateToJson(SampleCertificate()));
  edit(j);
  return j.dump();
}

TEST(CertificateJson, RoundTripsExactly) {
  const Certificate c = SampleCertificate();
  const Certificate back = ParseCertificateJson(CertificateToJson(c), "mem");
  EXPECT_EQ(back.model_sha256, c.model_sha256);
  EXPECT_EQ(back.q_min, c.q_min);
  EXPECT_EQ(back.omega_max, c.omega_max);
  EXPECT_EQ(back.zeta_upper, c.zeta_upper);
  EXPECT_EQ(back.alpha, c.alpha);
  EXPECT_TRUE(back.Y == c.Y);
  EXPECT_TRUE(back.X == c.X);
  EXPECT_TRUE(back.Gamma == c.Gamma);
  EXPECT_TRUE(back.Gamma_inv == c.Gamma_inv);
  EXPECT_EQ(back.solver.iterations, 42);
  EXPECT_EQ(CertificateToJson(back), CertificateToJson(c));
}

TEST(CertificateJson, HasTheSpecFields) {
  const nlohmann::json j = nlohmann::json::parse(CertificateToJson(SampleCertificate()));
  for (const char* key : {"format", "model", "workspace", "rate_hz", "zeta", "M_star", "m_min",
                          "omega_max", "alpha", "Y", "X", "Gamma", "Gamma_inv",
                          "lmi_min_eigenvalue", "solver"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["format"], "wg2-ndo-certificate/1");
  EXPECT_TRUE(j["Y"][0].is_array()) << "matrices are arrays of rows";
}

TEST(CertificateJson, AcceptsOneOmegaForAllJoints) {
  const Certificate c =
      ParseCertificateJson(Edited([](nlohmann::json& j) { j["omega_max"] = 15; }), "mem");
  EXPECT_EQ(c.omega_max, (std::vector<double>{15, 15}));
}

TEST(CertificateJsonRefuses, TruncatedAndMalformedText) {
  const std::string text = CertificateToJson(SampleCertificate());
  EXPECT_NE(Field(text.substr(0, text.size() / 2)).find("not valid JSON"), std::string::npos);
  EXPECT_NE(Field("{\"format\": NaN}").find("not valid JSON"), std::string::npos);
  EXPECT_NE(Field("").find("not valid JSON"), std::string::npos);
  EXPECT_EQ(Field("[1, 2]"), "(document)");
}

TEST(CertificateJsonRefuses, WrongFormatTag) {
  EXPECT_EQ(Field(Edited([](auto& j) { j["format"] = "wg2-ndo-certificate/0"; })), "format");
  EXPECT_EQ(Field(Edited([](auto& j) { j.erase("format"); })), "format");
}

TEST(CertificateJsonRefuses, WrongMatrixSizes) {
  EXPECT_EQ(Field(Edited([](auto& j) { j["Y"].push_back({1, 2}); })), "Y");
  EXPECT_EQ(Field(Edited([](auto& j) { j["X"][1].push_back(3); })), "X[1]");
  EXPECT_EQ(Field(Edited([](auto& j) { j["Gamma"] = 1.0; })), "Gamma");
  EXPECT_EQ(Field(Edited([](auto& j) { j["workspace"]["dq_max"] = {2.0}; })), "workspace.dq_max");
  EXPECT_EQ(Field(Edited([](auto& j) { j["omega_max"] = {1, 2, 3}; })), "omega_max");
}

TEST(CertificateJsonRefuses, NonFiniteOrNonNumbers) {
  EXPECT_EQ(Field(Edited([](auto& j) { j["Y"][0][1] = nullptr; })), "Y[0][1]");
  EXPECT_EQ(Field(Edited([](auto& j) { j["alpha"] = "fast"; })), "alpha");
  EXPECT_EQ(Field(Edited([](auto& j) { j["zeta"]["upper"] = true; })), "zeta.upper");
  // 1e999 does not fit a double: the parser refuses it rather than making it infinite.
  std::string text = Edited([](auto& j) { j["m_min"] = 12345.0; });
  text.replace(text.find("12345.0"), 7, "1e999");
  EXPECT_NE(Field(text).find("number overflow"), std::string::npos);
}

TEST(CertificateJsonRefuses, BadWorkspaceHashAndSolver) {
  EXPECT_EQ(Field(Edited([](auto& j) { j["workspace"]["q_min"][0] = 2.0; })), "workspace");
  EXPECT_EQ(Field(Edited([](auto& j) { j["workspace"]["dq_max"][1] = 0.0; })),
            "workspace.dq_max[1]");
  EXPECT_EQ(Field(Edited([](auto& j) { j["model"]["sha256"] = "abc"; })), "model.sha256");
  EXPECT_EQ(Field(Edited([](auto& j) { j["rate_hz"] = -1; })), "rate_hz");
  EXPECT_EQ(Field(Edited([](auto& j) { j["solver"]["iterations"] = 1.5; })), "solver.iterations");
  EXPECT_EQ(Field(Edited([](auto& j) { j.erase("solver"); })), "solver");
  EXPECT_EQ(Field(Edited([](auto& j) { j["objective"] = "fastest"; })), "objective");
}

// Issue 15: with the last duplicate winning, a certificate could carry two Y and be certified on
// the one a reader does not see. Refused at any depth, naming the key, as the YAML loader does.
TEST(CertificateJsonRefuses, ADuplicatedKeyAtAnyDepth) {
  const std::string text = CertificateToJson(SampleCertificate());
  const auto with = [&text](const std::string& key, const std::string& insert) {
    std::string edited = text;
    edited.insert(edited.find(key), insert);
    return edited;
  };
  EXPECT_EQ(Field(with("\"Y\"", "\"Y\": [[1, 0], [0, 1]], ")), "Y");
  EXPECT_EQ(Field(with("\"rate_hz\"", "\"rate_hz\": 500, ")), "rate_hz");
  EXPECT_EQ(Field(with("\"upper\"", "\"upper\": 1, ")), "zeta.upper");
  EXPECT_EQ(Field(with("\"sha256\"", "\"sha256\": \"x\", ")), "model.sha256");
  try {
    ParseCertificateJson(with("\"Y\"", "\"Y\": 0, "), "cert.json");
    ADD_FAILURE() << "accepted two Y";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "cert.json: Y: appears twice (each key once per object)");
  }
  // The same key in different objects is no duplicate (both "name": model.name, solver.name).
  EXPECT_NO_THROW(ParseCertificateJson(text, "cert.json"));
}

TEST(AtomicFile, ADirectoryIsNotReadAsAnEmptyFile) {
  const std::string dir = std::filesystem::temp_directory_path().string();
  try {
    ReadTextFile(dir);
    FAIL() << "read a directory";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), dir);
    EXPECT_NE(e.reason().find("is a directory"), std::string::npos) << e.what();
  }
  try {
    LoadCertificateFile(dir);
    FAIL() << "read a directory";
  } catch (const InputError& e) {
    EXPECT_NE(e.reason().find("is a directory"), std::string::npos) << e.what();
  }
}

TEST(AtomicFile, ReplacesTheTargetAndLeavesNoTemporary) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "wg2_atomic_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "cert.json").string();
  WriteCertificateFile(path, SampleCertificate());
  WriteFileAtomically(path, "second");
  EXPECT_EQ(ReadTextFile(path), "second");
  int entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1);
  std::filesystem::remove_all(dir);
}

TEST(AtomicFile, FailedWriteNamesTheFile) {
  try {
    WriteFileAtomically("/nonexistent-dir/cert.json", "x");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "/nonexistent-dir/cert.json");
  }
}

}  // namespace
}  // namespace wg2
