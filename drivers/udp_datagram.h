// The datagrams of the real-time UDP bridge (wg2-observer-udp, drivers/udp_bridge.h): a joint-state
// datagram from the robot's controller to the observer, and the estimate datagram that answers it.
// The byte tables are in README.md, "The UDP real-time bridge"; this file is their one implementation.
//
// Both are fixed-size, little-endian, versioned (kUdpVersion) and end with the CRC-32 of every byte
// before it, computed by zlib's crc32() (the IEEE 802.3 / PNG / Ethernet CRC: polynomial 0x04C11DB7
// reflected, initial value and final xor 0xFFFFFFFF), so that a Simulink "UDP Send/Receive" pair with
// a "Byte Pack" block or a microcontroller with any standard CRC-32 routine can speak them. Joint
// arrays always hold kUdpMaxJoints entries; entries beyond `dof` are sent as 0 and ignored.
//
// Encoding and decoding are real-time safe (no allocation, no throw): the bridge runs them per sample.
#ifndef WG2_DRIVERS_UDP_DATAGRAM_H_
#define WG2_DRIVERS_UDP_DATAGRAM_H_

#include <array>
#include <cstddef>
#include <cstdint>

namespace wg2 {

inline constexpr std::uint16_t kUdpVersion = 1;
inline constexpr int kUdpMaxJoints = 6;
// Magic numbers as little-endian uint32: the bytes "WG2S" (state) and "WG2E" (estimate).
inline constexpr std::uint32_t kUdpStateMagic = 0x53324757u;
inline constexpr std::uint32_t kUdpEstimateMagic = 0x45324757u;
inline constexpr std::uint8_t kUdpKindState = 1;
inline constexpr std::uint8_t kUdpKindEstimate = 2;
inline constexpr std::size_t kUdpStateSize = 176;     // bytes, CRC included
inline constexpr std::size_t kUdpEstimateSize = 184;  // bytes, CRC included

// Bits of UdpEstimateDatagram::bridge_flags (what the bridge saw of the stream at this sample).
struct UdpBridgeFlags {
  // Sequence numbers were skipped just before this sample (lost or dropped datagrams).
  static constexpr std::uint32_t kGap = 1u << 0;
  // This sample starts a stream: the first from a newly locked peer, the first after a timeout, or
  // the first of a new session (restarted sender). The observer was reset before it.
  static constexpr std::uint32_t kStreamStart = 1u << 1;
};

// A joint-state sample (robot -> observer).
struct UdpStateDatagram {
  std::uint8_t dof = 0;
  // Chosen by the sender once per run (e.g. a random number or the start time); a new value tells the
  // bridge that the sender restarted, so its sequence numbers start afresh.
  std::uint32_t session = 0;
  std::uint32_t sequence = 0;  // +1 per sample (wraps around at 2^32)
  double t = 0.0;              // sample time [s]
  std::array<double, kUdpMaxJoints> q{};    // [rad or m]
  std::array<double, kUdpMaxJoints> dq{};   // [rad/s or m/s]
  std::array<double, kUdpMaxJoints> tau{};  // motor torque at the joints [N*m]
};

// The observer's answer to one state datagram (observer -> robot).
struct UdpEstimateDatagram {
  std::uint8_t dof = 0;
  std::uint32_t session = 0;   // of the state answered
  std::uint32_t sequence = 0;  // of the state answered
  double t = 0.0;              // of the state answered [s]
  std::uint32_t status = 0;        // observer status bits (NdoStatus, observer/ndo.h)
  std::uint32_t bridge_flags = 0;  // UdpBridgeFlags
  std::array<double, kUdpMaxJoints> tau_d_hat{};    // [N*m]
  std::array<double, kUdpMaxJoints> tau_fri_hat{};  // [N*m]
  std::array<double, kUdpMaxJoints> tau_int_hat{};  // [N*m]
  std::uint32_t lost = 0;  // sequence numbers skipped since the stream started
};

// Why a datagram could not be decoded; the checks run in this order.
enum class UdpDecodeStatus {
  kOk,
  kShort,         // fewer bytes than the fixed size
  kMalformed,     // more bytes than the fixed size, wrong magic, wrong kind, or dof not in 1..6
  kWrongVersion,  // magic right, version not kUdpVersion
  kBadCrc,        // the CRC does not match the bytes
};
const char* ToString(UdpDecodeStatus status);

using UdpStateBytes = std::array<std::uint8_t, kUdpStateSize>;
using UdpEstimateBytes = std::array<std::uint8_t, kUdpEstimateSize>;

// zlib crc32 of `size` bytes.
std::uint32_t UdpCrc32(const std::uint8_t* data, std::size_t size) noexcept;

void EncodeState(const UdpStateDatagram& state, UdpStateBytes* bytes) noexcept;
void EncodeEstimate(const UdpEstimateDatagram& estimate, UdpEstimateBytes* bytes) noexcept;

// Decode `size` received bytes; *out is written only when the result is kOk. Non-finite numbers are
// decoded as they are (the observer reports them with its fault bits).
UdpDecodeStatus DecodeState(const std::uint8_t* data, std::size_t size,
                            UdpStateDatagram* out) noexcept;
UdpDecodeStatus DecodeEstimate(const std::uint8_t* data, std::size_t size,
                               UdpEstimateDatagram* out) noexcept;

}  // namespace wg2

#endif  // WG2_DRIVERS_UDP_DATAGRAM_H_
