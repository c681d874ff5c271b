// The files a command writes, as one transaction (README.md, "Commands"). Before any work that takes
// time, a command declares the files it reads and the files it writes; each declaration is checked at
// once, so that a run that could not write all its outputs, or that would write one over an input or
// over another output, is refused before it starts. The outputs are then written as temporaries next to
// their targets and renamed over them only when every one is ready (Commit): a run that fails on any
// of them leaves none, and the files it was to replace as they were.
//
//   OutputFiles files;
//   files.Input("--log", log_path);
//   files.Output("--out", out_path);
//   files.Output("--plot", plot_path);         // an empty path (option not given) is no file
//   ... the work ...
//   files.Write(out_path, csv.text());         // a temporary next to out_path
//   DrawPlot(spec, plot_path, &files);         // gnuplot draws into a temporary too (observer/io/plot.h)
//   files.Commit();                            // every temporary renamed over its target
//
// An OutputFiles destroyed before Commit (an exception, an early return) removes its temporaries.
// Two paths are the same file when they resolve to the same path (std::filesystem::weakly_canonical:
// "./a", "d/../a", a symbolic link to a folder) or name the same existing file (device and inode: hard
// and symbolic links to it).
#ifndef WG2_OBSERVER_IO_OUTPUT_FILES_H_
#define WG2_OBSERVER_IO_OUTPUT_FILES_H_

#include <sys/types.h>

#include <string>
#include <string_view>
#include <vector>

namespace wg2 {

class OutputFiles {
 public:
  OutputFiles() = default;
  ~OutputFiles();  // removes the temporaries not committed
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;

  // Each declaration names the option that gave the path (messages name it) and throws InputError
  // (path, option, reason) when the path is the same file as one declared before and one of the two is
  // written, or, for a file written, when it cannot be: its folder missing or not writable, the path a
  // folder or (but for Append) something else than a regular file. An empty path declares nothing.

  // A file the command reads.
  void Input(const std::string& option, const std::string& path);
  // A file the command writes whole (through Write or Stage and Commit).
  void Output(const std::string& option, const std::string& path);
  // A file the command reads and rewrites in place (--update-model): it may be the same file as the
  // input declared by `same_file_option` (the --model it updates), and as no other declared file.
  void Update(const std::string& option, const std::string& path,
              const std::string& same_file_option = "");
  // A file the command appends to as it runs (a statistics log): not part of the transaction, only
  // checked (it may be a pipe or a terminal).
  void Append(const std::string& option, const std::string& path);

  // `contents` into a new temporary next to the declared output (or update) `path`, flushed to disk.
  // Throws InputError (path, option, reason) when it cannot be written; std::logic_error when `path`
  // was not declared or is already staged.
  void Write(const std::string& path, std::string_view contents);
  // The name of a new, empty temporary next to the declared output `path`, for another program to
  // write (gnuplot); what it holds at Commit replaces `path`. Throws as Write.
  std::string Stage(const std::string& path);
  // Removes what was staged for `path` (a program that failed to write it).
  void Discard(const std::string& path);
  // The option that declared `path` (for messages), or "" when it was not declared.
  std::string OptionOf(const std::string& path) const;

  // Renames every staged temporary over its target. Throws InputError when a rename fails (the file
  // system changed since the checks): the targets not yet replaced are left as they were, the ones
  // that did not exist before are removed again, and the message names those already replaced.
  void Commit();

 private:
  enum class Role { kInput, kOutput, kUpdate, kAppend };
  struct File {
    std::string option, path;
    Role role;
    std::string same_file_option;  // kUpdate: the input it may be
    std::string resolved;          // weakly_canonical of the absolute path
    bool exists = false;
    dev_t device = 0;
    ino_t inode = 0;
  };
  struct Staged {
    std::string target, temporary, option;
    bool target_existed;  // a target made by this commit is removed again when a later rename fails
    bool flushed;         // written by Write (flushed there), else by another program
  };

  void Declare(const std::string& option, const std::string& path, Role role,
               const std::string& same_file_option);
  const File& Declared(const std::string& path) const;  // std::logic_error when not declared
  std::vector<File> files_;
  std::vector<Staged> staged_;
};

}  // namespace wg2

#endif  // WG2_OBSERVER_IO_OUTPUT_FILES_H_
