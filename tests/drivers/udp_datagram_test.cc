// The datagram format of the UDP bridge (drivers/udp_datagram.h, byte tables in
// README.md, "The UDP real-time bridge"): the CRC is the standard CRC-32, fields sit at the documented offsets in
// little-endian order, encode/decode round-trip exactly, and every decoding failure has its reason.
#include "drivers/udp_datagram.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

namespace wg2 {
namespace {

std::uint32_t LittleEndian32(const std::uint8_t* p) {
  return p[0] | (p[1] << 8) | (p[2] << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
double LittleEndianDouble(const std::uint8_t* p) {
  std::uint64_t bits = 0;
  for (int i = 0; i < 8; ++i) bits |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  double v;
  std::memcpy(&v, &bits, 8);
  return v;
}

UdpStateDatagram SampleState() {
  UdpStateDatagram s;
  s.dof = 2;
  s.session = 0xA1B2C3D4u;
  s.sequence = 0x01020304u;
  s.t = 12.345;
  s.q = {0.25, -1.0 / 3.0};
  s.dq = {1.5, -2e-300};
  s.tau = {0.125, std::numeric_limits<double>::denorm_min()};
  return s;
}

TEST(UdpCrc32, IsTheStandardCrc32) {
  // The check value of CRC-32/ISO-HDLC (zlib, Ethernet, PNG) for the ASCII digits 1..9.
  const char* digits = "123456789";
  EXPECT_EQ(UdpCrc32(reinterpret_cast<const std::uint8_t*>(digits), 9), 0xCBF43926u);
}

TEST(UdpStateDatagram, FieldsSitAtTheDocumentedOffsetsLittleEndian) {
  UdpStateBytes b;
  EncodeState(SampleState(), &b);
  EXPECT_EQ(std::memcmp(b.data(), "WG2S", 4), 0);
  EXPECT_EQ(b[4], 1);  // version, little-endian uint16
  EXPECT_EQ(b[5], 0);
  EXPECT_EQ(b[6], kUdpKindState);
  EXPECT_EQ(b[7], 2);
  EXPECT_EQ(LittleEndian32(&b[8]), 0xA1B2C3D4u);
  EXPECT_EQ(b[12], 0x04);  // least significant byte first
  EXPECT_EQ(LittleEndian32(&b[12]), 0x01020304u);
  EXPECT_EQ(LittleEndianDouble(&b[16]), 12.345);
  EXPECT_EQ(LittleEndianDouble(&b[24]), 0.25);        // q1
  EXPECT_EQ(LittleEndianDouble(&b[32]), -1.0 / 3.0);  // q2
  EXPECT_EQ(LittleEndianDouble(&b[40]), 0.0);         // q3: unused joints are zero
  EXPECT_EQ(LittleEndianDouble(&b[72]), 1.5);         // dq1
  EXPECT_EQ(LittleEndianDouble(&b[120]), 0.125);      // tau1
  EXPECT_EQ(LittleEndian32(&b[168]), 0u);             // reserved
  EXPECT_EQ(LittleEndian32(&b[172]), UdpCrc32(b.data(), 172));
}

TEST(UdpStateDatagram, RoundTripsExactly) {
  const UdpStateDatagram s = SampleState();
  UdpStateBytes b;
  EncodeState(s, &b);
  UdpStateDatagram d;
  ASSERT_EQ(DecodeState(b.data(), b.size(), &d), UdpDecodeStatus::kOk);
  EXPECT_EQ(d.dof, s.dof);
  EXPECT_EQ(d.session, s.session);
  EXPECT_EQ(d.sequence, s.sequence);
  EXPECT_EQ(d.t, s.t);
  EXPECT_EQ(d.q, s.q);
  EXPECT_EQ(d.dq, s.dq);
  EXPECT_EQ(d.tau, s.tau);
}

TEST(UdpStateDatagram, NonFiniteNumbersArriveAsTheyAre) {
  UdpStateDatagram s = SampleState();
  s.q[0] = std::numeric_limits<double>::quiet_NaN();
  s.tau[1] = -std::numeric_limits<double>::infinity();
  UdpStateBytes b;
  EncodeState(s, &b);
  UdpStateDatagram d;
  ASSERT_EQ(DecodeState(b.data(), b.size(), &d), UdpDecodeStatus::kOk);
  EXPECT_TRUE(std::isnan(d.q[0]));
  EXPECT_EQ(d.tau[1], -std::numeric_limits<double>::infinity());
}

TEST(UdpEstimateDatagram, FieldsSitAtTheDocumentedOffsetsAndRoundTrip) {
  UdpEstimateDatagram e;
  e.dof = 2;
  e.session = 7;
  e.sequence = 99;
  e.t = 0.099;
  e.status = 0x18;
  e.bridge_flags = UdpBridgeFlags::kGap;
  e.tau_d_hat = {1.0, 2.0};
  e.tau_fri_hat = {3.0, 4.0};
  e.tau_int_hat = {5.0, 6.0};
  e.lost = 3;
  UdpEstimateBytes b;
  EncodeEstimate(e, &b);
  EXPECT_EQ(std::memcmp(b.data(), "WG2E", 4), 0);
  EXPECT_EQ(b[6], kUdpKindEstimate);
  EXPECT_EQ(LittleEndian32(&b[12]), 99u);
  EXPECT_EQ(LittleEndianDouble(&b[16]), 0.099);
  EXPECT_EQ(LittleEndian32(&b[24]), 0x18u);
  EXPECT_EQ(LittleEndian32(&b[28]), UdpBridgeFlags::kGap);
  EXPECT_EQ(LittleEndianDouble(&b[32]), 1.0);   // tau_d_hat1
  EXPECT_EQ(LittleEndianDouble(&b[88]), 4.0);   // tau_fri_hat2
  EXPECT_EQ(LittleEndianDouble(&b[128]), 5.0);  // tau_int_hat1
  EXPECT_EQ(LittleEndian32(&b[176]), 3u);
  EXPECT_EQ(LittleEndian32(&b[180]), UdpCrc32(b.data(), 180));
  UdpEstimateDatagram d;
  ASSERT_EQ(DecodeEstimate(b.data(), b.size(), &d), UdpDecodeStatus::kOk);
  EXPECT_EQ(d.sequence, 99u);
  EXPECT_EQ(d.status, 0x18u);
  EXPECT_EQ(d.tau_int_hat, e.tau_int_hat);
  EXPECT_EQ(d.lost, 3u);
}

TEST(UdpStateDatagram, EveryBadDatagramHasItsReason) {
  UdpStateBytes good;
  EncodeState(SampleState(), &good);
  UdpStateDatagram d;
  d.sequence = 12345;  // must stay untouched by failed decodes
  std::vector<std::uint8_t> b(good.begin(), good.end());
  EXPECT_EQ(DecodeState(b.data(), 0, &d), UdpDecodeStatus::kShort);
  EXPECT_EQ(DecodeState(b.data(), kUdpStateSize - 1, &d), UdpDecodeStatus::kShort);
  b.push_back(0);
  EXPECT_EQ(DecodeState(b.data(), b.size(), &d), UdpDecodeStatus::kMalformed);
  b.pop_back();

  auto with = [&](std::size_t offset, std::uint8_t value, bool fix_crc) {
    UdpStateBytes c = good;
    c[offset] = value;
    if (fix_crc) {
      const std::uint32_t crc = UdpCrc32(c.data(), 172);
      for (int i = 0; i < 4; ++i) c[172 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
    }
    return c;
  };
  UdpStateBytes c = with(0, 'X', true);
  EXPECT_EQ(DecodeState(c.data(), c.size(), &d), UdpDecodeStatus::kMalformed);
  c = with(4, 2, true);
  EXPECT_EQ(DecodeState(c.data(), c.size(), &d), UdpDecodeStatus::kWrongVersion);
  c = with(6, kUdpKindEstimate, true);
  EXPECT_EQ(DecodeState(c.data(), c.size(), &d), UdpDecodeStatus::kMalformed);
  c = with(7, 0, true);
  EXPECT_EQ(DecodeState(c.data(), c.size(), &d), UdpDecodeStatus::kMalformed);
  c = with(7, kUdpMaxJoints + 1, true);
  EXPECT_EQ(DecodeState(c.data(), c.size(), &d), UdpDecodeStatus::kMalformed);
  // Any single flipped bit after the header, CRC bytes included, is caught by the CRC.
  for (std::size_t offset = 8; offset < kUdpStateSize; ++offset) {
    c = good;
    c[offset] ^= static_cast<std::uint8_t>(1u << (offset % 8));
    ASSERT_EQ(DecodeState(c.data(), c.size(), &d), UdpDecodeStatus::kBadCrc) << "byte " << offset;
  }
  EXPECT_EQ(d.sequence, 12345u);
  // A state is not an estimate.
  UdpEstimateDatagram e;
  EXPECT_EQ(DecodeEstimate(good.data(), good.size(), &e), UdpDecodeStatus::kShort);
}

}  // namespace
}  // namespace wg2
