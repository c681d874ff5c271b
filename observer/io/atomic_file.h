// Reading and writing whole files at the boundary. Writes are atomic: the text goes to a temporary
// file in the same directory, is flushed to disk, and replaces the target by rename(2), so a reader
// never sees a half-written file and a failed write leaves the old file untouched.
#ifndef WG2_OBSERVER_IO_ATOMIC_FILE_H_
#define WG2_OBSERVER_IO_ATOMIC_FILE_H_

#include <cstddef>
#include <string>
#include <string_view>

namespace wg2 {

// What a file is read as, and the most it may hold. The limits are far above any real file of the
// kind (the WG2 model is 9 KiB, its certificate 3 KiB, an hour of a 1 kHz log about 500 MiB); they
// are there so that a wrong path (/dev/zero, a disk image) is refused at once with a message instead
// of being read until memory runs out.
struct TextFileKind {
  const char* what;       // "a model", for the messages
  std::size_t max_bytes;
};
inline constexpr std::size_t kMiB = std::size_t{1} << 20;
inline constexpr TextFileKind kModelFile{"a model", 16 * kMiB};
inline constexpr TextFileKind kCertificateFile{"a certificate", 16 * kMiB};
inline constexpr TextFileKind kLogFile{"a log", 1024 * kMiB};  // recorded logs, estimates, CSV tables
inline constexpr TextFileKind kTorqueProfileFile{"a torque profile", 256 * kMiB};
inline constexpr TextFileKind kAnyTextFile{"a text file", 1024 * kMiB};

// The whole file. Throws InputError (file, reason) when it cannot be read, is a directory or a
// device, or holds more than kind.max_bytes ("larger than 16 MiB, the limit for a model"). A pipe
// is read, up to the limit.
std::string ReadTextFile(const std::string& path, const TextFileKind& kind = kAnyTextFile);

// Throws InputError (file, reason) when the file cannot be written; the target is then unchanged.
void WriteFileAtomically(const std::string& path, std::string_view contents);

// The halves of an atomic write that the transaction of a command's outputs (observer/io/output_files.h)
// puts its rename after. A new, empty file next to `path` (named `path`.tmp.XXXXXX, with the
// permissions of a file the user creates), or `contents` written there and flushed to disk; returns
// its name. Throws InputError (path, field, reason) when it cannot be made; nothing is then left.
std::string CreateTemporaryNextTo(const std::string& path, const std::string& field);
std::string WriteTemporaryNextTo(const std::string& path, std::string_view contents,
                                 const std::string& field);

}  // namespace wg2

#endif  // WG2_OBSERVER_IO_ATOMIC_FILE_H_
