// The transaction of a command's outputs (observer/io/output_files.h) on its own: what the commands'
// tables (tests/*/command_test.cc) cannot provoke, a rename that fails at the commit, and the rules
// of declaration.
#include "observer/io/output_files.h"

#include <unistd.h>

#include <filesystem>
#include <iterator>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "observer/io/atomic_file.h"
#include "observer/io/input_error.h"

namespace wg2 {
namespace {

namespace fs = std::filesystem;

// A fresh, empty folder per test.
std::string Folder() {
  const std::string dir = ::testing::TempDir() + "wg2_output_files_" + std::to_string(::getpid()) + "_" +
                          ::testing::UnitTest::GetInstance()->current_test_info()->name();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// How many entries `dir` holds (a temporary left behind is one more).
int Entries(const std::string& dir) {
  return static_cast<int>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

TEST(OutputFiles, ACommitWhoseSecondRenameFailsLeavesNoNewOutputAndNoTemporary) {
  const std::string dir = Folder(), a = dir + "/a.csv", b = dir + "/b.csv";
  OutputFiles files;
  files.Output("--a", a);
  files.Output("--b", b);
  files.Write(a, "first\n");
  files.Write(b, "second\n");
  // The file system changes under the command: b becomes a folder that holds a file.
  fs::create_directories(b + "/inside");
  try {
    files.Commit();
    ADD_FAILURE() << "committed over a folder";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), b);
    EXPECT_EQ(e.field(), "--b");
    EXPECT_NE(e.reason().find("cannot replace"), std::string::npos) << e.what();
    EXPECT_NE(e.reason().find("no output was written"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(a));  // renamed first, removed again
  EXPECT_EQ(Entries(dir), 1);   // only the folder b: no temporary left
}

TEST(OutputFiles, DestroyedBeforeCommitItLeavesTheTargetsAsTheyWere) {
  const std::string dir = Folder(), a = dir + "/a.csv", b = dir + "/b.png";
  WriteFileAtomically(a, "earlier\n");
  {
    OutputFiles files;
    files.Output("--out", a);
    files.Output("--plot", b);
    files.Write(a, "new\n");
    const std::string drawn = files.Stage(b);
    EXPECT_EQ(fs::path(drawn).parent_path(), fs::path(b).parent_path());  // next to its target
    EXPECT_EQ(Entries(dir), 3);
  }
  EXPECT_EQ(ReadTextFile(a), "earlier\n");
  EXPECT_EQ(Entries(dir), 1);
}

TEST(OutputFiles, CommitReplacesEveryTargetAndDiscardDropsOne) {
  const std::string dir = Folder(), a = dir + "/a.csv", b = dir + "/b.png";
  WriteFileAtomically(a, "earlier\n");
  OutputFiles files;
  files.Output("--out", a);
  files.Output("--plot", b);
  files.Write(a, "new\n");
  files.Stage(b);
  files.Discard(b);
  files.Commit();
  EXPECT_EQ(ReadTextFile(a), "new\n");
  EXPECT_FALSE(fs::exists(b));
  EXPECT_EQ(Entries(dir), 1);
}

TEST(OutputFiles, AnUpdateMayBeOnlyTheInputItIsDeclaredToBe) {
  const std::string dir = Folder(), m = dir + "/m.yaml", log = dir + "/log.csv";
  WriteFileAtomically(m, "model\n");
  WriteFileAtomically(log, "log\n");
  OutputFiles files;
  files.Input("--model", m);
  files.Input("--log", log);
  EXPECT_NO_THROW(files.Update("--update-model", dir + "/./m.yaml", "--model"));
  OutputFiles other;
  other.Input("--log", log);
  try {
    other.Update("--update-model", log, "--model");
    ADD_FAILURE() << "an update over the log";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--update-model");
    EXPECT_EQ(e.reason(), log + " is also the --log input; choose another path");
  }
}

TEST(OutputFiles, WritingWhatWasNotDeclaredIsABug) {
  const std::string dir = Folder();
  OutputFiles files;
  files.Input("--log", dir + "/log.csv");
  EXPECT_THROW(files.Write(dir + "/undeclared.csv", "x"), std::logic_error);
  EXPECT_THROW(files.Write(dir + "/log.csv", "x"), std::logic_error);  // an input
  files.Output("--out", dir + "/out.csv");
  files.Write(dir + "/out.csv", "x");
  EXPECT_THROW(files.Write(dir + "/out.csv", "y"), std::logic_error);  // staged twice
}

}  // namespace
}  // namespace wg2
