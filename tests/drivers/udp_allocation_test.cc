// The bridge's per-datagram path allocates nothing (STYLE.md: an allocation guard on real-time
// calls): UdpBridgeCore::Handle on valid, faulty, bad, duplicate, gap and restart datagrams, Tick with
// a timeout, PopEvent, the datagram codecs and the latency histogram. Its own binary, since
// tests/testing/allocation_counter.h replaces the allocation functions (operator new in every form
// and the C allocator) to count calls while armed.
#include <cstdint>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "drivers/udp_bridge.h"
#include "tests/drivers/udp_test_support.h"
#include "tests/testing/allocation_counter.h"

namespace wg2 {
namespace {

using testing::AllocationCounter;

TEST(UdpBridgeAllocation, TheDatagramPathAllocatesNothing) {
  UdpBridgeCore core(testing::UdpTestGains(), UdpBridgeOptions{});
  const UdpPeer robot{0x7F000001u, 5000}, stray{0x7F000002u, 5000};
  // Every datagram prepared before arming.
  std::vector<UdpStateBytes> states;
  for (std::uint32_t k = 0; k < 1000; ++k) states.push_back(testing::StateBytes(1, k, k * 1e-3));
  const UdpStateBytes nan_state =
      testing::StateBytes(1, 1000, 1.0, std::numeric_limits<double>::quiet_NaN());
  const UdpStateBytes gap_state = testing::StateBytes(1, 1005, 1.005);
  const UdpStateBytes restart_state = testing::StateBytes(2, 0, 2.0);
  UdpStateBytes corrupt = states[10];
  corrupt[40] ^= 0xFF;
  UdpEstimateBytes reply;
  UdpEstimateDatagram decoded;
  UdpBridgeEvent event;
  static LatencyHistogram histogram_storage;  // 40 kB: not on the stack
  LatencyHistogram* histogram = &histogram_storage;
  long answered = 0;
  long allocations = 0;
  {
    AllocationCounter counter;
    for (std::uint32_t k = 0; k < 1000; ++k) {
      answered += core.Handle(states[k].data(), states[k].size(), robot, k * 1e-3, &reply);
      answered += core.Handle(states[k].data(), states[k].size(), robot, k * 1e-3, &reply);  // dup
      DecodeEstimate(reply.data(), reply.size(), &decoded);
      histogram->Add(1e-6 * k);
    }
    core.Handle(corrupt.data(), corrupt.size(), robot, 1.0, &reply);
    core.Handle(corrupt.data(), 17, robot, 1.0, &reply);
    core.Handle(states[5].data(), states[5].size(), stray, 1.0, &reply);
    answered += core.Handle(nan_state.data(), nan_state.size(), robot, 1.0, &reply);
    answered += core.Handle(gap_state.data(), gap_state.size(), robot, 1.005, &reply);
    answered += core.Handle(restart_state.data(), restart_state.size(), robot, 1.006, &reply);
    core.Tick(5.0);  // timeout and release of the locked-in peer
    while (core.PopEvent(&event)) {
    }
    histogram->Quantile(0.99);
    allocations = counter.new_calls() + counter.malloc_calls();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(answered, 1003);
  EXPECT_EQ(core.counters().timeouts, 1u);
}

// The guard itself counts: a test that could not fail would prove nothing.
TEST(UdpBridgeAllocation, TheCounterSeesAnAllocation) {
  long allocations = 0;
  {
    AllocationCounter counter;
    int* volatile p = new int(7);
    delete p;
    allocations = counter.new_calls();
  }
  EXPECT_EQ(allocations, 1);
}

}  // namespace
}  // namespace wg2
