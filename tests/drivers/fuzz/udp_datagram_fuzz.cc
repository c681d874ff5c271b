// libFuzzer target: the UDP bridge's datagram decoder (drivers/udp_datagram.h) on arbitrary bytes.
// The first byte is the harness's: bit 0 picks the state or the estimate decoder, bit 1 has the
// harness write a correct CRC-32 into the last four bytes first, so that mutations reach the checks
// after the CRC (kind, joint count) and the payload instead of stopping at kBadCrc.
// The contract under test: decoding never reads outside the bytes, never throws (it is noexcept,
// real-time code), and a decoded datagram encodes to bytes that decode to the same fields, bit for
// bit (NaN payloads included: the decoder passes non-finite numbers on for the observer to flag).
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "drivers/udp_datagram.h"

namespace {

bool SameBits(const std::array<double, wg2::kUdpMaxJoints>& a, const std::array<double, wg2::kUdpMaxJoints>& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

void CheckState(const std::uint8_t* data, std::size_t size) {
  wg2::UdpStateDatagram s;
  if (wg2::DecodeState(data, size, &s) != wg2::UdpDecodeStatus::kOk) return;
  if (s.dof < 1 || s.dof > wg2::kUdpMaxJoints) std::abort();
  wg2::UdpStateBytes bytes;
  wg2::EncodeState(s, &bytes);
  wg2::UdpStateDatagram again;
  if (wg2::DecodeState(bytes.data(), bytes.size(), &again) != wg2::UdpDecodeStatus::kOk) std::abort();
  if (again.dof != s.dof || again.session != s.session || again.sequence != s.sequence ||
      std::memcmp(&again.t, &s.t, sizeof s.t) != 0 || !SameBits(again.q, s.q) || !SameBits(again.dq, s.dq) ||
      !SameBits(again.tau, s.tau)) {
    std::abort();
  }
}

void CheckEstimate(const std::uint8_t* data, std::size_t size) {
  wg2::UdpEstimateDatagram e;
  if (wg2::DecodeEstimate(data, size, &e) != wg2::UdpDecodeStatus::kOk) return;
  wg2::UdpEstimateBytes bytes;
  wg2::EncodeEstimate(e, &bytes);
  wg2::UdpEstimateDatagram again;
  if (wg2::DecodeEstimate(bytes.data(), bytes.size(), &again) != wg2::UdpDecodeStatus::kOk) std::abort();
  if (again.dof != e.dof || again.session != e.session || again.sequence != e.sequence ||
      std::memcmp(&again.t, &e.t, sizeof e.t) != 0 || again.status != e.status ||
      again.bridge_flags != e.bridge_flags || again.lost != e.lost || !SameBits(again.tau_d_hat, e.tau_d_hat) ||
      !SameBits(again.tau_fri_hat, e.tau_fri_hat) || !SameBits(again.tau_int_hat, e.tau_int_hat)) {
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool estimate = data[0] & 1u, fix_crc = data[0] & 2u;
  // A copy of exactly the datagram's bytes, so that ASan catches a read past its end.
  std::vector<std::uint8_t> datagram(data + 1, data + size);
  if (fix_crc && datagram.size() >= 4) {
    const std::uint32_t crc = wg2::UdpCrc32(datagram.data(), datagram.size() - 4);
    for (int i = 0; i < 4; ++i) datagram[datagram.size() - 4 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
  }
  const std::uint8_t* bytes = datagram.empty() ? nullptr : datagram.data();
  if (estimate) {
    CheckEstimate(bytes, datagram.size());
  } else {
    CheckState(bytes, datagram.size());
  }
  return 0;
}
