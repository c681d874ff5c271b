#include "observer/io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "observer/io/input_error.h"

namespace wg2 {

std::string ReadTextFile(const std::string& path) {
  // A directory opens as a stream and reads as empty, which each format then reports as a file
  // without content ("must be a mapping", "no header line"): say what it is instead.
  struct stat status {};
  if (::stat(path.c_str(), &status) == 0 && S_ISDIR(status.st_mode)) {
    throw InputError(path, 0, "", "is a directory, not a file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", std::string("cannot open for reading: ") + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path, 0, "", "read error");
  return text.str();
}

void WriteFileAtomically(const std::string& path, std::string_view contents) {
  // The temporary lives next to the target so that rename(2) stays within one file system.
  std::string pattern = path + ".tmp.XXXXXX";
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  const int fd = mkstemp(name.data());
  if (fd < 0) {
    throw InputError(path, 0, "", std::string("cannot create a temporary file next to it: ") +
                                      std::strerror(errno));
  }
  auto fail = [&](const char* what) {
    const int error = errno;
    ::close(fd);
    ::unlink(name.data());
    throw InputError(path, 0, "", std::string(what) + ": " + std::strerror(error));
  };
  size_t written = 0;
  while (written < contents.size()) {
    const ssize_t n = ::write(fd, contents.data() + written, contents.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("cannot write");
    }
    written += static_cast<size_t>(n);
  }
  // mkstemp creates the file 0600; a result file is as readable as any other the user writes.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  if (::fchmod(fd, 0666 & ~mask) != 0) fail("cannot set permissions");
  if (::fsync(fd) != 0) fail("cannot flush to disk");
  if (::close(fd) != 0) {
    const int error = errno;
    ::unlink(name.data());
    throw InputError(path, 0, "", std::string("cannot close: ") + std::strerror(error));
  }
  if (std::rename(name.data(), path.c_str()) != 0) {
    const int error = errno;
    ::unlink(name.data());
    throw InputError(path, 0, "", std::string("cannot replace: ") + std::strerror(error));
  }
}

}  // namespace wg2
