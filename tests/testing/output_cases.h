// The commands' refusals of outputs that would lose data or be left half-written (issue 15, "Data
// loss" and "Partial outputs"), as rows of a table: a command run from a folder of its own, which must
// exit 1 with a message naming the option, and leave the folder exactly as it was.
//
//   const wg2::testing::CaseFolder folder{{{"log.csv", log_text}}, {{"log_link.csv", "log.csv"}}};
//   const wg2::testing::OutputCase c{REPLAY_EXE, "--cert c.json --log log.csv --out log.csv",
//                                    {"--out: log.csv is also the --log input"}};
//   EXPECT_EQ(wg2::testing::RunRefusedOutputCase(c, folder, stem), "");
#ifndef WG2_TESTS_TESTING_OUTPUT_CASES_H_
#define WG2_TESTS_TESTING_OUTPUT_CASES_H_

#include <map>
#include <string>
#include <vector>

namespace wg2::testing {

// What a case's folder holds before the run, made afresh for each case.
struct CaseFolder {
  std::map<std::string, std::string> files;       // name -> bytes
  std::map<std::string, std::string> hard_links;  // name -> the file of `files` it is a link to
  std::map<std::string, std::string> symlinks;    // name -> target (relative to the folder)
  std::vector<std::string> directories;           // empty folders
};

struct OutputCase {
  std::string command;               // the executable, with any environment before it ("PATH=/x exe")
  std::string args;                  // paths relative to the case's folder
  std::vector<std::string> message;  // what stderr must hold
};

// Runs `c` from the new folder `folder_path` (removed first) made as `folder`, with stdout and stderr
// in `folder_path`.out and .err, and returns what is wrong, "" when nothing is: exit code 1, every
// part of `message` in stderr, and the folder as it was (the same names, each file with the same
// bytes and each link to the same target: no input overwritten, no output, no temporary left).
std::string RunRefusedOutputCase(const OutputCase& c, const CaseFolder& folder,
                                 const std::string& folder_path);

}  // namespace wg2::testing

#endif  // WG2_TESTS_TESTING_OUTPUT_CASES_H_
