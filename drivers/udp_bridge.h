// The real-time UDP bridge behind `wg2-observer-udp`: the certified observer answering joint-state
// datagrams (drivers/udp_datagram.h, byte tables in README.md, "The UDP real-time bridge") from a robot's controller
// (Simulink Desktop Real-Time, a PC with a DAQ card, a microcontroller) with estimate datagrams.
//
// Two layers:
//   UdpBridgeCore  the protocol, without sockets or clocks (time is an argument): peer locking, the
//                  checks, the stream's sequence numbers, timeouts, restarts, the observer. Handle()
//                  and Tick() are real-time safe: noexcept, no allocation, no locks, no I/O (events go
//                  to a fixed ring that the caller drains with PopEvent()).
//   UdpBridge      a bound, non-blocking IPv4 UDP socket and the loop over poll(2) that feeds the core,
//                  sends the answers, measures the bridge's latency (datagram read to answer sent) and
//                  writes the events and one JSON line of statistics per interval.
//
// Protocol rules (what a sender may rely on):
//   - Only the peer is answered: the configured one (`peer`, port 0 meaning any port of that host), or
//     else the first sender of a valid state datagram, which is locked in (event kPeerLocked). A
//     datagram from any other address is dropped as kWrongPeer before it is even decoded.
//   - A datagram is answered exactly when it is a valid state datagram of the observer's joint count
//     that continues or starts the stream; every other one is dropped and counted by its reason
//     (UdpDropReason), never answered.
//   - Within a stream, sequence numbers increase: the same number again is kDuplicate, a smaller one
//     (modulo 2^32, as a signed 32-bit difference) kOutOfOrder; a jump of k > 1 is a gap: answered,
//     flagged (UdpBridgeFlags::kGap), k - 1 numbers counted as lost. The observer itself sees the
//     larger time step and holds its estimate for that one sample (NdoStatus::kTimeStepMismatch).
//   - No valid datagram for `timeout_seconds`: the stream times out (kTimeout, counted); a locked-in
//     (not configured) peer is released, so that a restarted sender on a new port is picked up.
//   - A stream starts (the observer is reset, UdpBridgeFlags::kStreamStart) with the first valid datagram
//     from the peer, after a timeout, or when the session number changes (a restarted sender, counted
//     as a restart); its sequence number is then taken as it is.
#ifndef WG2_DRIVERS_UDP_BRIDGE_H_
#define WG2_DRIVERS_UDP_BRIDGE_H_

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "drivers/udp_datagram.h"
#include "observer/array_ndo.h"
#include "observer/ndo.h"

namespace wg2 {

// An IPv4 UDP address as the options spell it, "HOST:PORT" (HOST a dotted quad or "localhost").
struct UdpEndpoint {
  std::string host = "127.0.0.1";
  std::uint16_t port = 0;
  std::string ToString() const;
};
// Throws InputError("", 0, option, reason) for text that is not HOST:PORT with a resolvable IPv4 host
// and a port in 0..65535 (0 only when allow_port_zero).
UdpEndpoint ParseUdpEndpoint(const std::string& text, const std::string& option,
                             bool allow_port_zero);

// An IPv4 address and port in host byte order.
struct UdpPeer {
  std::uint32_t address = 0;
  std::uint16_t port = 0;
  bool operator==(const UdpPeer& other) const {
    return address == other.address && port == other.port;
  }
};
// "a.b.c.d:port" into buffer (at least 24 bytes); returns buffer.
const char* FormatUdpPeer(const UdpPeer& peer, char* buffer, std::size_t size) noexcept;
// Throws InputError(option) when the host does not resolve to an IPv4 address.
UdpPeer ResolveUdpEndpoint(const UdpEndpoint& endpoint, const std::string& option);

enum class UdpDropReason {
  kShort,         // fewer bytes than a state datagram
  kMalformed,     // longer, wrong magic or kind, or a joint count other than the observer's
  kWrongVersion,  // another version of the format
  kBadCrc,        // CRC mismatch
  kDuplicate,     // the sequence number just answered
  kOutOfOrder,    // an older sequence number
  kWrongPeer,     // from an address that is not the peer
  kCount
};
inline constexpr int kUdpDropReasonCount = static_cast<int>(UdpDropReason::kCount);
// The snake_case names used in the statistics ("short", "bad_crc", ...).
const char* ToString(UdpDropReason reason);

struct UdpBridgeCounters {
  std::uint64_t received = 0;  // datagrams read, whatever they were
  std::uint64_t answered = 0;
  std::array<std::uint64_t, kUdpDropReasonCount> dropped{};
  std::uint64_t gaps = 0;      // sequence jumps > 1
  std::uint64_t lost = 0;      // sequence numbers skipped, summed over gaps
  std::uint64_t timeouts = 0;
  std::uint64_t restarts = 0;  // session changes within a running stream
  std::uint64_t streams = 0;   // streams started
  std::uint64_t events_lost = 0;  // events that did not fit the ring (the counters are complete)

  std::uint64_t dropped_total() const;
  std::uint64_t dropped_by(UdpDropReason reason) const {
    return dropped[static_cast<int>(reason)];
  }
};

struct UdpBridgeOptions {
  UdpEndpoint listen{"127.0.0.1", 47000};  // loopback by default; port 0: any free port
  std::optional<UdpEndpoint> peer;         // empty: lock in the first valid sender
  double timeout_seconds = 0.1;            // [s] silence after which the stream times out
  double stats_interval_seconds = 1.0;     // [s]
  NdoOptions observer;                     // friction form/placement, sanity limits

  bool IsValid(std::string* why = nullptr) const;
};

enum class UdpStreamState { kWaiting, kRunning, kTimedOut };
const char* ToString(UdpStreamState state);

struct UdpBridgeEvent {
  enum class Kind { kPeerLocked, kPeerReleased, kStreamStarted, kRestarted, kGap, kTimeout };
  Kind kind = Kind::kStreamStarted;
  double time = 0.0;  // [s] the `now` of the call that raised it
  UdpPeer peer;
  std::uint32_t session = 0;        // kRestarted: the new session; kStreamStarted: the session
  std::uint32_t from_sequence = 0;  // kGap: last answered; kRestarted: the old session
  std::uint32_t to_sequence = 0;    // kGap, kStreamStarted: the sequence number received
};
// One line for the log (no trailing newline) into buffer; returns buffer.
const char* FormatUdpBridgeEvent(const UdpBridgeEvent& event, char* buffer,
                                 std::size_t size) noexcept;

class UdpBridgeCore {
 public:
  // Not real-time: configures the observer from certified gains (verify/certificate_gate.h);
  // throws std::invalid_argument for invalid options, InputError for a peer that does not resolve.
  UdpBridgeCore(const CertifiedGains& gains, const UdpBridgeOptions& options);
  ~UdpBridgeCore();
  UdpBridgeCore(const UdpBridgeCore&) = delete;
  UdpBridgeCore& operator=(const UdpBridgeCore&) = delete;

  // One datagram of `size` bytes from `from`, read at monotonic time now [s]. Returns true when it is
  // answered: *reply then holds the estimate datagram, to be sent to `from`. Real-time safe.
  bool Handle(const std::uint8_t* data, std::size_t size, const UdpPeer& from, double now,
              UdpEstimateBytes* reply) noexcept;
  // The timeout check at monotonic time now [s]; call it when nothing arrives. Real-time safe.
  void Tick(double now) noexcept;
  // Takes the oldest pending event; false when there is none. Real-time safe.
  bool PopEvent(UdpBridgeEvent* event) noexcept;

  const UdpBridgeCounters& counters() const noexcept { return counters_; }
  UdpStreamState state() const noexcept { return state_; }
  bool peer_locked() const noexcept { return peer_locked_; }
  const UdpPeer& peer() const noexcept { return peer_; }
  int dof() const noexcept { return dof_; }
  double rate_hz() const noexcept { return rate_hz_; }


 private:
  void Drop(UdpDropReason reason) noexcept { ++counters_.dropped[static_cast<int>(reason)]; }
  void Push(const UdpBridgeEvent& event) noexcept;
  bool FromPeer(const UdpPeer& from) const noexcept;

  std::unique_ptr<ArrayNdo> observer_;  // fixed-size for 2 joints (observer/array_ndo.h)
  int dof_;
  double rate_hz_;
  double timeout_;
  bool peer_configured_ = false;
  bool any_port_ = false;  // configured peer with port 0
  bool peer_locked_ = false;
  UdpPeer peer_;
  UdpStreamState state_ = UdpStreamState::kWaiting;
  std::uint32_t session_ = 0;
  std::uint32_t last_sequence_ = 0;
  std::uint32_t lost_in_stream_ = 0;
  double last_receive_ = 0.0;
  UdpBridgeCounters counters_;
  UdpStateDatagram state_datagram_;
  UdpEstimateDatagram estimate_;
  static constexpr int kEventCapacity = 64;
  std::array<UdpBridgeEvent, kEventCapacity> events_{};
  int event_head_ = 0, event_count_ = 0;
};

// Bridge latency: read of a datagram to its answer sent, in 1 us bins up to 10 ms (plus one bin for
// anything longer, whose exact maximum is kept). Fixed size, real-time safe.
class LatencyHistogram {
 public:
  static constexpr int kBins = 10000;  // [us]
  void Add(double seconds) noexcept;
  void Clear() noexcept;
  std::uint64_t count() const noexcept { return count_; }
  // The q-quantile (0 < q <= 1) [s], at bin resolution (upper edge); 0 when empty.
  double Quantile(double q) const noexcept;
  double max() const noexcept { return max_; }  // [s]

 private:
  std::array<std::uint32_t, kBins + 1> bins_{};
  std::uint64_t count_ = 0;
  double max_ = 0.0;
};

// Where a running bridge writes.
struct UdpBridgeRunOptions {
  int log_fd = 2;    // events and the start/stop lines
  int stats_fd = 2;  // one JSON line per interval, then a final one; -1: none
  double duration_seconds = 0.0;  // > 0: stop after this long [s]; 0: until *stop
};

// Owns a file descriptor (the bridge's socket) and closes it when destroyed, also when a
// constructor throws after opening it. Move-only; -1 holds none.
class UniqueFd {
 public:
  explicit UniqueFd(int fd = -1) noexcept : fd_(fd) {}
  UniqueFd(UniqueFd&& other) noexcept;
  UniqueFd& operator=(UniqueFd&& other) noexcept;
  ~UniqueFd();

  int get() const noexcept { return fd_; }

 private:
  int fd_;
};

// Neither copyable nor movable (its core is not).
class UdpBridge {
 public:
  // Binds the socket (not real-time). Throws InputError naming --listen when it cannot bind, and
  // what UdpBridgeCore throws.
  UdpBridge(const CertifiedGains& gains, const UdpBridgeOptions& options);

  // The address actually bound (the port the system chose for port 0).
  UdpEndpoint local_endpoint() const;

  // Serves datagrams until `stop` becomes true (checked at least every 10 ms; a signal handler may
  // set it) or the duration has passed. Each line written with one write(2).
  void Run(const std::atomic<bool>& stop, const UdpBridgeRunOptions& run = {});

  const UdpBridgeCore& core() const { return core_; }
  const LatencyHistogram& total_latency() const { return total_latency_; }

 private:
  void WriteStats(int fd, double elapsed, const LatencyHistogram& latency, bool final_line);
  void FlushEvents(int fd);

  UdpBridgeOptions options_;
  UdpBridgeCore core_;
  UniqueFd socket_;  // bound, non-blocking IPv4 UDP
  LatencyHistogram interval_latency_, total_latency_;
  int events_this_interval_ = 0;
  std::uint64_t suppressed_events_ = 0;
};

// Best effort for a real-time loop: lock memory (mlockall) and run the calling thread under
// SCHED_FIFO at `priority`. Returns false with *why when either fails (e.g. no CAP_SYS_NICE).
bool EnterRealtimeScheduling(int priority, std::string* why);

}  // namespace wg2

#endif  // WG2_DRIVERS_UDP_BRIDGE_H_
