// The CSV files of docs/conventions.md section 8 (observer/io/csv.h, observer/io/log_files.h): exact round trips, and
// a refusal naming file, line, column and reason for each kind of bad input.
#include "observer/io/log_files.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "drivers/log_replay.h"
#include "observer/io/csv.h"
#include "observer/io/input_error.h"

namespace wg2 {
namespace {

// The InputError a call throws, or a failure.
template <typename F>
InputError ErrorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted";
  return InputError("", 0, "", "");
}

std::string Log(const std::string& rows) { return "t,q1,q2,dq1,dq2,tau1,tau2\n" + rows; }

TEST(Csv, NumbersRoundTripExactly) {
  const double values[] = {0.1, -1.0 / 3.0, 6.123233995736766e-17, 1e-300, 12345.678901234567,
                           std::numeric_limits<double>::denorm_min()};
  std::string text = "x\n";
  for (double v : values) {
    AppendCsvNumber(v, &text);
    text += "\n";
  }
  const CsvTable table = ParseCsv(text, "mem");
  ASSERT_EQ(table.rows(), 6);
  for (int k = 0; k < 6; ++k) EXPECT_EQ(table.at(k, 0), values[k]);
}

TEST(Csv, AcceptsSpacesCrlfCommentsAndBlankLines) {
  const CsvTable table = ParseCsv("# comment\r\n a , b \r\n\r\n 1 , +2.5\r\n# more\n3,4\n\n", "mem");
  ASSERT_EQ(table.cols(), 2);
  EXPECT_EQ(table.columns[0], "a");
  EXPECT_EQ(table.columns[1], "b");
  ASSERT_EQ(table.rows(), 2);
  EXPECT_EQ(table.at(0, 1), 2.5);
  EXPECT_EQ(table.lines[0], 4);
  EXPECT_EQ(table.lines[1], 6);
}

TEST(Csv, RefusesWithFileLineColumnAndReason) {
  InputError e = ErrorOf([] { ParseCsv("a,b\n1,2\n3,x\n", "f.csv"); });
  EXPECT_EQ(e.file(), "f.csv");
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.field(), "b");
  EXPECT_NE(e.reason().find("not a number"), std::string::npos);
  EXPECT_EQ(std::string(e.what()), "f.csv:3: b: not a number: 'x'");

  e = ErrorOf([] { ParseCsv("a,b\n1,2,3\n", "f.csv"); });
  EXPECT_EQ(e.line(), 2);
  EXPECT_NE(e.reason().find("expected 2 fields, got 3"), std::string::npos);

  e = ErrorOf([] { ParseCsv("a,a\n", "f.csv"); });
  EXPECT_EQ(e.field(), "a");
  EXPECT_NE(e.reason().find("duplicate"), std::string::npos);

  e = ErrorOf([] { ParseCsv("1,2\n", "f.csv"); });
  EXPECT_NE(e.reason().find("name the columns"), std::string::npos);

  e = ErrorOf([] { ParseCsv("a,\n", "f.csv"); });
  EXPECT_NE(e.reason().find("no name"), std::string::npos);

  e = ErrorOf([] { ParseCsv("", "f.csv"); });
  EXPECT_NE(e.reason().find("empty"), std::string::npos);

  e = ErrorOf([] { ParseCsv("a\nnan\n", "f.csv"); });
  EXPECT_EQ(e.line(), 2);
  EXPECT_NE(e.reason().find("finite"), std::string::npos);
  EXPECT_TRUE(std::isnan(ParseCsv("a\nnan\n", "f.csv", {true}).at(0, 0)));
}

// Issue 15: a spreadsheet's byte-order mark made the first column "\xEF\xBB\xBFt" (missing column t),
// and a CR-only file read as one header line.
TEST(Csv, SkipsAByteOrderMarkAndRefusesCrOnlyLineEnds) {
  const RecordedLog log = ParseRecordedLog("\xEF\xBB\xBF" + Log("0,0,0,0,0,0,0\n0.001,0,0,0,0,0,0\n"), "bom.csv", 2);
  EXPECT_EQ(log.samples(), 2);
  EXPECT_TRUE(log.extra_columns.empty());
  EXPECT_EQ(log.lines[0], 2);

  InputError e = ErrorOf([] { ParseRecordedLog("t,q1,q2,dq1,dq2,tau1,tau2\r0,0,0,0,0,0,0\r", "mac.csv", 2); });
  EXPECT_EQ(std::string(e.what()), "mac.csv:1: line ends are CR only (old Mac); convert to LF");
  e = ErrorOf([] { ParseCsv("a,b\n1,2\n3\r,4\n", "f.csv"); });
  EXPECT_EQ(e.line(), 3);
  EXPECT_NE(e.reason().find("carriage return"), std::string::npos) << e.what();
  // A second mark is not skipped: it would hide in a column's name (found by the fuzzer).
  e = ErrorOf([] { ParseCsv("\xEF\xBB\xBF\xEF\xBB\xBF" "a,b\n1,2\n", "f.csv"); });
  EXPECT_NE(e.reason().find("byte-order mark"), std::string::npos) << e.what();
  // CRLF stays accepted, also without a final line end.
  EXPECT_EQ(ParseCsv("a,b\r\n1,2\r\n3,4", "f.csv").rows(), 2);
}

TEST(RecordedLog, FindsColumnsByNameAndKeepsTheRest) {
  const RecordedLog log = ParseRecordedLog(
      "tau_int1,t,dq1,q1,q2,dq2,tau1,tau2,extra\n"
      "0.5,0,3,1,2,4,5,6,7\n"
      "0.6,0.001,3,1,2,4,5,6,8\n",
      "log.csv", 2);
  ASSERT_EQ(log.samples(), 2);
  EXPECT_EQ(log.q(0, 0), 1);
  EXPECT_EQ(log.dq(1, 0), 4);
  EXPECT_EQ(log.tau(1, 1), 6);
  ASSERT_EQ(log.extra_columns.size(), 2u);
  EXPECT_EQ(log.extra_columns[0], "tau_int1");
  EXPECT_EQ(log.extra(1, 1), 8);
  EXPECT_EQ(log.FindExtra("extra"), 1);
}

TEST(RecordedLog, RefusesAMissingColumnAndUnsortedTimes) {
  InputError e = ErrorOf([] { ParseRecordedLog("t,q1,q2,dq1,tau1,tau2\n0,0,0,0,0,0\n", "log.csv", 2); });
  EXPECT_EQ(e.field(), "dq2");
  EXPECT_EQ(e.line(), 1);
  EXPECT_NE(e.reason().find("missing column"), std::string::npos);

  e = ErrorOf([] { ParseRecordedLog(Log("0,0,0,0,0,0,0\n0,0,0,0,0,0,0\n"), "log.csv", 2); });
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.field(), "t");

  e = ErrorOf([] { ParseRecordedLog(Log(""), "log.csv", 2); });
  EXPECT_NE(e.reason().find("no samples"), std::string::npos);
}

TEST(RecordedLog, AcceptsASensorNanForTheObserverToFlag) {
  const RecordedLog log = ParseRecordedLog(Log("0,nan,0,0,0,0,0\n0.001,0,0,inf,0,0,0\n"), "log.csv", 2);
  EXPECT_TRUE(std::isnan(log.q(0, 0)));
  EXPECT_TRUE(std::isinf(log.dq(0, 1)));
  const InputError e = ErrorOf([] { ParseRecordedLog(Log("nan,0,0,0,0,0,0\n"), "log.csv", 2); });
  EXPECT_EQ(e.field(), "t");
}

// Rows at the given times [s], all other columns 0.
RecordedLog LogAt(const std::vector<double>& times, const std::string& source = "log.csv") {
  std::string rows;
  char buffer[64];
  for (double t : times) {
    std::snprintf(buffer, sizeof(buffer), "%.9f,0,0,0,0,0,0\n", t);
    rows += buffer;
  }
  return ParseRecordedLog(Log(rows), source, 2);
}

TEST(LogTiming, ADroppedRowIsAGapNamedByItsLine) {
  // Row 4 (file line 5) comes 2 ms after row 3: one sample dropped. The log still runs.
  const RecordedLog log = LogAt({0.0, 0.001, 0.002, 0.004, 0.005});
  const LogTiming timing = CheckLogTiming(log, 1000.0);
  EXPECT_EQ(timing.regular_steps, 3);
  EXPECT_EQ(timing.gaps, 1);
  EXPECT_EQ(timing.missing_rows, 1);
  EXPECT_EQ(timing.first_gap_line, 5);
  EXPECT_EQ(timing.irregular_steps, 0);
  EXPECT_NE(timing.Describe().find("1 gap (1 row missing, first at line 5)"), std::string::npos)
      << timing.Describe();
  // The replay driver runs it and reports the same timing.
  LogReplay replay(log, 1000.0);
  EXPECT_EQ(replay.timing().gaps, 1);
  // Three rows dropped at once, and a step of 1.5 h, which is no multiple of h.
  const LogTiming more = CheckLogTiming(LogAt({0.0, 0.001, 0.002, 0.003, 0.007, 0.0085, 0.0095}), 1000.0);
  EXPECT_EQ(more.gaps, 1);
  EXPECT_EQ(more.missing_rows, 3);
  EXPECT_EQ(more.first_gap_line, 6);
  EXPECT_EQ(more.irregular_steps, 1);
  EXPECT_EQ(more.first_irregular_line, 7);
}

// A pause of 1e300 steps is no dropped row: an irregular step (the fuzzer's input once converted
// the multiple to int, undefined behaviour); a regular-grid check names it so too.
TEST(LogTiming, AnAbsurdlyLongPauseIsAnIrregularStepNotAGap) {
  std::string rows;
  for (int k = 0; k < 10; ++k) rows += std::to_string(k * 1e-3) + ",0,0,0,0,0,0\n";
  const RecordedLog log = ParseRecordedLog(Log(rows + "1e297,0,0,0,0,0,0\n"), "pause.csv", 2);
  const LogTiming timing = CheckLogTiming(log, 1000.0);
  EXPECT_EQ(timing.gaps, 0);
  EXPECT_EQ(timing.missing_rows, 0);
  EXPECT_GE(timing.irregular_steps, 1);
  try {
    RequireRegularSteps(log, kTimeStepTolerance, "the test");
    FAIL() << "no refusal";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("an irregular step"), std::string::npos) << e.what();
  }
}

TEST(LogTiming, JitterWithinTheToleranceIsRegular) {
  // +-20 us on a 1 ms step (2%), as a real logger's clock gives; then one step 8% late.
  std::vector<double> times;
  for (int k = 0; k < 200; ++k) times.push_back(k * 1e-3 + 2e-5 * ((k * 7) % 3 - 1));
  LogTiming timing = CheckLogTiming(LogAt(times), 1000.0);
  EXPECT_EQ(timing.regular_steps, 199);
  EXPECT_GT(timing.max_jitter, 0.03);  // consecutive offsets of -20 and +20 us: 4%
  EXPECT_LE(timing.max_jitter, kTimeStepTolerance);
  times[100] += 8e-5;
  timing = CheckLogTiming(LogAt(times), 1000.0);
  EXPECT_EQ(timing.irregular_steps, 2);  // late, and the step after it short
  EXPECT_EQ(timing.first_irregular_line, 102);
}

TEST(LogTiming, RefusesALogAtAnotherRate) {
  std::vector<double> times;
  for (int k = 0; k < 5; ++k) times.push_back(k * 0.002);
  const RecordedLog log = LogAt(times, "log500.csv");
  const InputError e = ErrorOf([&] { CheckLogTiming(log, 1000.0); });
  EXPECT_EQ(e.file(), "log500.csv");
  EXPECT_EQ(e.field(), "t");
  EXPECT_NE(e.reason().find("500 Hz"), std::string::npos) << e.what();
  EXPECT_NO_THROW(CheckLogTiming(log, 500.0));
  EXPECT_EQ(ErrorOf([&] { LogReplay replay(log, 1000.0); }).file(), "log500.csv");
}

TEST(RegularSteps, RefusesAGapOrJitterNamingTheRow) {
  InputError e = ErrorOf([] {
    RequireRegularSteps(LogAt({0.0, 0.001, 0.002, 0.004, 0.005}), kRegularStepTolerance, "a fit");
  });
  EXPECT_EQ(e.line(), 5);
  EXPECT_NE(e.reason().find("1 row missing"), std::string::npos) << e.what();
  EXPECT_NE(e.reason().find("a fit"), std::string::npos) << e.what();
  std::vector<double> jittered, rounded;
  for (int k = 0; k < 200; ++k) {
    jittered.push_back(k * 1e-3 + 2e-5 * ((k * 7) % 3 - 1));
    rounded.push_back(k * 1e-3 + 3e-7 * ((k * 7) % 3 - 1));  // times printed to the microsecond
  }
  e = ErrorOf([&] { RequireRegularSteps(LogAt(jittered), kRegularStepTolerance, "a fit"); });
  EXPECT_NE(e.reason().find("irregular"), std::string::npos) << e.what();
  EXPECT_NEAR(RequireRegularSteps(LogAt(rounded), kRegularStepTolerance, "a fit"), 1000.0, 1.0);
}

TEST(RecordedLog, WriterAndReaderRoundTripBitForBit) {
  RecordedLogWriter writer(2, {"tau_int1", "tau_int2"});
  RobotSample s;
  s.q = Eigen::Vector2d(0.1, -1.0 / 3.0);
  s.dq = Eigen::Vector2d(1e-17, 2.0);
  s.tau = Eigen::Vector2d(std::nan(""), 0.3);
  s.extra = Eigen::Vector2d(0.25, -0.125);
  for (int k = 0; k < 3; ++k) {
    s.t = k * 1e-3;
    writer.Add(s);
  }
  const RecordedLog log = ParseRecordedLog(writer.text(), "mem", 2);
  ASSERT_EQ(log.samples(), 3);
  EXPECT_EQ(log.t[2], 2e-3);
  EXPECT_EQ(log.q(1, 1), -1.0 / 3.0);
  EXPECT_EQ(log.dq(0, 2), 1e-17);
  EXPECT_TRUE(std::isnan(log.tau(0, 0)));
  EXPECT_EQ(log.extra(1, 0), -0.125);
  EXPECT_EQ(writer.text().substr(0, 44), "t,q1,q2,dq1,dq2,tau1,tau2,tau_int1,tau_int2\n");
}

TEST(Estimates, HaveTheSpecColumns) {
  const std::vector<std::string> expected = {"t",        "tau_d1",   "tau_d2",   "tau_fri1",
                                             "tau_fri2", "tau_int1", "tau_int2", "fault"};
  EXPECT_EQ(EstimatesColumns(2), expected);
}

TEST(TorqueProfile, InterpolatesLinearlyAndHoldsTheEnds) {
  const TorqueProfile profile = ParseTorqueProfile("t,tau_int1,tau_int2\n1,0,1\n2,0.5,-1\n4,0.5,0\n", "p.csv", 2);
  Eigen::VectorXd v(2);
  profile.Evaluate(0.0, &v);
  EXPECT_EQ(v, Eigen::Vector2d(0, 1));
  profile.Evaluate(1.5, &v);
  EXPECT_DOUBLE_EQ(v(0), 0.25);
  EXPECT_DOUBLE_EQ(v(1), 0.0);
  profile.Evaluate(3.0, &v);
  EXPECT_DOUBLE_EQ(v(1), -0.5);
  profile.Evaluate(9.0, &v);
  EXPECT_EQ(v, Eigen::Vector2d(0.5, 0));
  EXPECT_EQ(profile.Peak(1), 1.0);
  TorqueProfile none;
  none.Evaluate(1.0, &v);
  EXPECT_EQ(v, Eigen::Vector2d::Zero());
}

TEST(TorqueProfile, RefusesBadRows) {
  InputError e = ErrorOf([] { ParseTorqueProfile("t,tau_int1,tau_int2\n1,0,0\n1,0,0\n", "p.csv", 2); });
  EXPECT_EQ(e.line(), 3);
  EXPECT_NE(e.reason().find("increase"), std::string::npos);
  e = ErrorOf([] { ParseTorqueProfile("t,tau_int1,tau_int2\n1,0,nan\n", "p.csv", 2); });
  EXPECT_EQ(e.field(), "tau_int2");
  e = ErrorOf([] { ParseTorqueProfile("t,tau_int1\n1,0\n", "p.csv", 2); });
  EXPECT_EQ(e.field(), "tau_int2");
}

}  // namespace
}  // namespace wg2
