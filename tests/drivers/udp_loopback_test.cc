// The UDP bridge end to end on loopback (issue 6): the bridge serves in a thread on 127.0.0.1, a
// client sends 100000 joint-state datagrams of a simulated WG2 run, with corrupt, short, oversized,
// wrong-version, wrong-magic, wrong-joint-count, duplicate, reordered (late old) and stray-host
// datagrams injected in between. Every valid datagram must be answered, in order, with exactly (to
// the bit) the estimate that an in-process observer with the same gains gives for that state; no bad
// datagram may be answered (the client would receive its answer before the next valid one: one
// socket, one bridge thread, loopback keeps order); each bad one must be counted under its reason.
#include "drivers/udp_bridge.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstring>
#include <random>
#include <thread>
#include <vector>

#include "drivers/simulated_robot.h"
#include "observer/io/builtin_models.h"
#include "tests/drivers/udp_test_support.h"

namespace wg2 {
namespace {

using testing::UdpTestGains;

constexpr int kValidStates = 100000;
constexpr int kReceiveTimeoutMs = 5000;  // a lost answer fails the test instead of hanging it

class Socket {
 public:
  Socket() {
    fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    EXPECT_EQ(::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  }
  ~Socket() { ::close(fd_); }
  void SendTo(std::uint16_t port, const std::uint8_t* data, std::size_t size) const {
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    to.sin_port = htons(port);
    ASSERT_EQ(::sendto(fd_, data, size, 0, reinterpret_cast<sockaddr*>(&to), sizeof to),
              static_cast<ssize_t>(size));
  }
  // The next datagram's size, or -1 when none arrives within timeout_ms.
  ssize_t Receive(std::uint8_t* buffer, std::size_t size, int timeout_ms) const {
    pollfd pfd{fd_, POLLIN, 0};
    if (::poll(&pfd, 1, timeout_ms) <= 0) return -1;
    return ::recv(fd_, buffer, size, 0);
  }

 private:
  int fd_ = -1;
};

// The bridge serving on an ephemeral loopback port in its own thread, stopped at destruction.
class ServedBridge {
 public:
  explicit ServedBridge(UdpBridgeOptions options) : bridge_(UdpTestGains(), WithLoopback(options)) {
    thread_ = std::thread([this] {
      UdpBridgeRunOptions run;
      run.log_fd = -1;
      run.stats_fd = -1;
      bridge_.Run(stop_, run);
    });
  }
  ~ServedBridge() { Stop(); }
  // Joins the thread; the counters may be read after this.
  void Stop() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
  }
  std::uint16_t port() const { return bridge_.local_endpoint().port; }
  const UdpBridgeCounters& counters() const { return bridge_.core().counters(); }
  const LatencyHistogram& latency() const { return bridge_.total_latency(); }

 private:
  static UdpBridgeOptions WithLoopback(UdpBridgeOptions options) {
    options.listen = UdpEndpoint{"127.0.0.1", 0};
    return options;
  }
  UdpBridge bridge_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

void FixCrc(std::uint8_t* bytes) {
  const std::uint32_t crc = UdpCrc32(bytes, kUdpStateSize - 4);
  for (int i = 0; i < 4; ++i) bytes[kUdpStateSize - 4 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
}

TEST(UdpLoopback, EveryValidStateIsAnsweredWithTheInProcessEstimateAndEveryBadOneCounted) {
  const CertifiedGains& gains = UdpTestGains();
  UdpBridgeOptions options;
  options.timeout_seconds = 10.0;  // a slow sanitizer build must not time the stream out
  ServedBridge bridge(options);
  Socket client, stray;

  // The state source: a simulated WG2 run (RK4 with one substep is plenty for a data source).
  SimulatedRobotOptions sim;
  sim.duration = (kValidStates - 1) / gains.rate_hz();
  sim.substeps = 1;
  sim.torque_noise = 0.002;
  sim.trajectory.kind = TrajectoryKind::kExciting;
  SimulatedRobot robot(BuiltinWg2Model(), gains.rate_hz(), sim);
  ASSERT_EQ(robot.sample_count(), kValidStates);
  RobotSample sample = MakeSample(robot);
  Ndo2 reference(gains);  // the in-process observer
  Ndo2::Vector q, dq, tau;

  std::mt19937 rng(6);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::array<std::uint64_t, kUdpDropReasonCount> injected{};
  auto inject = [&](const std::uint8_t* data, std::size_t size, UdpDropReason reason,
                    const Socket& from) {
    from.SendTo(bridge.port(), data, size);
    ++injected[static_cast<int>(reason)];
  };
  constexpr int kHistory = 64;
  std::vector<UdpStateBytes> sent(kHistory);  // the last valid datagrams, for duplicates and reorders
  std::uint64_t total_sent = 0, mismatches = 0, wrong_answers = 0, faulty = 0;
  std::array<std::uint8_t, 512> buffer{};
  std::vector<std::uint8_t> junk;

  for (int k = 0; k < kValidStates; ++k) {
    ASSERT_TRUE(robot.Read(&sample));
    UdpStateDatagram state;
    state.dof = 2;
    state.session = 0x5EED0006u;
    state.sequence = static_cast<std::uint32_t>(k);
    state.t = sample.t;
    for (int i = 0; i < 2; ++i) {
      state.q[i] = q(i) = sample.q(i);
      state.dq[i] = dq(i) = sample.dq(i);
      state.tau[i] = tau(i) = sample.tau(i);
    }
    UdpStateBytes& bytes = sent[k % kHistory];
    EncodeState(state, &bytes);

    // At most one injection before each valid datagram.
    const double r = uniform(rng);
    UdpStateBytes bad = bytes;
    if (r < 0.01) {  // one byte changed after the header: the CRC catches it
      const std::size_t offset = 8 + rng() % (kUdpStateSize - 8);
      bad[offset] ^= static_cast<std::uint8_t>(1 + rng() % 255);
      inject(bad.data(), bad.size(), UdpDropReason::kBadCrc, client);
    } else if (r < 0.02) {
      inject(bad.data(), rng() % kUdpStateSize, UdpDropReason::kShort, client);
    } else if (r < 0.025) {
      junk.assign(bytes.begin(), bytes.end());
      junk.resize(kUdpStateSize + 1 + rng() % 200, 0xAB);
      inject(junk.data(), junk.size(), UdpDropReason::kMalformed, client);
    } else if (r < 0.03) {
      bad[4] = 2;  // version 2, with a correct CRC
      FixCrc(bad.data());
      inject(bad.data(), bad.size(), UdpDropReason::kWrongVersion, client);
    } else if (r < 0.035) {
      bad[0] = 'w';
      FixCrc(bad.data());
      inject(bad.data(), bad.size(), UdpDropReason::kMalformed, client);
    } else if (r < 0.04) {
      bad[7] = 1;  // a one-joint state for the two-joint observer
      FixCrc(bad.data());
      inject(bad.data(), bad.size(), UdpDropReason::kMalformed, client);
    } else if (r < 0.05 && k >= 1) {  // the previous state again
      const UdpStateBytes& previous = sent[(k - 1) % kHistory];
      inject(previous.data(), previous.size(), UdpDropReason::kDuplicate, client);
    } else if (r < 0.06 && k >= 2) {  // an older state arriving late
      const int back = 2 + static_cast<int>(rng() % std::min(k - 1, kHistory - 2));
      const UdpStateBytes& old = sent[(k - back) % kHistory];
      inject(old.data(), old.size(), UdpDropReason::kOutOfOrder, client);
    } else if (r < 0.065 && k >= 1) {  // a valid datagram from another host:port
      inject(bytes.data(), bytes.size(), UdpDropReason::kWrongPeer, stray);
    }
    client.SendTo(bridge.port(), bytes.data(), bytes.size());

    const ssize_t n = client.Receive(buffer.data(), buffer.size(), kReceiveTimeoutMs);
    ASSERT_GE(n, 0) << "no answer to sequence " << k;
    UdpEstimateDatagram answer;
    ASSERT_EQ(DecodeEstimate(buffer.data(), static_cast<std::size_t>(n), &answer), UdpDecodeStatus::kOk)
        << "sequence " << k;
    if (answer.sequence != state.sequence || answer.session != state.session || answer.t != state.t) {
      ++wrong_answers;
      ADD_FAILURE() << "answer to sequence " << answer.sequence << " when " << k << " was expected";
      break;
    }
    const Ndo2::Output& expected = reference.Step(sample.t, q, dq, tau);
    if (expected.status & NdoStatus::kFaultMask) ++faulty;
    bool same = answer.status == expected.status && answer.lost == 0 &&
                answer.bridge_flags == (k == 0 ? UdpBridgeFlags::kStreamStart : 0u);
    for (int i = 0; i < 2; ++i) {
      same = same && answer.tau_d_hat[i] == expected.tau_d_hat(i) &&
             answer.tau_fri_hat[i] == expected.tau_fri_hat(i) &&
             answer.tau_int_hat[i] == expected.tau_int_hat(i);
    }
    if (!same && ++mismatches <= 5) {
      ADD_FAILURE() << "sequence " << k << ": bridge tau_int_hat (" << answer.tau_int_hat[0] << ", "
                    << answer.tau_int_hat[1] << ") status " << answer.status << " flags "
                    << answer.bridge_flags << "; in-process (" << expected.tau_int_hat(0) << ", "
                    << expected.tau_int_hat(1) << ") status " << expected.status;
    }
  }
  // Nothing more may come: no bad datagram is ever answered, and the stray host gets nothing.
  EXPECT_LT(client.Receive(buffer.data(), buffer.size(), 50), 0);
  EXPECT_LT(stray.Receive(buffer.data(), buffer.size(), 0), 0);
  bridge.Stop();

  EXPECT_EQ(mismatches, 0u);
  EXPECT_EQ(wrong_answers, 0u);
  EXPECT_EQ(faulty, 0u) << "the simulated run should be valid input throughout";
  const UdpBridgeCounters& c = bridge.counters();
  std::uint64_t injected_total = 0;
  for (int r = 0; r < kUdpDropReasonCount; ++r) {
    const auto reason = static_cast<UdpDropReason>(r);
    EXPECT_EQ(c.dropped_by(reason), injected[r]) << ToString(reason);
    injected_total += injected[r];
  }
  total_sent = kValidStates + injected_total;
  EXPECT_EQ(c.received, total_sent);
  EXPECT_EQ(c.answered, static_cast<std::uint64_t>(kValidStates));
  EXPECT_EQ(c.gaps, 0u);
  EXPECT_EQ(c.timeouts, 0u);
  EXPECT_EQ(c.streams, 1u);
  EXPECT_EQ(bridge.latency().count(), static_cast<std::uint64_t>(kValidStates));
  // Every kind of bad datagram was exercised (the rates above make each a few hundred).
  for (int r = 0; r < kUdpDropReasonCount; ++r) {
    EXPECT_GT(injected[r], 100u) << ToString(static_cast<UdpDropReason>(r));
  }
  RecordProperty("injected_bad_datagrams", static_cast<int>(injected_total));
  std::printf("loopback: %d valid states answered, %llu bad datagrams dropped by reason:", kValidStates,
              static_cast<unsigned long long>(injected_total));
  for (int r = 0; r < kUdpDropReasonCount; ++r) {
    std::printf(" %s=%llu", ToString(static_cast<UdpDropReason>(r)),
                static_cast<unsigned long long>(c.dropped[r]));
  }
  std::printf("\n");
}

TEST(UdpLoopback, AReorderedPairIsAGapThenADrop) {
  ServedBridge bridge(UdpBridgeOptions{});
  Socket client;
  std::array<std::uint8_t, 512> buffer{};
  UdpEstimateDatagram answer;
  auto send = [&](std::uint32_t sequence) {
    const UdpStateBytes b = testing::StateBytes(9, sequence, sequence * 1e-3);
    client.SendTo(bridge.port(), b.data(), b.size());
  };
  auto receive = [&]() {
    const ssize_t n = client.Receive(buffer.data(), buffer.size(), kReceiveTimeoutMs);
    return n >= 0 && DecodeEstimate(buffer.data(), static_cast<std::size_t>(n), &answer) ==
                         UdpDecodeStatus::kOk;
  };
  for (std::uint32_t k = 0; k < 5; ++k) {
    send(k);
    ASSERT_TRUE(receive());
    EXPECT_EQ(answer.sequence, k);
  }
  send(6);  // 6 overtakes 5
  send(5);
  send(7);
  ASSERT_TRUE(receive());
  EXPECT_EQ(answer.sequence, 6u);
  EXPECT_EQ(answer.bridge_flags, UdpBridgeFlags::kGap);
  EXPECT_EQ(answer.lost, 1u);
  ASSERT_TRUE(receive());
  EXPECT_EQ(answer.sequence, 7u);  // 5 was dropped, not answered
  EXPECT_EQ(answer.bridge_flags, 0u);
  bridge.Stop();
  EXPECT_EQ(bridge.counters().dropped_by(UdpDropReason::kOutOfOrder), 1u);
  EXPECT_EQ(bridge.counters().gaps, 1u);
  EXPECT_EQ(bridge.counters().lost, 1u);
}

}  // namespace
}  // namespace wg2
