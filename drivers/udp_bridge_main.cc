// wg2-observer-udp: the certified observer as a UDP real-time bridge (drivers/udp_bridge.h; datagram
// byte tables in README.md, "The UDP real-time bridge").
//
//   wg2-observer-udp --cert CERT [--model FILE] [--listen HOST:PORT] [--peer HOST:PORT]
//                    [--timeout-ms MS] [--stats FILE] [--stats-interval S] [--duration S]
//                    [--friction-form F] [--friction-placement P] [--verify-budget S] [--realtime PRIO]
//
// Binds to loopback (127.0.0.1:47000) by default. Events (peer locked, gaps, timeouts, restarts) go to
// stderr, one JSON line of statistics per interval to stderr or appended to --stats FILE. Stops
// cleanly on SIGINT/SIGTERM (or after --duration) with a final statistics line.
// Exit codes: 0 stopped cleanly; 1 bad input (options, model, a refused certificate, cannot bind).
#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include "drivers/commands.h"
#include "drivers/udp_bridge.h"
#include "observer/io/builtin_models.h"
#include "observer/io/certificate_json.h"
#include "observer/io/command_main.h"
#include "observer/io/input_error.h"
#include "observer/io/output_files.h"
#include "verify/certificate_gate.h"

namespace {

// The longest run --duration asks for [s]: about 30 years.
constexpr double kMaxBridgeDuration = 1e9;

std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");

void OnSignal(int) { g_stop.store(true); }

void InstallSignalHandlers() {
  struct sigaction action {};
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: poll(2) returns at once with EINTR
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

// The command's options as parsed.
struct ServeArgs {
  std::string cert_path, model_path, listen = "127.0.0.1:47000", peer, stats_path, form, placement;
  double timeout_ms = 100.0, stats_interval = 1.0, duration = 0.0, verify_budget = 120.0;
  int realtime_priority = 0;
};

wg2::UdpBridgeOptions BridgeOptions(const ServeArgs& args) {
  wg2::UdpBridgeOptions options;
  options.listen = wg2::ParseUdpEndpoint(args.listen, "--listen", true);
  if (!args.peer.empty()) options.peer = wg2::ParseUdpEndpoint(args.peer, "--peer", true);
  // The numbers' ranges are checked by the options themselves (main()).
  options.timeout_seconds = args.timeout_ms * 1e-3;
  options.stats_interval_seconds = args.stats_interval;
  if (!args.form.empty()) {
    options.observer.friction_form = wg2::ParseFrictionForm(args.form, "--friction-form");
  }
  if (!args.placement.empty()) {
    options.observer.friction_placement =
        wg2::ParseFrictionPlacement(args.placement, "--friction-placement");
  }
  return options;
}

// The certificate's gains, which must pass the gate, and the bridge serving them.
struct ServedObserver {
  wg2::CertifiedGains gains;
  std::unique_ptr<wg2::UdpBridge> bridge;
};

ServedObserver MakeBridge(const ServeArgs& args, const wg2::UdpBridgeOptions& options) {
  const wg2::RobotModel model = wg2::LoadModelOrBuiltin(args.model_path);
  const wg2::Certificate certificate = wg2::LoadCertificateFile(args.cert_path);
  wg2::VerifyOptions verify;
  verify.time_budget_seconds = args.verify_budget;
  const wg2::CertifiedGains gains = wg2::RequireCertifiedGains(model, certificate, args.cert_path, verify);
  try {
    return {gains, std::make_unique<wg2::UdpBridge>(gains, options)};
  } catch (const std::invalid_argument& e) {
    throw wg2::InputError(args.cert_path, 0, "", e.what());
  }
}

int Serve(const ServeArgs& args) {
  const wg2::UdpBridgeOptions options = BridgeOptions(args);
  // The statistics file is appended to as the bridge runs: checked before the verification, and
  // never one of the files the bridge reads.
  wg2::OutputFiles files;
  files.Input("--cert", args.cert_path);
  files.Input("--model", args.model_path);
  files.Append("--stats", args.stats_path);
  const ServedObserver served = MakeBridge(args, options);
  const wg2::CertifiedGains& gains = served.gains;
  wg2::UdpBridge* bridge = served.bridge.get();
  int stats_fd = 2;
  if (!args.stats_path.empty()) {
    stats_fd = ::open(args.stats_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (stats_fd < 0) {
      throw wg2::InputError(args.stats_path, 0, "--stats", std::string("cannot open: ") + std::strerror(errno));
    }
  }
  if (args.realtime_priority > 0) {
    std::string why;
    if (!wg2::EnterRealtimeScheduling(args.realtime_priority, &why)) {
      std::fprintf(stderr, "wg2-observer-udp: warning: real-time scheduling not fully set up: %s\n",
                   why.c_str());
    }
  }
  InstallSignalHandlers();
  std::fprintf(stderr,
               "wg2-observer-udp: certificate %s verified (alpha %g 1/s, rate %g Hz, %d joints); "
               "listening on %s, answering %s\n",
               args.cert_path.c_str(), gains.certificate().alpha, gains.rate_hz(), gains.dof(),
               bridge->local_endpoint().ToString().c_str(),
               options.peer ? options.peer->ToString().c_str() : "the first valid sender");
  wg2::UdpBridgeRunOptions run;
  run.stats_fd = stats_fd;
  run.duration_seconds = args.duration;
  bridge->Run(g_stop, run);
  const wg2::UdpBridgeCounters& c = bridge->core().counters();
  std::fprintf(stderr, "wg2-observer-udp: stopped: %llu received, %llu answered, %llu dropped\n",
               static_cast<unsigned long long>(c.received), static_cast<unsigned long long>(c.answered),
               static_cast<unsigned long long>(c.dropped_total()));
  if (stats_fd != 2) ::close(stats_fd);
  return wg2::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  wg2::CommandLine command_line{"Serve the certified nonlinear disturbance observer over UDP: joint-state datagrams in, "
                                "estimate datagrams out (README.md, section \"The UDP real-time bridge\")."};
  ServeArgs args;
  command_line.AddOption("--cert", args.cert_path, "gain certificate JSON").Required();
  command_line.AddOption("--model", args.model_path, "robot model YAML (default: the built-in WG2)");
  command_line.AddOption("--listen", args.listen, "HOST:PORT to bind (port 0: any free port)").ShowDefault();
  command_line.AddOption("--peer", args.peer,
                         "HOST:PORT of the only sender answered (port 0: any port of HOST); default: the first "
                         "valid sender is locked in");
  command_line.AddOption("--timeout-ms", args.timeout_ms, "silence after which the stream times out [ms]")
      .ShowDefault()
      .Positive();
  command_line.AddOption("--stats", args.stats_path,
                         "append the statistics lines (JSON) to this file instead of stderr");
  command_line.AddOption("--stats-interval", args.stats_interval, "statistics interval [s]").ShowDefault().Positive();
  // Not given (0 inside): until stopped; given, a positive number of seconds (0 or nan would run
  // forever), at most kMaxBridgeDuration (a value beyond it, 1e300, is a typo, not a run length).
  command_line.AddOption("--duration", args.duration,
                         "stop after this many seconds (default: run until SIGINT/SIGTERM)")
      .Positive()
      .AtMost(kMaxBridgeDuration);
  command_line.AddOption("--friction-form", args.form, "original, simplified, smooth (default: the model's)");
  command_line.AddOption("--friction-placement", args.placement, "inside or after (default: the model's)");
  command_line.AddOption("--verify-budget", args.verify_budget, "time budget of the certificate's verification [s]")
      .ShowDefault()
      .Positive();
  command_line.AddOption("--realtime", args.realtime_priority,
                         "lock memory and run under SCHED_FIFO at this priority (1-99); a warning if not allowed")
      .Range(1, 99);
  return wg2::RunCommand("wg2-observer-udp", command_line, argc, argv, [&] { return Serve(args); });
}
