#include "observer/io/output_files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include "observer/io/atomic_file.h"
#include "observer/io/input_error.h"

namespace wg2 {
namespace {

namespace fs = std::filesystem;

// The path with every existing part resolved (symbolic links, "." and ".."), so that two spellings
// of one path compare equal; the lexical form when even that fails.
std::string Resolved(const std::string& path) {
  std::error_code error;
  const fs::path absolute = fs::absolute(path, error);
  if (error) return fs::path(path).lexically_normal().string();
  const fs::path resolved = fs::weakly_canonical(absolute, error);
  return (error ? absolute.lexically_normal() : resolved).string();
}

std::string Errno(int error) { return std::strerror(error); }

// Why a file cannot be written at `path` (replaced by a rename from its folder, or appended to), or
// "" when it can. `status` is stat(2) of the path when `exists`.
std::string WhyNotWritable(const std::string& path, bool exists, const struct stat& status, bool append) {
  const std::string name = fs::path(path).filename().string();
  if (name.empty() || name == "." || name == "..") return "names a directory, not a file";
  if (exists && S_ISDIR(status.st_mode)) return "is a directory";
  if (exists && append) return ::access(path.c_str(), W_OK) == 0 ? "" : "cannot write: " + Errno(errno);
  if (exists && !S_ISREG(status.st_mode)) return "is not a regular file";
  std::string folder = fs::path(path).parent_path().string();
  if (folder.empty()) folder = ".";
  struct stat folder_status {};
  if (::stat(folder.c_str(), &folder_status) != 0) {
    return errno == ENOENT ? "the directory " + folder + " does not exist"
                           : "cannot use the directory " + folder + ": " + Errno(errno);
  }
  if (!S_ISDIR(folder_status.st_mode)) return folder + " is not a directory";
  // A new file is made in the folder (the temporary, or the appended file): it must be writable.
  if (::access(folder.c_str(), W_OK | X_OK) != 0) {
    return "cannot write in the directory " + folder + ": " + Errno(errno);
  }
  return "";
}

bool Exists(const std::string& path) {
  struct stat status {};
  return ::lstat(path.c_str(), &status) == 0;
}

}  // namespace

OutputFiles::~OutputFiles() {
  for (const Staged& s : staged_) ::unlink(s.temporary.c_str());
}

void OutputFiles::Input(const std::string& option, const std::string& path) {
  Declare(option, path, Role::kInput, "");
}

void OutputFiles::Output(const std::string& option, const std::string& path) {
  Declare(option, path, Role::kOutput, "");
}

void OutputFiles::Update(const std::string& option, const std::string& path,
                         const std::string& same_file_option) {
  Declare(option, path, Role::kUpdate, same_file_option);
}

void OutputFiles::Append(const std::string& option, const std::string& path) {
  Declare(option, path, Role::kAppend, "");
}

void OutputFiles::Declare(const std::string& option, const std::string& path, Role role,
                          const std::string& same_file_option) {
  if (path.empty()) return;
  File file{option, path, role, same_file_option, Resolved(path)};
  struct stat status {};
  file.exists = ::stat(path.c_str(), &status) == 0;
  if (file.exists) {
    file.device = status.st_dev;
    file.inode = status.st_ino;
  }
  if (role != Role::kInput) {
    const std::string why = WhyNotWritable(path, file.exists, status, role == Role::kAppend);
    if (!why.empty()) throw InputError(path, 0, option, why);
  }
  auto describe = [](const File& f) {
    switch (f.role) {
      case Role::kInput: return "the " + f.option + " input";
      case Role::kOutput: return "the " + f.option + " output";
      case Role::kUpdate: return "the " + f.option + " file, which it rewrites in place";
      case Role::kAppend: return "the " + f.option + " log";
    }
    return f.option;
  };
  for (const File& other : files_) {
    if (role == Role::kInput && other.role == Role::kInput) continue;  // reading twice is harmless
    const bool same = file.resolved == other.resolved ||
                      (file.exists && other.exists && file.device == other.device &&
                       file.inode == other.inode);
    if (!same) continue;
    // The model an update rewrites may be the --model it starts from: that is what it updates.
    const File& update = role == Role::kUpdate ? file : other;
    const File& input = role == Role::kUpdate ? other : file;
    if (update.role == Role::kUpdate && input.role == Role::kInput && !update.same_file_option.empty() &&
        input.option == update.same_file_option) {
      continue;
    }
    // The message names the file written (the later one when both are) and what it would destroy.
    const File& written = role == Role::kInput ? other : file;
    const File& lost = role == Role::kInput ? file : other;
    const std::string where =
        written.path == lost.path ? " is also " : " is the same file as " + lost.path + ", ";
    throw InputError("", 0, written.option, written.path + where + describe(lost) + "; choose another path");
  }
  files_.push_back(std::move(file));
}

const OutputFiles::File& OutputFiles::Declared(const std::string& path) const {
  for (const File& f : files_) {
    if (f.path == path && (f.role == Role::kOutput || f.role == Role::kUpdate)) {
      for (const Staged& s : staged_) {
        if (s.target == path) throw std::logic_error("output " + path + " is staged twice");
      }
      return f;
    }
  }
  throw std::logic_error("output " + path + " was not declared before it was written");
}

void OutputFiles::Write(const std::string& path, std::string_view contents) {
  const File& f = Declared(path);
  const bool existed = Exists(path);
  staged_.push_back({path, WriteTemporaryNextTo(path, contents, f.option), f.option, existed, true});
}

std::string OutputFiles::Stage(const std::string& path) {
  const File& f = Declared(path);
  const bool existed = Exists(path);
  staged_.push_back({path, CreateTemporaryNextTo(path, f.option), f.option, existed, false});
  return staged_.back().temporary;
}

void OutputFiles::Discard(const std::string& path) {
  auto it = std::find_if(staged_.begin(), staged_.end(), [&](const Staged& s) { return s.target == path; });
  if (it == staged_.end()) return;
  ::unlink(it->temporary.c_str());
  staged_.erase(it);
}

std::string OutputFiles::OptionOf(const std::string& path) const {
  for (const File& f : files_) {
    if (f.path == path) return f.option;
  }
  return "";
}

void OutputFiles::Commit() {
  std::vector<Staged> staged;
  staged.swap(staged_);  // from here on this object owns no temporary: each is renamed or removed
  auto remove_from = [&](size_t first) {
    for (size_t k = first; k < staged.size(); ++k) ::unlink(staged[k].temporary.c_str());
  };
  // What another program wrote reaches the disk before it replaces anything (Write flushed its own).
  for (size_t k = 0; k < staged.size(); ++k) {
    if (staged[k].flushed) continue;
    const int fd = ::open(staged[k].temporary.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0 || ::fsync(fd) != 0) {
      const int error = errno;
      if (fd >= 0) ::close(fd);
      remove_from(0);
      throw InputError(staged[k].target, 0, staged[k].option,
                       "cannot flush to disk: " + Errno(error) + "; no output was written");
    }
    ::close(fd);
  }
  for (size_t k = 0; k < staged.size(); ++k) {
    if (std::rename(staged[k].temporary.c_str(), staged[k].target.c_str()) == 0) continue;
    const int error = errno;
    remove_from(k);
    std::string replaced;
    for (size_t j = 0; j < k; ++j) {
      if (!staged[j].target_existed) {
        ::unlink(staged[j].target.c_str());
      } else {
        replaced += (replaced.empty() ? "" : ", ") + staged[j].target;
      }
    }
    throw InputError(staged[k].target, 0, staged[k].option,
                     "cannot replace: " + Errno(error) +
                         (replaced.empty() ? "; no output was written" : "; already replaced: " + replaced));
  }
}

}  // namespace wg2
