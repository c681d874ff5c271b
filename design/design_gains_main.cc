// wg2-design-gains: certified observer gain design (spec sections 7-8), a thin main over
// wg2::DesignGains (design/gain_design.h).
//
//   wg2-design-gains [--model FILE] [--omega-max W | w1,w2,...] [--objective rate|paper]
//                    [--out FILE] [--emit-header FILE.h] [--tol T] [--time-budget S]
//
// Writes the certificate JSON atomically (default wg2-gains.json) and, with --emit-header, the same
// gains as a self-contained C header (observer/io/gain_header.h); prints a summary on stdout;
// progress goes to stderr. Exit codes: 0 certified; 1 bad input or usage; 2 infeasible or not
// certifiable (the message says which constraint blocks and the smallest omega_max that works).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "design/gain_design.h"
#include "observer/io/atomic_file.h"
#include "observer/io/builtin_models.h"
#include "observer/io/certificate_json.h"
#include "observer/io/command_main.h"
#include "observer/io/gain_header.h"
#include "observer/io/input_error.h"
#include "observer/io/model_hash.h"

namespace {

// "20" or "30,60": one cap for every joint or one per joint [rad/s].
std::vector<double> ParseOmega(const std::string& text, int dof) {
  std::vector<double> values;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t end = std::min(text.find(',', begin), text.size());
    const std::string item = text.substr(begin, end - begin);
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (item.empty() || used != item.size()) {
      throw wg2::InputError("", 0, "--omega-max", "'" + item + "' is not a number");
    }
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw wg2::InputError("", 0, "--omega-max", "values must be positive and finite, got '" + item + "'");
    }
    values.push_back(v);
    begin = end + 1;
  }
  if (values.size() != 1 && static_cast<int>(values.size()) != dof) {
    throw wg2::InputError("", 0, "--omega-max",
                          "expected one value or " + std::to_string(dof) + " (one per joint), got " +
                              std::to_string(values.size()));
  }
  return values;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Certified design of the NDO gains (spec section 7): bounds of dM/dt, M_* and m_min "
               "over the workspace, the LMI through Ipopt, and its certification."};
  std::string model_path, omega_text = "20", objective = "rate", out = "wg2-gains.json", header;
  double tol = 1e-4, time_budget = 60.0;
  app.add_option("--model", model_path, "robot model YAML (default: the built-in WG2)");
  app.add_option("--omega-max", omega_text,
                 "bandwidth cap [rad/s]: one value, or one per joint (w1,w2,...); default 20");
  app.add_option("--objective", objective, "rate (spec section 7) or paper (feasp-like)")
      ->check(CLI::IsMember({"rate", "paper"}));
  app.add_option("--out", out, "certificate file (default wg2-gains.json)");
  app.add_option("--emit-header", header,
                 "also write the certified gains as a self-contained C header (wg2_gain_data.h)");
  app.add_option("--tol", tol, "relative tolerance of the workspace bounds (default 1e-4)");
  app.add_option("--time-budget", time_budget,
                 "time limit of each branch-and-bound [s] (default 60)");
  return wg2::RunCommand("wg2-design-gains", app, argc, argv, [&] {
    if (!(tol > 0.0 && tol < 1.0)) throw wg2::InputError("", 0, "--tol", "must be in (0, 1)");
    if (!(time_budget > 0.0) || !std::isfinite(time_budget)) {
      throw wg2::InputError("", 0, "--time-budget", "must be a positive number of seconds");
    }
    if (out.empty()) throw wg2::InputError("", 0, "--out", "must not be empty");
    const wg2::RobotModel model = wg2::LoadModelOrBuiltin(model_path);
    wg2::DesignOptions options;
    options.omega_max = ParseOmega(omega_text, model.dof());
    options.objective =
        objective == "paper" ? wg2::DesignObjective::kPaper : wg2::DesignObjective::kRate;
    options.tol = tol;
    options.time_budget_seconds = time_budget;
    options.progress = true;
    const wg2::DesignResult result = wg2::DesignGains(model, options);
    std::cout << wg2::DesignSummary(result);
    if (result.status != wg2::DesignStatus::kCertified) {
      std::fprintf(stderr, "wg2-design-gains: %s\n", result.message.c_str());
      return wg2::kExitInfeasibleDesign;
    }
    wg2::WriteCertificateFile(out, result.certificate);
    std::cout << "  certificate: " << out << "\n";
    if (!header.empty()) {
      // The header names the certificate by the SHA-256 of the file's bytes as written.
      wg2::WriteGainHeader(header, model, result.certificate, wg2::Sha256Hex(wg2::ReadTextFile(out)));
      std::cout << "  C header: " << header << "\n";
    }
    return wg2::kExitOk;
  });
}
