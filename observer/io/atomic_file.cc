#include "observer/io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "observer/io/input_error.h"

namespace wg2 {

std::string ReadTextFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", std::string("cannot open for reading: ") + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path, 0, "", "read error");
  return text.str();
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
