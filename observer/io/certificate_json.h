// The certificate file (JSON, "format": "wg2-ndo-certificate/1"; docs/conventions.md section 8). Matrices are
// arrays of rows. The reader checks the format tag, every field's presence and type, matrix sizes
// against the joint count, and finiteness, and a key that appears twice in one object (at any depth;
// JSON parsers disagree on which one wins), and refuses anything else with InputError
// "file: field: reason" (JSON has no line numbers once parsed; a syntax error names the byte).
// Unknown top-level fields are ignored, so later versions can add figures.
#ifndef WG2_OBSERVER_IO_CERTIFICATE_JSON_H_
#define WG2_OBSERVER_IO_CERTIFICATE_JSON_H_

#include <string>
#include <string_view>

#include "observer/certificate.h"

namespace wg2 {

// Pretty-printed JSON; doubles printed to round-trip exactly.
std::string CertificateToJson(const Certificate& certificate);

Certificate ParseCertificateJson(std::string_view text, const std::string& source);

Certificate LoadCertificateFile(const std::string& path);

// Atomic (observer/io/atomic_file.h).
void WriteCertificateFile(const std::string& path, const Certificate& certificate);

}  // namespace wg2

#endif  // WG2_OBSERVER_IO_CERTIFICATE_JSON_H_
