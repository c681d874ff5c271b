#include "drivers/observer_loop.h"

#include <vector>

#include "observer/io/atomic_file.h"

namespace wg2 {
namespace {

// Appends a vector's entries to a flat buffer that becomes a matrix with one column per sample.
void Append(const Eigen::VectorXd& v, std::vector<double>* out) {
  out->insert(out->end(), v.data(), v.data() + v.size());
}

Eigen::MatrixXd ToMatrix(const std::vector<double>& flat, Eigen::Index rows, Eigen::Index cols) {
  return rows == 0 ? Eigen::MatrixXd(0, cols)
                   : Eigen::MatrixXd(Eigen::Map<const Eigen::MatrixXd>(flat.data(), rows, cols));
}

}  // namespace

ObserverRun RunObserver(RobotDriver* driver, NdoXd* ndo) {
  const int n = driver->dof();
  const Eigen::Index extra = static_cast<Eigen::Index>(driver->extra_columns().size());
  RobotSample sample = MakeSample(*driver);
  std::vector<double> t, q, dq, tau, ex, tau_d, tau_fri, tau_int;
  std::vector<std::uint32_t> status;
  while (driver->Read(&sample)) {
    t.push_back(sample.t);
    Append(sample.q, &q);
    Append(sample.dq, &dq);
    Append(sample.tau, &tau);
    Append(sample.extra, &ex);
    if (ndo != nullptr) {
      const NdoOutputXd& out = ndo->Step(sample.t, sample.q, sample.dq, sample.tau);
      driver->Publish(out);
      Append(out.tau_d_hat, &tau_d);
      Append(out.tau_fri_hat, &tau_fri);
      Append(out.tau_int_hat, &tau_int);
      status.push_back(out.status);
    }
  }
  const Eigen::Index samples = static_cast<Eigen::Index>(t.size());
  ObserverRun run;
  run.log.source = "run";
  run.log.dof = n;
  run.log.extra_columns = driver->extra_columns();
  run.log.q = ToMatrix(q, n, samples);
  run.log.dq = ToMatrix(dq, n, samples);
  run.log.tau = ToMatrix(tau, n, samples);
  run.log.extra = ToMatrix(ex, extra, samples);
  run.log.lines.resize(t.size());
  for (size_t k = 0; k < t.size(); ++k) run.log.lines[k] = static_cast<int>(k) + 2;
  if (ndo != nullptr) {
    run.estimates.source = "run";
    run.estimates.t = t;
    run.estimates.tau_d_hat = ToMatrix(tau_d, n, samples);
    run.estimates.tau_fri_hat = ToMatrix(tau_fri, n, samples);
    run.estimates.tau_int_hat = ToMatrix(tau_int, n, samples);
    run.estimates.status = std::move(status);
  }
  run.log.t = std::move(t);
  return run;
}

std::string RecordedLogText(const RecordedLog& log) {
  RecordedLogWriter writer(log.dof, log.extra_columns);
  RobotSample sample;
  for (int k = 0; k < log.samples(); ++k) {
    log.GetSample(k, &sample);
    writer.Add(sample);
  }
  return writer.text();
}

std::string EstimatesText(const EstimatesTable& estimates) {
  const int n = static_cast<int>(estimates.tau_d_hat.rows());
  EstimatesWriter writer(n);
  NdoOutputXd out;
  for (int k = 0; k < estimates.samples(); ++k) {
    out.tau_d_hat = estimates.tau_d_hat.col(k);
    out.tau_fri_hat = estimates.tau_fri_hat.col(k);
    out.tau_int_hat = estimates.tau_int_hat.col(k);
    out.status = estimates.status[k];
    writer.Add(estimates.t[k], out);
  }
  return writer.text();
}

void WriteRecordedLog(const std::string& path, const RecordedLog& log) {
  WriteFileAtomically(path, RecordedLogText(log));
}

void WriteEstimates(const std::string& path, const EstimatesTable& estimates) {
  WriteFileAtomically(path, EstimatesText(estimates));
}

}  // namespace wg2
