#include "observer/io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>

#include "observer/io/input_error.h"

namespace wg2 {

namespace {

std::string LimitText(const TextFileKind& kind) {
  const std::string limit = kind.max_bytes % kMiB == 0 ? std::to_string(kind.max_bytes / kMiB) + " MiB"
                                                       : std::to_string(kind.max_bytes) + " bytes";
  return "larger than " + limit + ", the limit for " + std::string(kind.what);
}

// Why the file at `fd` is not one to read as `kind` (empty when it is): a directory, a device or a
// socket never is (/dev/zero would never end), a regular file is when it is within the limit.
std::string RefusalOf(int fd, const TextFileKind& kind) {
  struct stat info {};
  if (::fstat(fd, &info) != 0) return std::string("cannot read: ") + std::strerror(errno);
  if (S_ISDIR(info.st_mode)) return std::string("is a directory, not ") + kind.what;
  if (!S_ISREG(info.st_mode) && !S_ISFIFO(info.st_mode)) {
    return std::string("is not a regular file (a device or a socket), not ") + kind.what;
  }
  if (S_ISREG(info.st_mode) && static_cast<std::size_t>(info.st_size) > kind.max_bytes) {
    return LimitText(kind);
  }
  return {};
}

}  // namespace

std::string ReadTextFile(const std::string& path, const TextFileKind& kind) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InputError(path, 0, "", std::string("cannot open for reading: ") + std::strerror(errno));
  const auto fail = [&](const std::string& reason) {
    ::close(fd);
    throw InputError(path, 0, "", reason);
  };
  if (const std::string refusal = RefusalOf(fd, kind); !refusal.empty()) fail(refusal);
  // Read to the end, and stop past the limit: a pipe has no size to check beforehand, and a
  // regular file may grow while it is read.
  std::string text;
  char buffer[1 << 16];
  while (true) {
    const ssize_t got = ::read(fd, buffer, sizeof buffer);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) fail(std::string("read error: ") + std::strerror(errno));
    if (got == 0) break;
    if (text.size() + static_cast<std::size_t>(got) > kind.max_bytes) fail(LimitText(kind));
    text.append(buffer, static_cast<std::size_t>(got));
  }
  ::close(fd);
  return text;
}

std::string CreateTemporaryNextTo(const std::string& path, const std::string& field) {
  // Next to the target so that rename(2) stays within one file system.
  std::string pattern = path + ".tmp.XXXXXX";
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  const int fd = mkstemp(name.data());
  if (fd < 0) {
    throw InputError(path, 0, field, std::string("cannot create a temporary file next to it: ") +
                                         std::strerror(errno));
  }
  // mkstemp creates the file 0600; a result file is as readable as any other the user writes.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  const bool permitted = ::fchmod(fd, 0666 & ~mask) == 0;
  const int error = errno;
  ::close(fd);
  if (!permitted) {
    ::unlink(name.data());
    throw InputError(path, 0, field, std::string("cannot set permissions: ") + std::strerror(error));
  }
  return name.data();
}

std::string WriteTemporaryNextTo(const std::string& path, std::string_view contents,
                                 const std::string& field) {
  const std::string name = CreateTemporaryNextTo(path, field);
  const int fd = ::open(name.c_str(), O_WRONLY | O_CLOEXEC);
  auto fail = [&](const char* what) {
    const int error = errno;
    if (fd >= 0) ::close(fd);
    ::unlink(name.c_str());
    throw InputError(path, 0, field, std::string(what) + ": " + std::strerror(error));
  };
  if (fd < 0) fail("cannot write");
  size_t written = 0;
  while (written < contents.size()) {
    const ssize_t n = ::write(fd, contents.data() + written, contents.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("cannot write");
    }
    written += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) fail("cannot flush to disk");
  if (::close(fd) != 0) {
    const int error = errno;
    ::unlink(name.c_str());
    throw InputError(path, 0, field, std::string("cannot close: ") + std::strerror(error));
  }
  return name;
}

void WriteFileAtomically(const std::string& path, std::string_view contents) {
  const std::string temporary = WriteTemporaryNextTo(path, contents, "");
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const int error = errno;
    ::unlink(temporary.c_str());
    throw InputError(path, 0, "", std::string("cannot replace: ") + std::strerror(error));
  }
}

}  // namespace wg2
