// The bridge's protocol without sockets (UdpBridgeCore, drivers/udp_bridge.h), with the clock as an
// argument: peer locking and release, configured peers, drop reasons, gaps, timeouts, restarts,
// sequence wrap-around, and faulty samples answered with the observer's fault bits.
#include "drivers/udp_bridge.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "observer/io/input_error.h"
#include "tests/drivers/udp_test_support.h"

namespace wg2 {
namespace {

using testing::StateBytes;
using testing::UdpTestGains;

constexpr double kH = 1e-3;  // the certificate's step [s]
const UdpPeer kRobot{0x7F000001u, 5000};  // 127.0.0.1:5000
const UdpPeer kOtherPort{0x7F000001u, 5001};
const UdpPeer kStrayHost{0x7F000002u, 5000};

class Core {
 public:
  explicit Core(UdpBridgeOptions options = {}) : core(UdpTestGains(), options) {}

  // Sends the state (session, sequence) at t = sequence * h from `from` at time `now`.
  bool Send(std::uint32_t session, std::uint32_t sequence, double now, const UdpPeer& from = kRobot,
            double tau1 = 0.05) {
    const UdpStateBytes b =
        StateBytes(session, sequence, sequence * kH, 0.1, -0.2, 0.3, -0.1, tau1, 0.01);
    return Answer(b.data(), b.size(), from, now);
  }
  bool Answer(const std::uint8_t* data, std::size_t size, const UdpPeer& from, double now) {
    UdpEstimateBytes reply;
    if (!core.Handle(data, size, from, now, &reply)) return false;
    EXPECT_EQ(DecodeEstimate(reply.data(), reply.size(), &last), UdpDecodeStatus::kOk);
    return true;
  }
  int CountEvents(UdpBridgeEvent::Kind kind) {
    int n = 0;
    UdpBridgeEvent e;
    while (core.PopEvent(&e)) n += e.kind == kind;
    return n;
  }

  UdpBridgeCore core;
  UdpEstimateDatagram last;
};

TEST(UdpBridgeCore, LocksInTheFirstValidSenderAndDropsOthers) {
  Core c;
  const std::uint8_t junk[3] = {1, 2, 3};
  EXPECT_FALSE(c.Answer(junk, sizeof junk, kStrayHost, 0.0));  // invalid: does not lock
  EXPECT_FALSE(c.core.peer_locked());
  ASSERT_TRUE(c.Send(1, 0, 0.0));
  EXPECT_TRUE(c.core.peer_locked());
  EXPECT_EQ(c.core.peer(), kRobot);
  EXPECT_EQ(c.last.bridge_flags, UdpBridgeFlags::kStreamStart);
  EXPECT_EQ(c.last.sequence, 0u);
  EXPECT_FALSE(c.Send(1, 1, 0.001, kOtherPort));
  EXPECT_FALSE(c.Send(1, 1, 0.001, kStrayHost));
  EXPECT_TRUE(c.Send(1, 1, 0.001));
  EXPECT_EQ(c.last.bridge_flags, 0u);
  const UdpBridgeCounters& n = c.core.counters();
  EXPECT_EQ(n.received, 5u);
  EXPECT_EQ(n.answered, 2u);
  EXPECT_EQ(n.dropped_by(UdpDropReason::kShort), 1u);
  EXPECT_EQ(n.dropped_by(UdpDropReason::kWrongPeer), 2u);
  EXPECT_EQ(n.dropped_total(), 3u);
  EXPECT_EQ(c.CountEvents(UdpBridgeEvent::Kind::kPeerLocked), 1);
}

TEST(UdpBridgeCore, AConfiguredPeerWithPortZeroAcceptsAnyPortOfItsHostOnly) {
  UdpBridgeOptions options;
  options.peer = UdpEndpoint{"127.0.0.1", 0};
  Core c(options);
  EXPECT_TRUE(c.core.peer_locked());
  EXPECT_FALSE(c.Send(1, 0, 0.0, kStrayHost));
  EXPECT_TRUE(c.Send(1, 0, 0.0, kOtherPort));
  EXPECT_TRUE(c.Send(1, 1, 0.001, kRobot));
  EXPECT_EQ(c.core.counters().dropped_by(UdpDropReason::kWrongPeer), 1u);
}

TEST(UdpBridgeCore, DuplicatesAndOlderSequenceNumbersAreDropped) {
  Core c;
  ASSERT_TRUE(c.Send(1, 10, 0.0));
  ASSERT_TRUE(c.Send(1, 11, 0.001));
  EXPECT_FALSE(c.Send(1, 11, 0.002));
  EXPECT_FALSE(c.Send(1, 9, 0.002));
  EXPECT_TRUE(c.Send(1, 12, 0.002));
  EXPECT_EQ(c.last.sequence, 12u);
  EXPECT_EQ(c.core.counters().dropped_by(UdpDropReason::kDuplicate), 1u);
  EXPECT_EQ(c.core.counters().dropped_by(UdpDropReason::kOutOfOrder), 1u);
  EXPECT_EQ(c.core.counters().gaps, 0u);
}

TEST(UdpBridgeCore, AGapIsAnsweredFlaggedAndCounted) {
  Core c;
  ASSERT_TRUE(c.Send(1, 0, 0.0));
  ASSERT_TRUE(c.Send(1, 1, 0.001));
  ASSERT_TRUE(c.Send(1, 4, 0.004));
  EXPECT_EQ(c.last.bridge_flags, UdpBridgeFlags::kGap);
  EXPECT_EQ(c.last.lost, 2u);
  // The observer sees a step of 3 h: it holds its estimate for this sample and says why.
  EXPECT_NE(c.last.status & NdoStatus::kTimeStepMismatch, 0u);
  ASSERT_TRUE(c.Send(1, 5, 0.005));
  EXPECT_EQ(c.last.bridge_flags, 0u);
  EXPECT_EQ(c.last.status & NdoStatus::kFaultMask, 0u);
  EXPECT_EQ(c.last.lost, 2u);
  EXPECT_EQ(c.core.counters().gaps, 1u);
  EXPECT_EQ(c.core.counters().lost, 2u);
  EXPECT_EQ(c.CountEvents(UdpBridgeEvent::Kind::kGap), 1);
}

TEST(UdpBridgeCore, SequenceNumbersWrapAround) {
  Core c;
  ASSERT_TRUE(c.Send(1, 0xFFFFFFFEu, 0.0));
  ASSERT_TRUE(c.Send(1, 0xFFFFFFFFu, 0.001));
  ASSERT_TRUE(c.Send(1, 0u, 0.002));
  EXPECT_EQ(c.last.bridge_flags, 0u);
  EXPECT_FALSE(c.Send(1, 0xFFFFFFFFu, 0.003));
  EXPECT_EQ(c.core.counters().dropped_by(UdpDropReason::kOutOfOrder), 1u);
}

TEST(UdpBridgeCore, SilenceTimesOutAndTheNextDatagramRestartsTheObserver) {
  UdpBridgeOptions options;
  options.timeout_seconds = 0.05;
  Core c(options);
  for (std::uint32_t k = 0; k < 200; ++k) ASSERT_TRUE(c.Send(1, k, k * kH, kRobot, 0.3));
  ASSERT_NE(c.last.tau_d_hat[0], 0.0);  // the estimate has moved away from its initial zero
  c.core.Tick(0.199 + 0.04);
  EXPECT_EQ(c.core.state(), UdpStreamState::kRunning);
  c.core.Tick(0.199 + 0.06);
  EXPECT_EQ(c.core.state(), UdpStreamState::kTimedOut);
  EXPECT_EQ(c.core.counters().timeouts, 1u);
  EXPECT_FALSE(c.core.peer_locked());  // a locked-in peer is released
  // The sender comes back on another port with its old sequence numbers continuing.
  ASSERT_TRUE(c.Send(1, 300, 0.3, kOtherPort, 0.3));
  EXPECT_EQ(c.core.peer(), kOtherPort);
  EXPECT_EQ(c.last.bridge_flags, UdpBridgeFlags::kStreamStart);
  EXPECT_EQ(c.last.tau_d_hat[0], 0.0);  // reset: the estimate restarts from zero
  EXPECT_EQ(c.last.tau_d_hat[1], 0.0);
  EXPECT_EQ(c.last.status & NdoStatus::kFaultMask, 0u);
  EXPECT_EQ(c.core.counters().streams, 2u);
  EXPECT_EQ(c.CountEvents(UdpBridgeEvent::Kind::kTimeout), 1);
}

TEST(UdpBridgeCore, AConfiguredPeerStaysLockedAfterATimeout) {
  UdpBridgeOptions options;
  options.peer = UdpEndpoint{"127.0.0.1", 5000};
  options.timeout_seconds = 0.05;
  Core c(options);
  ASSERT_TRUE(c.Send(1, 0, 0.0));
  c.core.Tick(1.0);
  EXPECT_EQ(c.core.state(), UdpStreamState::kTimedOut);
  EXPECT_FALSE(c.Send(1, 1, 1.0, kOtherPort));
  EXPECT_TRUE(c.Send(1, 1, 1.0));
  EXPECT_EQ(c.last.bridge_flags, UdpBridgeFlags::kStreamStart);
}

TEST(UdpBridgeCore, ANewSessionIsARestartedSender) {
  Core c;
  for (std::uint32_t k = 0; k < 50; ++k) ASSERT_TRUE(c.Send(1, k, k * kH, kRobot, 0.3));
  // Restarted at once (no timeout): sequence numbers start again at 0 under a new session.
  ASSERT_TRUE(c.Send(2, 0, 0.05, kRobot, 0.3));
  EXPECT_EQ(c.last.bridge_flags, UdpBridgeFlags::kStreamStart);
  EXPECT_EQ(c.last.session, 2u);
  EXPECT_EQ(c.last.tau_d_hat[0], 0.0);
  ASSERT_TRUE(c.Send(2, 1, 0.051, kRobot, 0.3));
  EXPECT_EQ(c.last.bridge_flags, 0u);
  EXPECT_EQ(c.core.counters().restarts, 1u);
  EXPECT_EQ(c.core.counters().dropped_total(), 0u);
  EXPECT_EQ(c.CountEvents(UdpBridgeEvent::Kind::kRestarted), 1);
}

TEST(UdpBridgeCore, NonFiniteInputIsAnsweredWithTheFaultBitAndTheHeldEstimate) {
  Core c;
  for (std::uint32_t k = 0; k < 20; ++k) ASSERT_TRUE(c.Send(1, k, k * kH, kRobot, 0.3));
  const UdpEstimateDatagram before = c.last;
  const UdpStateBytes b = StateBytes(1, 20, 20 * kH, std::numeric_limits<double>::quiet_NaN());
  ASSERT_TRUE(c.Answer(b.data(), b.size(), kRobot, 0.02));
  EXPECT_NE(c.last.status & NdoStatus::kNonFiniteInput, 0u);
  EXPECT_EQ(c.last.tau_d_hat, before.tau_d_hat);
  EXPECT_EQ(c.last.tau_int_hat, before.tau_int_hat);
}

// Issue 15: a NaN time, and a time going back right after it, are each flagged in their own answer
// (the second was answered with status 0, and only the answer after it carried the flag).
TEST(UdpBridgeCore, ANanOrBackwardsTimestampIsFlaggedInItsOwnAnswer) {
  Core c;
  for (std::uint32_t k = 0; k < 20; ++k) ASSERT_TRUE(c.Send(1, k, k * kH, kRobot, 0.3));
  const UdpEstimateDatagram before = c.last;
  const auto answer = [&c](std::uint32_t sequence, double t) {
    const UdpStateBytes b = StateBytes(1, sequence, t, 0.1, -0.2, 0.3, -0.1, 0.3, 0.01);
    EXPECT_TRUE(c.Answer(b.data(), b.size(), kRobot, sequence * kH));
    return c.last;
  };
  UdpEstimateDatagram e = answer(20, std::numeric_limits<double>::quiet_NaN());
  EXPECT_NE(e.status & NdoStatus::kNonFiniteInput, 0u);
  e = answer(21, 5 * kH);
  EXPECT_NE(e.status & NdoStatus::kTimeStepMismatch, 0u);
  EXPECT_EQ(e.tau_d_hat, before.tau_d_hat);  // held
  e = answer(22, 22 * kH);
  EXPECT_EQ(e.status & NdoStatus::kFaultMask, 0u);
  e = answer(23, 10 * kH);  // back in time without a NaN before it
  EXPECT_NE(e.status & NdoStatus::kTimeStepMismatch, 0u);
  e = answer(24, 23 * kH);  // 23 follows the last valid time, 22 h, by h
  EXPECT_EQ(e.status & NdoStatus::kFaultMask, 0u);
}

TEST(UdpBridgeCore, AStateOfAnotherJointCountIsMalformed) {
  Core c;
  UdpStateDatagram s;
  s.dof = 3;
  UdpStateBytes b;
  EncodeState(s, &b);
  EXPECT_FALSE(c.Answer(b.data(), b.size(), kRobot, 0.0));
  EXPECT_EQ(c.core.counters().dropped_by(UdpDropReason::kMalformed), 1u);
  EXPECT_FALSE(c.core.peer_locked());
}

TEST(UdpEndpoint, BadAddressesAreRefusedNamingTheOption) {
  EXPECT_EQ(ParseUdpEndpoint("127.0.0.1:47000", "--listen", false).port, 47000);
  EXPECT_EQ(ParseUdpEndpoint("localhost:1", "--listen", false).host, "localhost");
  for (const char* bad : {"127.0.0.1", ":80", "127.0.0.1:", "127.0.0.1:x", "127.0.0.1:70000",
                          "127.0.0.1:0", "no.such.host.invalid:80"}) {
    try {
      ParseUdpEndpoint(bad, "--peer", false);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "--peer") << bad;
    }
  }
}

TEST(LatencyHistogram, QuantilesAtMicrosecondResolution) {
  LatencyHistogram h;
  EXPECT_EQ(h.Quantile(0.5), 0.0);
  for (int i = 1; i <= 100; ++i) h.Add(i * 1e-6 - 0.5e-6);  // 0.5, 1.5, ..., 99.5 us
  h.Add(0.5);                                               // beyond the last bin
  EXPECT_EQ(h.count(), 101u);
  EXPECT_NEAR(h.Quantile(0.5), 51e-6, 1e-12);
  EXPECT_NEAR(h.Quantile(0.99), 100e-6, 1e-12);
  EXPECT_EQ(h.max(), 0.5);
  EXPECT_EQ(h.Quantile(1.0), 0.5);
}

}  // namespace
}  // namespace wg2
