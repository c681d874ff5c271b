#include "drivers/udp_datagram.h"

#include <cstring>

#include <zlib.h>

namespace wg2 {
namespace {

// Byte offsets (README.md, "The UDP real-time bridge" has the same tables): the header both
// datagrams start with, then each one's payload.
namespace header_offset {
constexpr std::size_t kMagic = 0, kVersion = 4, kKind = 6, kDof = 7, kSession = 8, kSequence = 12,
                      kT = 16;
}  // namespace header_offset
namespace state_offset {
constexpr std::size_t kQ = 24, kDq = 72, kTau = 120, kReserved = 168, kCrc = 172;
}  // namespace state_offset
namespace estimate_offset {
constexpr std::size_t kStatus = 24, kFlags = 28, kTauD = 32, kTauFri = 80, kTauInt = 128, kLost = 176,
                      kCrc = 180;
}  // namespace estimate_offset
static_assert(state_offset::kCrc + 4 == kUdpStateSize);
static_assert(estimate_offset::kCrc + 4 == kUdpEstimateSize);
static_assert(state_offset::kDq - state_offset::kQ == 8 * kUdpMaxJoints);
static_assert(estimate_offset::kTauFri - estimate_offset::kTauD == 8 * kUdpMaxJoints);

// Explicit little-endian byte order, whatever the host's.
void PutU16(std::uint8_t* p, std::uint16_t v) noexcept {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
void PutU32(std::uint8_t* p, std::uint32_t v) noexcept {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
void PutF64(std::uint8_t* p, double v) noexcept {
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);  // IEEE 754 binary64
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(bits >> (8 * i));
}
std::uint16_t GetU16(const std::uint8_t* p) noexcept {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
std::uint32_t GetU32(const std::uint8_t* p) noexcept {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(p[i]) << (8 * i);
  return v;
}
double GetF64(const std::uint8_t* p) noexcept {
  std::uint64_t bits = 0;
  for (int i = 0; i < 8; ++i) bits |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  double v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

void PutArray(std::uint8_t* p, const std::array<double, kUdpMaxJoints>& values, int dof) noexcept {
  for (int i = 0; i < kUdpMaxJoints; ++i) PutF64(p + 8 * i, i < dof ? values[i] : 0.0);
}
void GetArray(const std::uint8_t* p, std::array<double, kUdpMaxJoints>* values, int dof) noexcept {
  for (int i = 0; i < kUdpMaxJoints; ++i) (*values)[i] = i < dof ? GetF64(p + 8 * i) : 0.0;
}

// The header of either datagram (its dof, session, sequence and t).
template <typename Datagram>
void PutHeader(std::uint8_t* p, std::uint32_t magic, std::uint8_t kind, const Datagram& d) noexcept {
  namespace o = header_offset;
  PutU32(p + o::kMagic, magic);
  PutU16(p + o::kVersion, kUdpVersion);
  p[o::kKind] = kind;
  p[o::kDof] = d.dof;
  PutU32(p + o::kSession, d.session);
  PutU32(p + o::kSequence, d.sequence);
  PutF64(p + o::kT, d.t);
}
template <typename Datagram>
void GetHeader(const std::uint8_t* p, Datagram* d) noexcept {
  namespace o = header_offset;
  d->dof = p[o::kDof];
  d->session = GetU32(p + o::kSession);
  d->sequence = GetU32(p + o::kSequence);
  d->t = GetF64(p + o::kT);
}

// The checks common to both datagrams, in the documented order.
UdpDecodeStatus CheckFrame(const std::uint8_t* data, std::size_t size, std::size_t expected_size,
                           std::uint32_t magic, std::uint8_t kind, std::size_t crc_offset) noexcept {
  if (size < expected_size) return UdpDecodeStatus::kShort;
  if (size > expected_size) return UdpDecodeStatus::kMalformed;
  namespace o = header_offset;
  if (GetU32(data + o::kMagic) != magic) return UdpDecodeStatus::kMalformed;
  if (GetU16(data + o::kVersion) != kUdpVersion) return UdpDecodeStatus::kWrongVersion;
  if (GetU32(data + crc_offset) != UdpCrc32(data, crc_offset)) return UdpDecodeStatus::kBadCrc;
  const std::uint8_t dof = data[o::kDof];
  if (data[o::kKind] != kind || dof < 1 || dof > kUdpMaxJoints) return UdpDecodeStatus::kMalformed;
  return UdpDecodeStatus::kOk;
}

}  // namespace

const char* ToString(UdpDecodeStatus status) {
  switch (status) {
    case UdpDecodeStatus::kOk: return "ok";
    case UdpDecodeStatus::kShort: return "short";
    case UdpDecodeStatus::kMalformed: return "malformed";
    case UdpDecodeStatus::kWrongVersion: return "wrong_version";
    case UdpDecodeStatus::kBadCrc: return "bad_crc";
  }
  return "unknown";
}

std::uint32_t UdpCrc32(const std::uint8_t* data, std::size_t size) noexcept {
  return static_cast<std::uint32_t>(
      crc32(crc32(0L, Z_NULL, 0), data, static_cast<uInt>(size)));
}

void EncodeState(const UdpStateDatagram& s, UdpStateBytes* bytes) noexcept {
  namespace o = state_offset;
  std::uint8_t* p = bytes->data();
  const int dof = s.dof;
  PutHeader(p, kUdpStateMagic, kUdpKindState, s);
  PutArray(p + o::kQ, s.q, dof);
  PutArray(p + o::kDq, s.dq, dof);
  PutArray(p + o::kTau, s.tau, dof);
  PutU32(p + o::kReserved, 0);
  PutU32(p + o::kCrc, UdpCrc32(p, o::kCrc));
}

void EncodeEstimate(const UdpEstimateDatagram& e, UdpEstimateBytes* bytes) noexcept {
  namespace o = estimate_offset;
  std::uint8_t* p = bytes->data();
  const int dof = e.dof;
  PutHeader(p, kUdpEstimateMagic, kUdpKindEstimate, e);
  PutU32(p + o::kStatus, e.status);
  PutU32(p + o::kFlags, e.bridge_flags);
  PutArray(p + o::kTauD, e.tau_d_hat, dof);
  PutArray(p + o::kTauFri, e.tau_fri_hat, dof);
  PutArray(p + o::kTauInt, e.tau_int_hat, dof);
  PutU32(p + o::kLost, e.lost);
  PutU32(p + o::kCrc, UdpCrc32(p, o::kCrc));
}

UdpDecodeStatus DecodeState(const std::uint8_t* data, std::size_t size,
                            UdpStateDatagram* out) noexcept {
  namespace o = state_offset;
  const UdpDecodeStatus status =
      CheckFrame(data, size, kUdpStateSize, kUdpStateMagic, kUdpKindState, o::kCrc);
  if (status != UdpDecodeStatus::kOk) return status;
  GetHeader(data, out);
  GetArray(data + o::kQ, &out->q, out->dof);
  GetArray(data + o::kDq, &out->dq, out->dof);
  GetArray(data + o::kTau, &out->tau, out->dof);
  return status;
}

UdpDecodeStatus DecodeEstimate(const std::uint8_t* data, std::size_t size,
                               UdpEstimateDatagram* out) noexcept {
  namespace o = estimate_offset;
  const UdpDecodeStatus status =
      CheckFrame(data, size, kUdpEstimateSize, kUdpEstimateMagic, kUdpKindEstimate, o::kCrc);
  if (status != UdpDecodeStatus::kOk) return status;
  GetHeader(data, out);
  out->status = GetU32(data + o::kStatus);
  out->bridge_flags = GetU32(data + o::kFlags);
  GetArray(data + o::kTauD, &out->tau_d_hat, out->dof);
  GetArray(data + o::kTauFri, &out->tau_fri_hat, out->dof);
  GetArray(data + o::kTauInt, &out->tau_int_hat, out->dof);
  out->lost = GetU32(data + o::kLost);
  return status;
}

}  // namespace wg2
