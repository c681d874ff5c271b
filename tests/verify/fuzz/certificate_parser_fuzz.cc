// libFuzzer target: the certificate parser (observer/io/certificate_json.h) on arbitrary bytes.
// The contract under test (issue 4, bad input): any input either parses or throws wg2::InputError;
// nothing else may escape (an uncaught exception aborts, which libFuzzer reports as a crash), and
// ASan/UBSan find memory errors and undefined behaviour. A certificate that parses must also
// survive a round trip: writing it and parsing it again gives the same text.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "observer/io/certificate_json.h"
#include "observer/io/input_error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  wg2::Certificate certificate;
  try {
    certificate = wg2::ParseCertificateJson(text, "fuzz-input");
  } catch (const wg2::InputError& e) {
    if (std::string(e.what()).find("fuzz-input") != 0) std::abort();  // the message names the file
    return 0;
  }
  const std::string written = wg2::CertificateToJson(certificate);
  try {
    const wg2::Certificate again = wg2::ParseCertificateJson(written, "round-trip");
    if (wg2::CertificateToJson(again) != written) std::abort();
  } catch (const wg2::InputError&) {
    std::abort();  // what the writer writes, the reader must read
  }
  return 0;
}
