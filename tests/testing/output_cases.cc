#include "tests/testing/output_cases.h"

#include <filesystem>

#include "observer/io/atomic_file.h"
#include "tests/testing/command_run.h"

namespace wg2::testing {
namespace {

namespace fs = std::filesystem;

// Every entry under `root` by relative name: a file's bytes, a link's target, or a folder mark.
std::map<std::string, std::string> Snapshot(const fs::path& root) {
  std::map<std::string, std::string> entries;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(root)) {
    const std::string name = fs::relative(e.path(), root).string();
    const fs::file_status status = e.symlink_status();
    if (fs::is_symlink(status)) {
      entries[name] = "symbolic link to " + fs::read_symlink(e.path()).string();
    } else if (fs::is_directory(status)) {
      entries[name] = "directory";
    } else {
      entries[name] = "file: " + ReadTextFile(e.path().string());
    }
  }
  return entries;
}

std::string Differences(const std::map<std::string, std::string>& before,
                        const std::map<std::string, std::string>& after) {
  std::string out;
  for (const auto& [name, what] : before) {
    const auto it = after.find(name);
    if (it == after.end()) out += "  " + name + " was removed\n";
    else if (it->second != what) out += "  " + name + " was changed\n";
  }
  for (const auto& [name, what] : after) {
    if (before.count(name) == 0) out += "  " + name + " was left behind\n";
  }
  return out;
}

}  // namespace

std::string RunRefusedOutputCase(const OutputCase& c, const CaseFolder& folder,
                                 const std::string& folder_path) {
  const fs::path root(folder_path);
  fs::remove_all(root);
  fs::create_directories(root);
  for (const auto& [name, bytes] : folder.files) WriteFileAtomically((root / name).string(), bytes);
  for (const auto& [name, target] : folder.hard_links) fs::create_hard_link(root / target, root / name);
  for (const auto& [name, target] : folder.symlinks) fs::create_symlink(target, root / name);
  for (const std::string& name : folder.directories) fs::create_directories(root / name);
  const std::map<std::string, std::string> before = Snapshot(root);

  const CommandRun run = RunCommand("cd " + folder_path + " && " + c.command, c.args, folder_path);
  std::string problems;
  if (run.exit_code != 1) problems += "  exit code " + std::to_string(run.exit_code) + ", not 1\n";
  for (const std::string& part : c.message) {
    if (run.err.find(part) == std::string::npos) problems += "  stderr lacks \"" + part + "\"\n";
  }
  problems += Differences(before, Snapshot(root));
  if (problems.empty()) return "";
  return c.args + ":\n" + problems + "stderr: " + run.err;
}

}  // namespace wg2::testing
