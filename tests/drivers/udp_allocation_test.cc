// The bridge's per-datagram path allocates nothing (STYLE.md: an allocation guard on real-time
// calls): UdpBridgeCore::Handle on valid, faulty, bad, duplicate, gap and restart datagrams, Tick with
// a timeout, PopEvent, the datagram codecs and the latency histogram. Its own binary, since it
// replaces the global operator new (every form) to count calls while armed; the replacements use
// malloc/free, so AddressSanitizer builds pair them consistently.
#include <atomic>
#include <cstdlib>
#include <limits>
#include <new>

#include <gtest/gtest.h>

#include "drivers/udp_bridge.h"
#include "tests/drivers/udp_test_support.h"

namespace {

std::atomic<bool> g_armed{false};
std::atomic<long> g_allocations{0};

void* Allocate(std::size_t size, std::size_t alignment = alignof(std::max_align_t)) {
  if (g_armed.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (size == 0) size = 1;
  void* p = nullptr;
  if (alignment <= alignof(std::max_align_t)) {
    p = std::malloc(size);
  } else if (posix_memalign(&p, alignment, size) != 0) {
    p = nullptr;
  }
  return p;
}

// Not inlined into the operators delete: g++ would otherwise pair the free() with the operator new
// of the call site and warn (-Wmismatched-new-delete), though the blocks do come from malloc.
__attribute__((noinline)) void Release(void* p) noexcept { std::free(p); }

}  // namespace

void* operator new(std::size_t size) {
  if (void* p = Allocate(size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  if (void* p = Allocate(size)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t size, std::align_val_t a) {
  if (void* p = Allocate(size, static_cast<std::size_t>(a))) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size, std::align_val_t a) {
  if (void* p = Allocate(size, static_cast<std::size_t>(a))) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return Allocate(size); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return Allocate(size); }
void operator delete(void* p) noexcept { Release(p); }
void operator delete[](void* p) noexcept { Release(p); }
void operator delete(void* p, std::size_t) noexcept { Release(p); }
void operator delete[](void* p, std::size_t) noexcept { Release(p); }
void operator delete(void* p, std::align_val_t) noexcept { Release(p); }
void operator delete[](void* p, std::align_val_t) noexcept { Release(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { Release(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { Release(p); }

namespace wg2 {
namespace {

class Armed {
 public:
  Armed() {
    g_allocations.store(0);
    g_armed.store(true);
  }
  ~Armed() { g_armed.store(false); }
  long count() const { return g_allocations.load(); }
};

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
    Armed armed;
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
    allocations = armed.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(answered, 1003);
  EXPECT_EQ(core.counters().timeouts, 1u);
}

}  // namespace
}  // namespace wg2

namespace wg2 {
namespace {

// The guard itself counts: a test that could not fail would prove nothing.
TEST(UdpBridgeAllocation, TheCounterSeesAnAllocation) {
  long allocations = 0;
  {
    Armed armed;
    int* volatile p = new int(7);
    delete p;
    allocations = armed.count();
  }
  EXPECT_EQ(allocations, 1);
}

}  // namespace
}  // namespace wg2
