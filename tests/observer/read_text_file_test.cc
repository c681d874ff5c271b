// ReadTextFile (observer/io/atomic_file.h), the one reader of every input file: a directory, a
// device or a file beyond its kind's limit is refused at once, naming the file and the reason,
// instead of being read until memory runs out.
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <string>

#include "observer/io/atomic_file.h"
#include "observer/io/builtin_models.h"
#include "observer/io/certificate_json.h"
#include "observer/io/input_error.h"
#include "observer/io/log_files.h"
#include "observer/io/model_yaml.h"

namespace wg2 {
namespace {

std::string MessageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "wg2_read_" + std::to_string(::getpid()) + "_" + name;
}

TEST(ReadTextFile, RefusesADeviceADirectoryAndAFileBeyondTheLimit) {
  EXPECT_EQ(MessageOf([] { ReadTextFile("/dev/zero", kModelFile); }),
            "/dev/zero: is not a regular file (a device or a socket), not a model");
  const std::string dir = TempPath("dir");
  ASSERT_EQ(::mkdir(dir.c_str(), 0755), 0);
  EXPECT_EQ(MessageOf([&] { ReadTextFile(dir, kLogFile); }), dir + ": is a directory, not a log");
  const std::string big = TempPath("big.yaml");
  std::ofstream(big) << std::string(1000, 'x');
  const TextFileKind small{"a model", 999};
  EXPECT_EQ(MessageOf([&] { ReadTextFile(big, small); }), big + ": larger than 999 bytes, the limit for a model");
  EXPECT_EQ(ReadTextFile(big, TextFileKind{"a model", 1000}), std::string(1000, 'x'));
  EXPECT_NE(MessageOf([] { ReadTextFile("/nonexistent/x.yaml", kModelFile); }).find("cannot open for reading"),
            std::string::npos);
}

TEST(ReadTextFile, EveryInputReaderGoesThroughIt) {
  // The readers of the commands' inputs, each refusing /dev/zero by its kind.
  EXPECT_NE(MessageOf([] { LoadRobotModelFile("/dev/zero"); }).find("not a model"), std::string::npos);
  EXPECT_NE(MessageOf([] { LoadCertificateFile("/dev/zero"); }).find("not a certificate"), std::string::npos);
  EXPECT_NE(MessageOf([] { ReadRecordedLog("/dev/zero", 2); }).find("not a log"), std::string::npos);
  EXPECT_NE(MessageOf([] { ReadTorqueProfile("/dev/zero", 2); }).find("not a torque profile"),
            std::string::npos);
  EXPECT_NE(MessageOf([] { ReadEstimates("/dev/zero", 2); }).find("not a log"), std::string::npos);
}

}  // namespace
}  // namespace wg2
