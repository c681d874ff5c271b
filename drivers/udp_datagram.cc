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

// What tells the two datagrams apart on the wire: their size, magic, kind and where the CRC sits
// (the last four bytes).
struct FrameLayout {
  std::size_t size;
  std::uint32_t magic;
  std::uint8_t kind;
  std::size_t crc_offset;
};
constexpr FrameLayout kStateFrame{kUdpStateSize, kUdpStateMagic, kUdpKindState, state_offset::kCrc};
constexpr FrameLayout kEstimateFrame{kUdpEstimateSize, kUdpEstimateMagic, kUdpKindEstimate,
                                     estimate_offset::kCrc};
constexpr const FrameLayout& FrameOf(const UdpStateDatagram&) { return kStateFrame; }
constexpr const FrameLayout& FrameOf(const UdpEstimateDatagram&) { return kEstimateFrame; }

// The header of either datagram (its dof, session, sequence and t).
template <typename Datagram>
void PutHeader(std::uint8_t* p, const FrameLayout& frame, const Datagram& d) noexcept {
  namespace o = header_offset;
  PutU32(p + o::kMagic, frame.magic);
  PutU16(p + o::kVersion, kUdpVersion);
  p[o::kKind] = frame.kind;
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

// Each datagram's payload, between the header and the CRC, in the order of its byte table.
void PutPayload(const UdpStateDatagram& s, std::uint8_t* p) noexcept {
  namespace o = state_offset;
  PutArray(p + o::kQ, s.q, s.dof);
  PutArray(p + o::kDq, s.dq, s.dof);
  PutArray(p + o::kTau, s.tau, s.dof);
  PutU32(p + o::kReserved, 0);
}
void GetPayload(const std::uint8_t* p, UdpStateDatagram* s) noexcept {
  namespace o = state_offset;
  GetArray(p + o::kQ, &s->q, s->dof);
  GetArray(p + o::kDq, &s->dq, s->dof);
  GetArray(p + o::kTau, &s->tau, s->dof);
}
void PutPayload(const UdpEstimateDatagram& e, std::uint8_t* p) noexcept {
  namespace o = estimate_offset;
  PutU32(p + o::kStatus, e.status);
  PutU32(p + o::kFlags, e.bridge_flags);
  PutArray(p + o::kTauD, e.tau_d_hat, e.dof);
  PutArray(p + o::kTauFri, e.tau_fri_hat, e.dof);
  PutArray(p + o::kTauInt, e.tau_int_hat, e.dof);
  PutU32(p + o::kLost, e.lost);
}
void GetPayload(const std::uint8_t* p, UdpEstimateDatagram* e) noexcept {
  namespace o = estimate_offset;
  e->status = GetU32(p + o::kStatus);
  e->bridge_flags = GetU32(p + o::kFlags);
  GetArray(p + o::kTauD, &e->tau_d_hat, e->dof);
  GetArray(p + o::kTauFri, &e->tau_fri_hat, e->dof);
  GetArray(p + o::kTauInt, &e->tau_int_hat, e->dof);
  e->lost = GetU32(p + o::kLost);
}

// The checks common to both datagrams, in the documented order.
UdpDecodeStatus CheckFrame(const std::uint8_t* data, std::size_t size,
                           const FrameLayout& frame) noexcept {
  if (size < frame.size) return UdpDecodeStatus::kShort;
  if (size > frame.size) return UdpDecodeStatus::kMalformed;
  namespace o = header_offset;
  if (GetU32(data + o::kMagic) != frame.magic) return UdpDecodeStatus::kMalformed;
  if (GetU16(data + o::kVersion) != kUdpVersion) return UdpDecodeStatus::kWrongVersion;
  if (GetU32(data + frame.crc_offset) != UdpCrc32(data, frame.crc_offset)) {
    return UdpDecodeStatus::kBadCrc;
  }
  const std::uint8_t dof = data[o::kDof];
  if (data[o::kKind] != frame.kind || dof < 1 || dof > kUdpMaxJoints) {
    return UdpDecodeStatus::kMalformed;
  }
  return UdpDecodeStatus::kOk;
}

// Header, payload, CRC: the whole datagram.
template <typename Datagram>
void Encode(const Datagram& d, std::uint8_t* p) noexcept {
  const FrameLayout& frame = FrameOf(d);
  PutHeader(p, frame, d);
  PutPayload(d, p);
  PutU32(p + frame.crc_offset, UdpCrc32(p, frame.crc_offset));
}
template <typename Datagram>
UdpDecodeStatus Decode(const std::uint8_t* data, std::size_t size, Datagram* out) noexcept {
  const UdpDecodeStatus status = CheckFrame(data, size, FrameOf(*out));
  if (status != UdpDecodeStatus::kOk) return status;
  GetHeader(data, out);
  GetPayload(data, out);
  return status;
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
  Encode(s, bytes->data());
}

void EncodeEstimate(const UdpEstimateDatagram& e, UdpEstimateBytes* bytes) noexcept {
  Encode(e, bytes->data());
}

UdpDecodeStatus DecodeState(const std::uint8_t* data, std::size_t size,
                            UdpStateDatagram* out) noexcept {
  return Decode(data, size, out);
}

UdpDecodeStatus DecodeEstimate(const std::uint8_t* data, std::size_t size,
                               UdpEstimateDatagram* out) noexcept {
  return Decode(data, size, out);
}

}  // namespace wg2
