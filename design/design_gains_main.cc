// wg2-design-gains: certified observer gain design (docs/design.md), a thin main over
// wg2::DesignGains (design/gain_design.h).
//
//   wg2-design-gains [--model FILE] [--omega-max W | w1,w2,...] [--objective rate|paper]
//                    [--form card|direct] [--cap-margin F] [--threads N]
//                    [--out FILE] [--emit-header FILE.h] [--tol T] [--time-budget S]
//
// Writes the certificate JSON (default wg2-gains.json) and, with --emit-header, the same gains as a
// self-contained C header (observer/io/gain_header.h), both checked before the design and written
// together or not at all (observer/io/output_files.h); prints a summary on stdout;
// progress goes to stderr. Exit codes: 0 certified; 1 bad input or usage; 2 infeasible or not
// certifiable (the message says which constraint blocks and the smallest omega_max that works).
// "Certified" means the run-time will run the gains: before anything is written, the certificate
// goes through the gate every driver uses (verify/certificate_gate.h: the model's SHA-256 and the
// independent verification of every hypothesis, the discrete-time one at the model's rate_hz among
// them); a refused design exits 2 with the gate's reasons, writes nothing and, when the rate limits
// the bandwidth, names the largest caps that the gate accepts at this rate.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "design/ceres_logging.h"
#include "design/gain_design.h"
#include "design/gated_design.h"
#include "observer/io/builtin_models.h"
#include "observer/io/certificate_json.h"
#include "observer/io/command_main.h"
#include "observer/io/gain_header.h"
#include "observer/io/input_error.h"
#include "observer/io/model_hash.h"
#include "observer/io/output_files.h"
#include "observer/format.h"
#include "observer/parallel_for.h"
#include "verify/certificate_gate.h"
#include "verify/verify_certificate.h"

namespace {

// "20" or "30,60": one cap for every joint or one per joint [rad/s] (each value already a positive
// number: the option checks that).
std::vector<double> CapsPerJoint(const std::vector<double>& values, int dof) {
  if (values.size() != 1 && static_cast<int>(values.size()) != dof) {
    throw wg2::InputError("", 0, "--omega-max",
                          "expected one value or " + std::to_string(dof) + " (one per joint), got " +
                              std::to_string(values.size()));
  }
  return values;
}

std::string Caps(const std::vector<double>& omega) {
  std::string text;
  for (std::size_t i = 0; i < omega.size(); ++i) text += (i ? "," : "") + wg2::FormatNumber(omega[i], 4);
  return text;
}

bool RefusedForTheRate(const wg2::GateResult& gate) {
  if (!gate.report) return false;
  const wg2::HypothesisResult* discrete = gate.report->Find("discrete");
  return discrete != nullptr && discrete->status != wg2::HypothesisStatus::kProven;
}

// When the rate limits the bandwidth: the caps that work at rate_hz. Tried in turn, each designed
// and gated again: every cap clipped at 98% of what the discrete criterion allows (caps already
// below stay), then all caps scaled so that the fastest mode L_eigenvalue_max sits there (eig(L)
// scales with the caps). The message names the first the gate accepts, or says none was.
std::string RateAdvice(const wg2::RobotModel& model, const wg2::DesignOptions& options,
                       const wg2::DesignResult& refused, const wg2::VerifyOptions& verify) {
  const double limit = wg2::MaxStepBandwidth() * model.rate_hz;
  // The fastest mode attained (the direct form states a range widened from it).
  const double lambda_max = refused.certification.L_attained_max;
  std::string text = "at rate_hz " + wg2::FormatNumber(model.rate_hz, 6) +
                     " the observer's fastest mode may be at most " + wg2::FormatNumber(limit, 4) +
                     " rad/s (backward Euler; verify/README.md, \"The discrete criterion\"); these "
                     "caps give " + wg2::FormatNumber(lambda_max, 4) + " rad/s";
  std::vector<std::vector<double>> candidates(2, options.omega_max);
  for (double& w : candidates[0]) w = std::min(w, 0.98 * limit);
  if (lambda_max > 0.0 && std::isfinite(lambda_max)) {
    for (double& w : candidates[1]) w *= 0.98 * limit / lambda_max;
  } else {
    candidates.pop_back();
  }
  for (const std::vector<double>& caps : candidates) {
    wg2::DesignOptions retry_options = options;
    retry_options.omega_max = caps;
    retry_options.progress = false;
    if (wg2::DesignAndGate(model, retry_options, verify).accepted()) {
      return text + "; caps that work at this rate: --omega-max " + Caps(caps) +
             " (certified and accepted by the gate)";
    }
  }
  return text + "; neither --omega-max " + Caps(candidates[0]) +
         (candidates.size() > 1 ? " nor " + Caps(candidates[1]) : std::string()) +
         " was certified at this rate: lower the caps or raise rate_hz";
}

}  // namespace

int main(int argc, char** argv) {
  wg2::QuietCeresLogging(argv[0]);
  wg2::CommandLine command_line{"Certified design of the NDO gains (docs/design.md): bounds of dM/dt, M_* and m_min "
                                "over the workspace, the LMI through Ipopt, and its certification."};
  std::string model_path, objective = "rate", form = "card", out = "wg2-gains.json", header;
  std::vector<double> omega_max = {20.0};
  double tol = 1e-4, time_budget = 60.0, cap_margin = 0.0;
  int threads = wg2::DefaultThreads();
  command_line.AddOption("--model", model_path, "robot model YAML (default: the built-in WG2)");
  command_line.AddOption("--omega-max", omega_max,
                         "bandwidth cap [rad/s]: one value, or one per joint (w1,w2,...); default 20")
      .Delimiter(',')
      .Positive()
      .AtMost(wg2::kMaxOmegaMax);
  command_line.AddOption("--objective", objective, "rate (docs/design.md) or paper (feasp-like)")
      .Choices({"rate", "paper"});
  command_line.AddOption("--form", form,
                         "card (the card's LMI, default) or direct (Y + Y^T - dM/dt - 2 alpha M(q) >= 0 on "
                         "the workspace: fits arms whose M spreads; docs/design.md)")
      .Choices({"card", "direct"});
  command_line.AddOption("--out", out, "certificate file (default wg2-gains.json)");
  command_line.AddOption("--emit-header", header,
                         "also write the certified gains as a self-contained C header (wg2_gain_data.h)");
  command_line.AddOption("--threads", threads,
                         "threads of the branch-and-bound searches (default: the machine's cores); the "
                         "certificate is the same for any count")
      .Positive()
      .AtMost(wg2::kMaxThreads);
  command_line.AddOption("--tol", tol, "relative tolerance of the workspace bounds (default 1e-4)")
      .Positive()
      .Below(1.0);
  command_line.AddOption("--cap-margin", cap_margin,
                         "direct form: design Y below (1 - F) W M(q) W, a margin that the proof of the "
                         "bandwidth cap resolves where the cap is flat, e.g. 0.1 for a wrist whose "
                         "armature dominates M (docs/design.md 3c); default 0")
      .NonNegative()
      .AtMost(0.5);
  command_line.AddOption("--time-budget", time_budget,
                         "time limit of the design's searches together [s] (default 60; the gate's "
                         "verification of a design has as much again)")
      .Positive();
  return wg2::RunCommand("wg2-design-gains", command_line, argc, argv, [&] {
    if (out.empty()) throw wg2::InputError("", 0, "--out", "must not be empty");
    // Both outputs are checked before the design, and written together or not at all.
    wg2::OutputFiles outputs;
    outputs.Input("--model", model_path);
    outputs.Output("--out", out);
    outputs.Output("--emit-header", header);
    const wg2::RobotModel model = wg2::LoadModelOrBuiltin(model_path);
    wg2::DesignOptions options;
    options.omega_max = CapsPerJoint(omega_max, model.dof());
    options.objective =
        objective == "paper" ? wg2::DesignObjective::kPaper : wg2::DesignObjective::kRate;
    options.form = form == "direct" ? wg2::DesignForm::kDirect : wg2::DesignForm::kCard;
    if (options.form == wg2::DesignForm::kDirect && options.objective != wg2::DesignObjective::kRate) {
      throw wg2::InputError("", 0, "--form", "'direct' is designed with --objective rate (maximize alpha)");
    }
    if (cap_margin > 0.0 && options.form != wg2::DesignForm::kDirect) {
      throw wg2::InputError("", 0, "--cap-margin", "a designed margin below the cap is the direct form's (--form direct)");
    }
    options.cap_margin = cap_margin;
    options.tol = tol;
    options.time_budget_seconds = time_budget;
    options.threads = threads;
    options.progress = true;
    // The gate the drivers use, before anything is written: a certificate it refuses is no design.
    wg2::VerifyOptions verify;
    verify.time_budget_seconds = time_budget;
    verify.threads = threads;
    const wg2::GatedDesign design = wg2::DesignAndGate(model, options, verify);
    const wg2::DesignResult& result = design.result;
    std::string summary = wg2::DesignSummary(result);
    if (result.status == wg2::DesignStatus::kCertified && !design.gate.accepted()) {
      // The design's own status would read "certified": what the user gets is a refusal.
      summary.replace(0, summary.find('\n'), "wg2-design-gains: designed, refused by the gate");
    }
    std::cout << summary;
    if (result.status != wg2::DesignStatus::kCertified) {
      std::fprintf(stderr, "wg2-design-gains: %s\n", result.message.c_str());
      return wg2::kExitInfeasibleDesign;
    }
    const wg2::GateResult& gate = design.gate;
    if (!gate.accepted()) {
      std::string message = "not certified: the certificate gate (the verification every driver "
                            "runs) refuses these gains, so the observer would not run them:";
      for (const std::string& reason : gate.reasons) message += "\n  " + reason;
      if (RefusedForTheRate(gate)) message += "\n" + RateAdvice(model, options, result, verify);
      std::fprintf(stderr, "wg2-design-gains: %s\n", message.c_str());
      return wg2::kExitInfeasibleDesign;
    }
    std::cout << "  gate: accepted (model SHA-256 and every hypothesis proven by verify)\n";
    const std::string certificate_text = wg2::CertificateToJson(result.certificate);
    outputs.Write(out, certificate_text);
    if (!header.empty()) {
      // The header names the certificate by the SHA-256 of the file's bytes as written.
      outputs.Write(header, wg2::GainHeaderText(model, result.certificate,
                                                wg2::Sha256Hex(certificate_text), header));
    }
    outputs.Commit();
    std::cout << "  certificate: " << out << "\n";
    if (!header.empty()) std::cout << "  C header: " << header << "\n";
    return wg2::kExitOk;
  });
}
