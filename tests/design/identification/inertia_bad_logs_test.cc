// Inertial identification refuses the logs it cannot use (too short, a joint that does not move, NaN,
// unsorted time), naming the file, field and line; the library-level half of what
// identification_command_test checks through the commands, under the sanitizers too.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>

#include "design/identification/inertia_identification.h"
#include "observer/io/builtin_models.h"
#include "observer/io/input_error.h"
#include "tests/design/identification/sim_logs.h"

namespace wg2 {
namespace {

RecordedLog Short(const RecordedLog& log, int samples) {
  RecordedLog out = log;
  out.t.resize(samples);
  out.lines.resize(samples);
  out.q.conservativeResize(Eigen::NoChange, samples);
  out.dq.conservativeResize(Eigen::NoChange, samples);
  out.tau.conservativeResize(Eigen::NoChange, samples);
  out.extra.conservativeResize(Eigen::NoChange, samples);
  return out;
}

void ExpectRefusal(const RecordedLog& log, const std::string& field, const std::string& words,
                   int line = -1) {
  try {
    IdentifyInertia(BuiltinWg2Model(), log);
    ADD_FAILURE() << "expected InputError containing '" << words << "'";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), log.source) << e.what();
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    if (line >= 0) {
      EXPECT_EQ(e.line(), line) << e.what();
    }
  }
}

// A good exciting log, with file lines as a CSV would have them (header on line 1).
const RecordedLog& BadLogBase() {
  static const RecordedLog log = [] {
    RecordedLog l = testing::ExcitingLog(BuiltinWg2Model(), 8.0, TrueFriction::kSimplified, 0.0, 5);
    l.source = "bad.csv";
    l.lines.resize(l.t.size());
    for (size_t k = 0; k < l.lines.size(); ++k) l.lines[k] = static_cast<int>(k) + 2;
    return l;
  }();
  return log;
}

TEST(InertiaIdentificationBadLogs, TheBaseLogIsAccepted) {
  EXPECT_NO_THROW(IdentifyInertia(BuiltinWg2Model(), BadLogBase()));
}

TEST(InertiaIdentificationBadLogs, TooShort) {
  ExpectRefusal(Short(BadLogBase(), 300), "", "log too short for inertia identification");
}

TEST(InertiaIdentificationBadLogs, NoMotion) {
  RecordedLog log = BadLogBase();
  for (int k = 0; k < log.samples(); ++k) log.q.col(k) = log.q.col(0), log.dq.col(k).setZero();
  ExpectRefusal(log, "q1", "joint 1 does not move enough");
}

TEST(InertiaIdentificationBadLogs, OneJointOnlyWhenBothAreNeeded) {
  RecordedLog log = BadLogBase();
  for (int k = 0; k < log.samples(); ++k) log.q(1, k) = log.q(1, 0), log.dq(1, k) = 0.0;
  ExpectRefusal(log, "q2", "joint 2 does not move enough");
}

TEST(InertiaIdentificationBadLogs, NaNNamesItsLine) {
  RecordedLog log = BadLogBase();
  log.tau(1, 1234) = std::nan("");
  ExpectRefusal(log, "tau2", "non-finite value", 1236);
}

TEST(InertiaIdentificationBadLogs, UnsortedTime) {
  RecordedLog log = BadLogBase();
  std::swap(log.t[500], log.t[501]);
  ExpectRefusal(log, "t", "times must increase strictly", 503);
}

}  // namespace
}  // namespace wg2
