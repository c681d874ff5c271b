// wg2-udp-soak: the robot's side of the UDP bridge for a soak run (examples/udp/soak.sh): sends the
// joint states of a simulated WG2 run to a running wg2-observer-udp at the loop rate, on an absolute
// schedule (clock_nanosleep), and measures every answer's round-trip time. An answer later than the
// deadline (default 1 ms, one period at 1 kHz) or missing is a deadline miss. Not a test: the figures
// depend on the machine; the tests of the bridge are tests/drivers/udp_*_test.cc.
//
//   wg2-udp-soak [--connect HOST:PORT] [--duration S] [--rate HZ] [--deadline-ms MS] [--realtime PRIO]
//
// Prints a summary and one JSON line: sent, answered, RTT p50/p99/p99.9/max [us], deadline misses,
// unanswered, and the send-schedule lateness p99/max [us]. Exits 1 (naming --connect) when not one
// state was answered: nothing listens there, or not a bridge for this joint count.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "drivers/simulated_robot.h"
#include "drivers/udp_bridge.h"
#include "drivers/udp_datagram.h"
#include "observer/format.h"
#include "observer/io/builtin_models.h"
#include "observer/io/command_main.h"
#include "observer/io/input_error.h"

namespace {

std::int64_t NowNs() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(q * v.size())) - 1);
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

struct SoakOptions {
  std::string connect = "127.0.0.1:47000";
  double duration = 60.0, rate_hz = 1000.0, deadline_ms = 1.0;
  int realtime_priority = 0;
};

// The bounds of a soak run. The states are simulated and encoded before the clock starts (176 bytes
// each, 24 more for their answers), so their count bounds the memory: at most an hour at 1 kHz
// (about 720 MB). A loopback round trip takes tens of microseconds, so no schedule faster than
// 100 kHz can be kept; the simulated robot runs at most 1e6 s.
constexpr double kMaxSoakRateHz = 1e5;
constexpr double kMaxSoakDuration = 1e6;  // [s]
constexpr double kMaxSoakStates = 3.6e6;

// Refuses a schedule that cannot run: one whose first period already outlasts the run (it would
// send one state and sleep past --duration), or one of more states than kMaxSoakStates.
void CheckSchedule(const SoakOptions& options) {
  const double period = 1.0 / options.rate_hz;
  if (period > options.duration) {
    throw wg2::InputError("", 0, "--rate",
                          "the period 1/rate = " + wg2::FormatNumber(period) + " s exceeds --duration " +
                              wg2::FormatNumber(options.duration) + " s");
  }
  const double states = std::floor(options.duration * options.rate_hz) + 1.0;
  if (states > kMaxSoakStates) {
    throw wg2::InputError("", 0, "--duration",
                          "--duration * --rate gives " + wg2::FormatNumber(states) + " states, more than " +
                              wg2::FormatNumber(kMaxSoakStates) + " (an hour at 1 kHz): they are held in memory");
  }
}

// The encoded state datagrams of one simulated run, all of one session.
struct StateStream {
  std::vector<wg2::UdpStateBytes> states;
  std::uint32_t session = 0;
};

StateStream SimulateStates(double duration, double rate_hz) {
  wg2::SimulatedRobotOptions sim;
  sim.duration = duration;
  sim.trajectory.kind = wg2::TrajectoryKind::kExciting;
  sim.torque_noise = 0.002;
  wg2::SimulatedRobot robot(wg2::BuiltinWg2Model(), rate_hz, sim);
  StateStream stream;
  std::vector<wg2::UdpStateBytes>& states = stream.states;
  states.reserve(static_cast<std::size_t>(robot.sample_count()));
  wg2::RobotSample sample = wg2::MakeSample(robot);
  stream.session = std::random_device{}();
  while (robot.Read(&sample)) {
    wg2::UdpStateDatagram s;
    s.dof = 2;
    s.session = stream.session;
    s.sequence = static_cast<std::uint32_t>(states.size());
    s.t = sample.t;
    for (int i = 0; i < 2; ++i) {
      s.q[i] = sample.q(i);
      s.dq[i] = sample.dq(i);
      s.tau[i] = sample.tau(i);
    }
    states.emplace_back();
    wg2::EncodeState(s, &states.back());
  }
  return stream;
}

// A UDP socket connected to the bridge.
int ConnectTo(const wg2::UdpPeer& bridge) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_addr.s_addr = htonl(bridge.address);
  to.sin_port = htons(bridge.port);
  if (fd < 0 || ::connect(fd, reinterpret_cast<const sockaddr*>(&to), sizeof to) != 0) {
    throw wg2::InputError("", 0, "--connect", std::string("cannot connect: ") + std::strerror(errno));
  }
  return fd;
}

// Per state sent: when it went out and its round-trip time.
struct Answers {
  std::vector<std::int64_t> sent_at;
  std::vector<double> rtt;       // [s]; -1: unanswered
  std::vector<double> lateness;  // send time after its scheduled time [s]
  std::uint64_t bad_answers = 0, not_ok_status = 0;
};

// Takes the answers that have arrived (waiting up to timeout_ms for the first one).
void Drain(int fd, std::uint32_t session, int timeout_ms, Answers* answers) {
  std::uint8_t buffer[512];
  const std::size_t n = answers->rtt.size();
  pollfd pfd{fd, POLLIN, 0};
  while (::poll(&pfd, 1, timeout_ms) > 0) {
    const ssize_t got = ::recv(fd, buffer, sizeof buffer, MSG_DONTWAIT);
    const std::int64_t now = NowNs();
    if (got < 0) break;
    wg2::UdpEstimateDatagram e;
    if (wg2::DecodeEstimate(buffer, static_cast<std::size_t>(got), &e) != wg2::UdpDecodeStatus::kOk ||
        e.session != session || e.sequence >= n || answers->rtt[e.sequence] >= 0.0) {
      ++answers->bad_answers;
    } else {
      answers->rtt[e.sequence] = 1e-9 * static_cast<double>(now - answers->sent_at[e.sequence]);
      if (e.status & wg2::NdoStatus::kFaultMask) ++answers->not_ok_status;
    }
    timeout_ms = 0;  // after the first, only what is already there
  }
}

// Sends every state on the absolute schedule of the rate and collects the answers.
Answers RunSchedule(int fd, const StateStream& stream, double rate_hz) {
  const std::vector<wg2::UdpStateBytes>& states = stream.states;
  const std::size_t n = states.size();
  Answers answers;
  answers.sent_at.assign(n, 0);
  answers.rtt.assign(n, -1.0);
  answers.lateness.reserve(n);
  const std::int64_t period_ns = static_cast<std::int64_t>(std::llround(1e9 / rate_hz));
  const std::int64_t start = NowNs() + 20 * period_ns;
  for (std::size_t k = 0; k < n; ++k) {
    const std::int64_t due = start + static_cast<std::int64_t>(k) * period_ns;
    timespec ts{static_cast<time_t>(due / 1000000000LL), static_cast<long>(due % 1000000000LL)};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
    answers.sent_at[k] = NowNs();
    answers.lateness.push_back(1e-9 * static_cast<double>(answers.sent_at[k] - due));
    ::send(fd, states[k].data(), states[k].size(), 0);
    // Wait for the answer until the next period is due (poll's resolution is 1 ms: spin-poll).
    const std::int64_t next = due + period_ns;
    pollfd pfd{fd, POLLIN, 0};
    while (answers.rtt[k] < 0.0 && NowNs() < next - 50000) {
      if (::poll(&pfd, 1, 0) > 0) {
        Drain(fd, stream.session, 0, &answers);
      } else {
        timespec nap{0, 10000};  // 10 us
        nanosleep(&nap, nullptr);
      }
    }
  }
  // Stragglers: a loaded bridge answers the last states late. Wait while answers keep coming (until
  // 100 ms pass without one), so that a late answer counts as a late one, not as a missing one.
  const auto answered = [&answers] {
    return std::count_if(answers.rtt.begin(), answers.rtt.end(), [](double r) { return r >= 0.0; });
  };
  for (auto before = answered(); before < static_cast<std::ptrdiff_t>(n); ) {
    Drain(fd, stream.session, 100, &answers);
    const auto after = answered();
    if (after == before) break;
    before = after;
  }
  return answers;
}

struct SoakSummary {
  std::size_t sent = 0, answered = 0;
  std::uint64_t unanswered = 0, misses = 0;
  double p50 = 0.0, p99 = 0.0, p999 = 0.0, max = 0.0;  // RTT [s]
  double late99 = 0.0, late_max = 0.0;                 // send lateness [s]
  std::uint64_t not_ok_status = 0, bad_answers = 0;
};

// A missing answer, or one later than the deadline, is a miss.
SoakSummary Summarize(const Answers& a, double deadline_ms) {
  SoakSummary s;
  s.sent = a.rtt.size();
  std::vector<double> answered;
  answered.reserve(s.sent);
  const double deadline = deadline_ms * 1e-3;
  for (double r : a.rtt) {
    if (r < 0.0) {
      ++s.unanswered;
      ++s.misses;
    } else {
      answered.push_back(r);
      if (r > deadline) ++s.misses;
    }
  }
  s.answered = answered.size();
  s.p50 = Quantile(answered, 0.5);
  s.p99 = Quantile(answered, 0.99);
  s.p999 = Quantile(answered, 0.999);
  s.max = answered.empty() ? 0.0 : *std::max_element(answered.begin(), answered.end());
  s.late99 = Quantile(a.lateness, 0.99);
  s.late_max = a.lateness.empty() ? 0.0 : *std::max_element(a.lateness.begin(), a.lateness.end());
  s.not_ok_status = a.not_ok_status;
  s.bad_answers = a.bad_answers;
  return s;
}

// The summary lines and the JSON line on stdout.
void PrintSummary(const SoakSummary& s, double rate_hz, double deadline_ms) {
  std::printf("soak: %zu sent at %g Hz, %zu answered, %llu unanswered, %llu deadline misses (> %g ms)\n",
              s.sent, rate_hz, s.answered, static_cast<unsigned long long>(s.unanswered),
              static_cast<unsigned long long>(s.misses), deadline_ms);
  std::printf("soak: RTT p50 %.1f us, p99 %.1f us, p99.9 %.1f us, max %.1f us; send lateness p99 %.1f us, "
              "max %.1f us; %llu answers with fault bits, %llu unexpected datagrams\n",
              1e6 * s.p50, 1e6 * s.p99, 1e6 * s.p999, 1e6 * s.max, 1e6 * s.late99, 1e6 * s.late_max,
              static_cast<unsigned long long>(s.not_ok_status),
              static_cast<unsigned long long>(s.bad_answers));
  std::printf("{\"sent\":%zu,\"answered\":%zu,\"unanswered\":%llu,\"deadline_ms\":%g,"
              "\"deadline_misses\":%llu,\"rtt_us\":{\"p50\":%.1f,\"p99\":%.1f,\"p999\":%.1f,"
              "\"max\":%.1f},\"send_lateness_us\":{\"p99\":%.1f,\"max\":%.1f}}\n",
              s.sent, s.answered, static_cast<unsigned long long>(s.unanswered), deadline_ms,
              static_cast<unsigned long long>(s.misses), 1e6 * s.p50, 1e6 * s.p99, 1e6 * s.p999,
              1e6 * s.max, 1e6 * s.late99, 1e6 * s.late_max);
}

int Soak(const SoakOptions& options) {
  CheckSchedule(options);  // the options' own ranges are checked by the command line (main())
  const wg2::UdpEndpoint endpoint = wg2::ParseUdpEndpoint(options.connect, "--connect", false);
  const wg2::UdpPeer bridge = wg2::ResolveUdpEndpoint(endpoint, "--connect");

  // The states, computed before the clock starts so that the simulation cannot disturb the schedule.
  const StateStream stream = SimulateStates(options.duration, options.rate_hz);
  const std::size_t n = stream.states.size();

  const int fd = ConnectTo(bridge);
  if (options.realtime_priority > 0) {
    std::string why;
    if (!wg2::EnterRealtimeScheduling(options.realtime_priority, &why)) {
      std::fprintf(stderr, "wg2-udp-soak: warning: %s\n", why.c_str());
    }
  }

  std::fprintf(stderr, "wg2-udp-soak: sending %zu states at %g Hz to %s (%g s)\n", n, options.rate_hz,
               endpoint.ToString().c_str(), options.duration);
  const Answers answers = RunSchedule(fd, stream, options.rate_hz);
  ::close(fd);

  const SoakSummary summary = Summarize(answers, options.deadline_ms);
  if (summary.answered == 0) {
    // Round-trip figures of no answers would read as a perfect run ("RTT p50 0.0 us").
    throw wg2::InputError("", 0, "--connect",
                          "no answer came from " + endpoint.ToString() + " to any of the " + std::to_string(n) +
                              " states sent: is wg2-observer-udp listening there, for a 2-joint certificate?");
  }
  PrintSummary(summary, options.rate_hz, options.deadline_ms);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  wg2::CommandLine command_line{"Soak client of wg2-observer-udp: simulated WG2 states at the loop rate, round-trip "
                                "times and deadline misses."};
  SoakOptions options;
  command_line.AddOption("--connect", options.connect, "HOST:PORT of the bridge").ShowDefault();
  command_line.AddOption("--duration", options.duration, "[s]").ShowDefault().Positive().AtMost(kMaxSoakDuration);
  command_line.AddOption("--rate", options.rate_hz, "send rate [Hz] (the certificate's)")
      .ShowDefault()
      .Positive()
      .AtMost(kMaxSoakRateHz);
  command_line.AddOption("--deadline-ms", options.deadline_ms, "an answer later than this is a miss [ms]")
      .ShowDefault()
      .Positive();
  command_line.AddOption("--realtime", options.realtime_priority, "SCHED_FIFO priority (1-99) and mlockall")
      .Range(1, 99);
  return wg2::RunCommand("wg2-udp-soak", command_line, argc, argv, [&] { return Soak(options); });
}
