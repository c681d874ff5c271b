#include "verify/report_json.h"

#include <cmath>

#include <nlohmann/json.hpp>

namespace wg2 {
namespace {

using Json = nlohmann::json;

Json Number(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

Json Vector(const Eigen::VectorXd& v) {
  Json out = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(Number(v(i)));
  return out;
}

}  // namespace

std::string VerifyReportToJson(const VerifyReport& report) {
  const VerifyFigures& f = report.figures;
  Json figures = {
      {"sigma_min_X", Number(f.sigma_min_X)},
      {"inverse_residual", Number(f.inverse_residual)},
      {"zeta_lower", Number(f.zeta_lower)},
      {"zeta_state", {{"q", Vector(f.zeta_state_q)}, {"dq", Vector(f.zeta_state_dq)}}},
      {"m_lower", Number(f.m_lower)},
      {"lmi_margin", Number(f.lmi_margin)},
      {"eq8_margin", Number(f.eq8_margin)},
      {"L_eigenvalues",
       {{"lower", Number(f.L_min_lower)},
        {"upper", Number(f.L_max_upper)},
        {"min_attained", Number(f.L_min_attained)},
        {"max_attained", Number(f.L_max_attained)}}},
      {"alpha_lmi", Number(f.alpha_lmi)},
      {"alpha_direct", Number(f.alpha_direct)},
      {"alpha_direct_attained", Number(f.alpha_direct_attained)},
      {"ultimate_bound_per_kappa", Number(f.ultimate_bound_per_kappa)},
      {"discrete_rho", Number(f.discrete_rho)},
      {"discrete_alpha", Number(f.discrete_alpha)},
      {"discrete_step_bandwidth", Number(f.discrete_step_bandwidth)},
      {"cells", f.cells},
  };
  Json hypotheses = Json::array();
  for (const HypothesisResult& h : report.results) {
    Json item = {{"id", h.id},
                 {"title", h.title},
                 {"status", ToString(h.status)},
                 {"reason", h.reason},
                 {"margin", Number(h.margin)}};
    if (h.counterexample_q.size()) {
      item["counterexample"] = {{"q", Vector(h.counterexample_q)}, {"dq", Vector(h.counterexample_dq)}};
    }
    hypotheses.push_back(item);
  }
  const Json root = {{"format", kVerifyReportFormat},
                     {"certified", report.AllProven()},
                     {"seconds", Number(report.seconds)},
                     {"zeta_upper", Number(report.zeta_upper)},
                     {"alpha_proven", Number(report.alpha_proven)},
                     {"figures", figures},
                     {"hypotheses", hypotheses}};
  return root.dump(2) + "\n";
}

}  // namespace wg2
