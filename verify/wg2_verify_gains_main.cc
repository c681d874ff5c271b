// wg2-verify-gains CERT [--model FILE] [--json] [--time-budget S] [--progress]
// Re-proves every hypothesis of a gain certificate (verify/verify_certificate.h) for the model (the
// built-in WG2 unless --model is given). docs/conventions.md section 8 exit codes: 0 every hypothesis proven,
// 3 one is refuted or undecided (each failure printed with its reason and counterexample state),
// 1 bad input or usage (file, field and reason printed).
#include <algorithm>
#include <cmath>
#include <exception>
#include <iostream>
#include <string>

#include "observer/io/builtin_models.h"
#include "observer/io/certificate_json.h"
#include "observer/io/command_main.h"
#include "observer/io/input_error.h"
#include "observer/parallel_for.h"
#include "verify/report_json.h"
#include "verify/verify_certificate.h"

int main(int argc, char** argv) {
  wg2::CommandLine command_line{"Independently re-prove every hypothesis of an NDO gain certificate (docs/conventions.md sections 6 and 8, docs/design.md)."};
  std::string certificate_path, model_path;
  bool json = false, progress = false;
  double budget = wg2::VerifyOptions{}.time_budget_seconds;
  int threads = wg2::DefaultThreads();
  command_line.AddOption("CERT", certificate_path, "certificate file (wg2-ndo-certificate/1 JSON)").Required();
  command_line.AddOption("--model", model_path, "robot model file (default: the built-in WG2)");
  command_line.AddFlag("--json", json, "print the report as JSON (wg2-verify-report/1) on stdout");
  command_line.AddOption("--time-budget", budget, "bound on the proof work [s]").Positive();
  command_line.AddOption("--threads", threads,
                         "threads of the searches (default: the machine's cores); the report is the same for any count")
      .Positive()
      .AtMost(wg2::kMaxThreads);
  command_line.AddFlag("--progress", progress, "progress lines on stderr");
  return wg2::RunCommand("wg2-verify-gains", command_line, argc, argv, [&] {
    const wg2::RobotModel model = wg2::LoadModelOrBuiltin(model_path);
    const wg2::Certificate certificate = wg2::LoadCertificateFile(certificate_path);
    if (certificate.dof() != model.dof()) {
      throw wg2::InputError(certificate_path, 0, "workspace.q_min",
                            "the certificate is for " + std::to_string(certificate.dof()) +
                                " joints; the model '" + model.name + "' has " +
                                std::to_string(model.dof()));
    }
    wg2::VerifyOptions options;
    options.time_budget_seconds = budget;
    options.progress = progress;
    options.threads = threads;
    wg2::VerifyReport report;
    try {
      report = wg2::VerifyCertificate(model, certificate, options);
    } catch (const wg2::InputError&) {
      throw;
    } catch (const std::exception& e) {
      // Not bad input, and nothing was proven: the certificate is not accepted.
      std::cerr << "wg2-verify-gains: verification failed: " << e.what() << "\n";
      return wg2::kExitNotCertified;
    }
    std::cout << (json ? wg2::VerifyReportToJson(report) : report.Summary());
    if (!report.AllProven() && !json) {
      std::cerr << "wg2-verify-gains: " << certificate_path << ": not certified\n";
    }
    return report.AllProven() ? wg2::kExitOk : wg2::kExitNotCertified;
  });
}
