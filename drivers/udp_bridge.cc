#include "drivers/udp_bridge.h"

#include <arpa/inet.h>
#include <errno.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "observer/io/input_error.h"

namespace wg2 {
namespace {

double MonotonicSeconds() noexcept {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Writes all of text with as few write(2) calls as the kernel allows (one for a line this short).
void WriteAll(int fd, const char* text, std::size_t size) noexcept {
  while (size > 0) {
    const ssize_t n = ::write(fd, text, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    text += n;
    size -= static_cast<std::size_t>(n);
  }
}

sockaddr_in ToSockaddr(const UdpPeer& peer) {
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(peer.address);
  addr.sin_port = htons(peer.port);
  return addr;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Addresses.

std::string UdpEndpoint::ToString() const { return host + ":" + std::to_string(port); }

UdpEndpoint ParseUdpEndpoint(const std::string& text, const std::string& option,
                             bool allow_port_zero) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) {
    throw InputError("", 0, option, "'" + text + "' is not HOST:PORT");
  }
  UdpEndpoint endpoint;
  endpoint.host = text.substr(0, colon);
  const std::string port_text = text.substr(colon + 1);
  // Digits only: std::stol alone would also take " 80" and "+80".
  long port = -1;
  std::size_t used = 0;
  try {
    if (port_text.find_first_not_of("0123456789") == std::string::npos && port_text.size() <= 5) {
      port = std::stol(port_text, &used);
    }
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != port_text.size() || port < 0 || port > 65535 || (port == 0 && !allow_port_zero)) {
    throw InputError("", 0, option,
                     "port '" + port_text + "' is not a number in " +
                         (allow_port_zero ? "0" : "1") + "..65535");
  }
  endpoint.port = static_cast<std::uint16_t>(port);
  ResolveUdpEndpoint(endpoint, option);  // refuse an unknown host now, not at bind time
  return endpoint;
}

UdpPeer ResolveUdpEndpoint(const UdpEndpoint& endpoint, const std::string& option) {
  in_addr addr{};
  if (inet_pton(AF_INET, endpoint.host.c_str(), &addr) != 1) {
    addrinfo hints{};
    hints.ai_family = AF_INET;
    hints.ai_socktype = SOCK_DGRAM;
    addrinfo* found = nullptr;
    const int rc = getaddrinfo(endpoint.host.c_str(), nullptr, &hints, &found);
    if (rc != 0 || found == nullptr) {
      throw InputError("", 0, option,
                       "host '" + endpoint.host + "' has no IPv4 address: " + gai_strerror(rc));
    }
    addr = reinterpret_cast<const sockaddr_in*>(found->ai_addr)->sin_addr;
    freeaddrinfo(found);
  }
  return UdpPeer{ntohl(addr.s_addr), endpoint.port};
}

const char* FormatUdpPeer(const UdpPeer& peer, char* buffer, std::size_t size) noexcept {
  const std::uint32_t a = peer.address;
  std::snprintf(buffer, size, "%u.%u.%u.%u:%u", (a >> 24) & 255u, (a >> 16) & 255u,
                (a >> 8) & 255u, a & 255u, static_cast<unsigned>(peer.port));
  return buffer;
}

// ---------------------------------------------------------------------------------------------
// Names.

const char* ToString(UdpDropReason reason) {
  switch (reason) {
    case UdpDropReason::kShort: return "short";
    case UdpDropReason::kMalformed: return "malformed";
    case UdpDropReason::kWrongVersion: return "wrong_version";
    case UdpDropReason::kBadCrc: return "bad_crc";
    case UdpDropReason::kDuplicate: return "duplicate";
    case UdpDropReason::kOutOfOrder: return "out_of_order";
    case UdpDropReason::kWrongPeer: return "wrong_peer";
    case UdpDropReason::kCount: break;
  }
  return "unknown";
}

const char* ToString(UdpStreamState state) {
  switch (state) {
    case UdpStreamState::kWaiting: return "waiting";
    case UdpStreamState::kRunning: return "running";
    case UdpStreamState::kTimedOut: return "timed_out";
  }
  return "unknown";
}

std::uint64_t UdpBridgeCounters::dropped_total() const {
  std::uint64_t total = 0;
  for (std::uint64_t n : dropped) total += n;
  return total;
}

bool UdpBridgeOptions::IsValid(std::string* why) const {
  auto bad = [why](const std::string& reason) {
    if (why != nullptr) *why = reason;
    return false;
  };
  if (!(std::isfinite(timeout_seconds) && timeout_seconds > 0.0)) {
    return bad("timeout must be a positive number of seconds");
  }
  if (!(std::isfinite(stats_interval_seconds) && stats_interval_seconds > 0.0)) {
    return bad("stats interval must be a positive number of seconds");
  }
  std::string observer_why;
  if (!observer.IsValid(&observer_why)) return bad("observer options: " + observer_why);
  return true;
}

const char* FormatUdpBridgeEvent(const UdpBridgeEvent& e, char* buffer, std::size_t size) noexcept {
  char peer[32];
  FormatUdpPeer(e.peer, peer, sizeof peer);
  switch (e.kind) {
    case UdpBridgeEvent::Kind::kPeerLocked:
      std::snprintf(buffer, size, "peer %s locked in (first valid sender); others are dropped", peer);
      break;
    case UdpBridgeEvent::Kind::kPeerReleased:
      std::snprintf(buffer, size, "peer %s released after the timeout; the next valid sender is locked in",
                    peer);
      break;
    case UdpBridgeEvent::Kind::kStreamStarted:
      std::snprintf(buffer, size, "stream started: peer %s, session %u, sequence %u; observer reset",
                    peer, e.session, e.to_sequence);
      break;
    case UdpBridgeEvent::Kind::kRestarted:
      std::snprintf(buffer, size, "sender restarted: peer %s, session %u -> %u", peer,
                    e.from_sequence, e.session);
      break;
    case UdpBridgeEvent::Kind::kGap:
      std::snprintf(buffer, size, "gap: peer %s, sequence %u -> %u (%u lost)", peer, e.from_sequence,
                    e.to_sequence, e.to_sequence - e.from_sequence - 1u);
      break;
    case UdpBridgeEvent::Kind::kTimeout:
      std::snprintf(buffer, size, "timeout: nothing valid from peer %s since sequence %u", peer,
                    e.from_sequence);
      break;
  }
  return buffer;
}

UdpBridgeCore::UdpBridgeCore(const CertifiedGains& gains, const UdpBridgeOptions& options)
    : dof_(gains.dof()), rate_hz_(gains.rate_hz()), timeout_(options.timeout_seconds) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("UDP bridge options: " + why);
  if (dof_ > kUdpMaxJoints) {
    throw std::invalid_argument("the UDP datagrams carry at most " + std::to_string(kUdpMaxJoints) +
                                " joints; the certificate has " + std::to_string(dof_));
  }
  observer_ = ArrayNdo::Make(gains, options.observer);
  if (options.peer) {
    peer_ = ResolveUdpEndpoint(*options.peer, "--peer");
    peer_configured_ = true;
    peer_locked_ = true;
    any_port_ = options.peer->port == 0;
  }
  estimate_.dof = static_cast<std::uint8_t>(dof_);
}

UdpBridgeCore::~UdpBridgeCore() = default;

bool UdpBridgeCore::FromPeer(const UdpPeer& from) const noexcept {
  return from.address == peer_.address && (any_port_ || from.port == peer_.port);
}

void UdpBridgeCore::Push(const UdpBridgeEvent& event) noexcept {
  if (event_count_ == kEventCapacity) {
    ++counters_.events_lost;
    return;
  }
  events_[(event_head_ + event_count_) % kEventCapacity] = event;
  ++event_count_;
}

bool UdpBridgeCore::PopEvent(UdpBridgeEvent* event) noexcept {
  if (event_count_ == 0) return false;
  *event = events_[event_head_];
  event_head_ = (event_head_ + 1) % kEventCapacity;
  --event_count_;
  return true;
}

bool UdpBridgeCore::Handle(const std::uint8_t* data, std::size_t size, const UdpPeer& from,
                           double now, UdpEstimateBytes* reply) noexcept {
  ++counters_.received;
  // A stray host is refused before its bytes are even looked at.
  if (peer_locked_ && !FromPeer(from)) {
    Drop(UdpDropReason::kWrongPeer);
    return false;
  }
  switch (DecodeState(data, size, &state_datagram_)) {
    case UdpDecodeStatus::kOk: break;
    case UdpDecodeStatus::kShort: Drop(UdpDropReason::kShort); return false;
    case UdpDecodeStatus::kMalformed: Drop(UdpDropReason::kMalformed); return false;
    case UdpDecodeStatus::kWrongVersion: Drop(UdpDropReason::kWrongVersion); return false;
    case UdpDecodeStatus::kBadCrc: Drop(UdpDropReason::kBadCrc); return false;
  }
  const UdpStateDatagram& s = state_datagram_;
  if (s.dof != dof_) {
    Drop(UdpDropReason::kMalformed);
    return false;
  }
  UdpBridgeEvent event;
  event.time = now;
  event.peer = from;
  if (!peer_locked_) {
    peer_ = from;
    peer_locked_ = true;
    event.kind = UdpBridgeEvent::Kind::kPeerLocked;
    Push(event);
  }
  std::uint32_t flags = 0;
  bool start = state_ != UdpStreamState::kRunning;
  if (!start && s.session != session_) {
    ++counters_.restarts;
    event.kind = UdpBridgeEvent::Kind::kRestarted;
    event.from_sequence = session_;
    event.session = s.session;
    Push(event);
    start = true;
  }
  if (!start) {
    // Modulo 2^32: a sender may run for longer than 49 days at 1 kHz.
    const std::int32_t step = static_cast<std::int32_t>(s.sequence - last_sequence_);
    if (step == 0) {
      Drop(UdpDropReason::kDuplicate);
      return false;
    }
    if (step < 0) {
      Drop(UdpDropReason::kOutOfOrder);
      return false;
    }
    if (step > 1) {
      const std::uint32_t missed = static_cast<std::uint32_t>(step) - 1u;
      ++counters_.gaps;
      counters_.lost += missed;
      lost_in_stream_ += missed;
      flags |= UdpBridgeFlags::kGap;
      event.kind = UdpBridgeEvent::Kind::kGap;
      event.from_sequence = last_sequence_;
      event.to_sequence = s.sequence;
      Push(event);
    }
  } else {
    observer_->Reset();
    ++counters_.streams;
    session_ = s.session;
    lost_in_stream_ = 0;
    state_ = UdpStreamState::kRunning;
    flags |= UdpBridgeFlags::kStreamStart;
    event.kind = UdpBridgeEvent::Kind::kStreamStarted;
    event.session = s.session;
    event.to_sequence = s.sequence;
    Push(event);
  }
  last_sequence_ = s.sequence;
  last_receive_ = now;

  observer_->Step(s.t, s.q.data(), s.dq.data(), s.tau.data(), estimate_.tau_d_hat.data(),
                  estimate_.tau_fri_hat.data(), estimate_.tau_int_hat.data(), &estimate_.status);
  estimate_.session = s.session;
  estimate_.sequence = s.sequence;
  estimate_.t = s.t;
  estimate_.bridge_flags = flags;
  estimate_.lost = lost_in_stream_;
  EncodeEstimate(estimate_, reply);
  ++counters_.answered;
  return true;
}

void UdpBridgeCore::Tick(double now) noexcept {
  if (state_ != UdpStreamState::kRunning || !(now - last_receive_ > timeout_)) return;
  state_ = UdpStreamState::kTimedOut;
  ++counters_.timeouts;
  UdpBridgeEvent event;
  event.time = now;
  event.peer = peer_;
  event.kind = UdpBridgeEvent::Kind::kTimeout;
  event.from_sequence = last_sequence_;
  Push(event);
  if (!peer_configured_) {
    peer_locked_ = false;
    event.kind = UdpBridgeEvent::Kind::kPeerReleased;
    Push(event);
  }
}

// ---------------------------------------------------------------------------------------------
// Latency.

void LatencyHistogram::Add(double seconds) noexcept {
  if (!(seconds >= 0.0)) seconds = 0.0;
  const double us = seconds * 1e6;
  const int bin = us >= kBins ? kBins : static_cast<int>(us);
  ++bins_[bin];
  ++count_;
  if (seconds > max_) max_ = seconds;
}

void LatencyHistogram::Clear() noexcept {
  bins_.fill(0);
  count_ = 0;
  max_ = 0.0;
}

double LatencyHistogram::Quantile(double q) const noexcept {
  if (count_ == 0) return 0.0;
  const double rank = std::ceil(q * static_cast<double>(count_));
  const std::uint64_t target = rank < 1.0 ? 1 : static_cast<std::uint64_t>(rank);
  std::uint64_t seen = 0;
  for (int b = 0; b < kBins; ++b) {
    seen += bins_[b];
    if (seen >= target) return std::fmin(1e-6 * (b + 1), max_);
  }
  return max_;
}

// ---------------------------------------------------------------------------------------------
// The socket loop.

UniqueFd::UniqueFd(UniqueFd&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}

UniqueFd& UniqueFd::operator=(UniqueFd&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

UniqueFd::~UniqueFd() {
  if (fd_ >= 0) ::close(fd_);
}

namespace {

// A non-blocking IPv4 UDP socket bound to `listen`. Throws InputError naming --listen.
UniqueFd BindUdpSocket(const UdpEndpoint& listen) {
  const UdpPeer local = ResolveUdpEndpoint(listen, "--listen");
  UniqueFd fd(::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0));
  if (fd.get() < 0) {
    throw InputError("", 0, "--listen", std::string("cannot open a UDP socket: ") + std::strerror(errno));
  }
  const sockaddr_in addr = ToSockaddr(local);
  if (::bind(fd.get(), reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    const int err = errno;  // building the message may change errno
    throw InputError("", 0, "--listen", "cannot bind " + listen.ToString() + ": " + std::strerror(err));
  }
  return fd;
}

}  // namespace

UdpBridge::UdpBridge(const CertifiedGains& gains, const UdpBridgeOptions& options)
    : options_(options), core_(gains, options), socket_(BindUdpSocket(options.listen)) {}

UdpEndpoint UdpBridge::local_endpoint() const {
  sockaddr_in addr{};
  socklen_t len = sizeof addr;
  getsockname(socket_.get(), reinterpret_cast<sockaddr*>(&addr), &len);
  char host[INET_ADDRSTRLEN] = "";
  inet_ntop(AF_INET, &addr.sin_addr, host, sizeof host);
  return UdpEndpoint{host, ntohs(addr.sin_port)};
}

void UdpBridge::FlushEvents(int fd) {
  // At most this many event lines per statistics interval, so that a lossy link cannot flood the log;
  // the counters stay complete.
  constexpr int kMaxEventLinesPerInterval = 20;
  UdpBridgeEvent event;
  char line[256], text[200];
  while (core_.PopEvent(&event)) {
    if (events_this_interval_ >= kMaxEventLinesPerInterval) {
      ++suppressed_events_;
      continue;
    }
    ++events_this_interval_;
    const int n = std::snprintf(line, sizeof line, "wg2-observer-udp: %s\n",
                                FormatUdpBridgeEvent(event, text, sizeof text));
    if (fd >= 0 && n > 0) WriteAll(fd, line, static_cast<std::size_t>(n));
  }
}

void UdpBridge::WriteStats(int fd, double elapsed, const LatencyHistogram& latency, bool final_line) {
  if (fd < 0) return;
  const UdpBridgeCounters& c = core_.counters();
  char peer[32] = "none";
  if (core_.peer_locked()) FormatUdpPeer(core_.peer(), peer, sizeof peer);
  char dropped[512];
  int used = 0;
  for (int r = 0; r < kUdpDropReasonCount; ++r) {
    used += std::snprintf(dropped + used, sizeof dropped - used, "%s\"%s\":%llu", r ? "," : "",
                          ToString(static_cast<UdpDropReason>(r)),
                          static_cast<unsigned long long>(c.dropped[r]));
  }
  char line[1024];
  const int n = std::snprintf(
      line, sizeof line,
      "{\"%s\":%.3f,\"state\":\"%s\",\"peer\":\"%s\",\"received\":%llu,\"answered\":%llu,"
      "\"dropped\":{%s},\"gaps\":%llu,\"lost\":%llu,\"timeouts\":%llu,\"restarts\":%llu,"
      "\"streams\":%llu,\"events_suppressed\":%llu,"
      "\"latency_us\":{\"count\":%llu,\"p50\":%.0f,\"p99\":%.0f,\"max\":%.1f}}\n",
      final_line ? "final_t_s" : "t_s", elapsed, ToString(core_.state()), peer,
      static_cast<unsigned long long>(c.received), static_cast<unsigned long long>(c.answered),
      dropped, static_cast<unsigned long long>(c.gaps), static_cast<unsigned long long>(c.lost),
      static_cast<unsigned long long>(c.timeouts), static_cast<unsigned long long>(c.restarts),
      static_cast<unsigned long long>(c.streams),
      static_cast<unsigned long long>(suppressed_events_ + c.events_lost),
      static_cast<unsigned long long>(latency.count()), 1e6 * latency.Quantile(0.5),
      1e6 * latency.Quantile(0.99), 1e6 * latency.max());
  if (n > 0) WriteAll(fd, line, std::min<std::size_t>(static_cast<std::size_t>(n), sizeof line - 1));
}

void UdpBridge::Run(const std::atomic<bool>& stop, const UdpBridgeRunOptions& run) {
  const double start = MonotonicSeconds();
  double next_stats = start + options_.stats_interval_seconds;
  std::uint8_t buffer[2048];  // larger than any valid datagram: longer ones are seen as such
  UdpEstimateBytes reply;
  pollfd pfd{socket_.get(), POLLIN, 0};
  while (!stop.load(std::memory_order_relaxed)) {
    double now = MonotonicSeconds();
    if (run.duration_seconds > 0.0 && now - start >= run.duration_seconds) break;
    // Wake at least every 10 ms for the stop flag, the timeout and the statistics.
    const int wait_ms = static_cast<int>(std::fmax(0.0, std::fmin(0.010, next_stats - now)) * 1e3);
    const int ready = ::poll(&pfd, 1, wait_ms);
    if (ready > 0) {
      for (;;) {
        sockaddr_in from{};
        socklen_t from_len = sizeof from;
        // MSG_TRUNC: the datagram's real length, so that an oversized one is refused as such.
        const ssize_t n = ::recvfrom(socket_.get(), buffer, sizeof buffer, MSG_TRUNC | MSG_DONTWAIT,
                                     reinterpret_cast<sockaddr*>(&from), &from_len);
        if (n < 0) break;  // EAGAIN: drained (or an error to be retried at the next poll)
        const double received = MonotonicSeconds();
        const UdpPeer peer{ntohl(from.sin_addr.s_addr), ntohs(from.sin_port)};
        if (core_.Handle(buffer, static_cast<std::size_t>(n), peer, received, &reply)) {
          ::sendto(socket_.get(), reply.data(), reply.size(), 0,
                   reinterpret_cast<const sockaddr*>(&from), from_len);
          const double latency = MonotonicSeconds() - received;
          interval_latency_.Add(latency);
          total_latency_.Add(latency);
        }
      }
    }
    now = MonotonicSeconds();
    core_.Tick(now);
    FlushEvents(run.log_fd);
    if (now >= next_stats) {
      WriteStats(run.stats_fd, now - start, interval_latency_, false);
      interval_latency_.Clear();
      events_this_interval_ = 0;
      next_stats += options_.stats_interval_seconds;
      if (next_stats < now) next_stats = now + options_.stats_interval_seconds;
    }
  }
  FlushEvents(run.log_fd);
  WriteStats(run.stats_fd, MonotonicSeconds() - start, total_latency_, true);
}

bool EnterRealtimeScheduling(int priority, std::string* why) {
  std::string problems;
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    problems += std::string("mlockall: ") + std::strerror(errno);
  }
  sched_param param{};
  param.sched_priority = priority;
  const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  if (rc != 0) {
    if (!problems.empty()) problems += "; ";
    problems += "SCHED_FIFO " + std::to_string(priority) + ": " + std::strerror(rc);
  }
  if (why != nullptr) *why = problems;
  return problems.empty();
}

}  // namespace wg2
