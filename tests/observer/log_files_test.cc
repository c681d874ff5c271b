// The CSV files of spec section 8 (observer/io/csv.h, observer/io/log_files.h): exact round trips, and
// a refusal naming file, line, column and reason for each kind of bad input.
#include "observer/io/log_files.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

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

TEST(RecordedLog, RateCheckNamesTheRowOfAnIrregularStep) {
  // Row 4 (file line 5) comes 2 ms after row 3: a dropped sample.
  const RecordedLog log = ParseRecordedLog(
      Log("0,0,0,0,0,0,0\n0.001,0,0,0,0,0,0\n0.002,0,0,0,0,0,0\n0.004,0,0,0,0,0,0\n"), "log.csv", 2);
  const InputError e = ErrorOf([&] { CheckLogRate(log, 1000.0); });
  EXPECT_EQ(e.file(), "log.csv");
  EXPECT_EQ(e.line(), 5);
  EXPECT_EQ(e.field(), "t");
  EXPECT_NE(e.reason().find("0.002"), std::string::npos) << e.what();
  // The replay driver refuses it the same way.
  EXPECT_EQ(ErrorOf([&] { LogReplay replay(log, 1000.0); }).line(), 5);
}

TEST(RecordedLog, RateCheckRefusesAnotherRate) {
  std::string rows;
  for (int k = 0; k < 5; ++k) rows += std::to_string(k * 0.002) + ",0,0,0,0,0,0\n";
  const RecordedLog log = ParseRecordedLog(Log(rows), "log500.csv", 2);
  const InputError e = ErrorOf([&] { CheckLogRate(log, 1000.0); });
  EXPECT_EQ(e.line(), 3);
  EXPECT_NO_THROW(CheckLogRate(log, 500.0));
}

TEST(RecordedLog, RateCheckRefusesASlowDriftAndAcceptsPrintedJitter) {
  // 1005 Hz: each step is within 1% of 1 ms, but the times drift off the 1 kHz grid.
  std::string drifting, rounded;
  char buffer[64];
  for (int k = 0; k < 200; ++k) {
    std::snprintf(buffer, sizeof(buffer), "%.9f,0,0,0,0,0,0\n", k / 1005.0);
    drifting += buffer;
    std::snprintf(buffer, sizeof(buffer), "%.6f,0,0,0,0,0,0\n", k / 1000.0 + 3e-7 * ((k * 7) % 3 - 1));
    rounded += buffer;
  }
  const InputError e = ErrorOf([&] { CheckLogRate(ParseRecordedLog(Log(drifting), "d.csv", 2), 1000.0); });
  EXPECT_NE(e.reason().find("grid"), std::string::npos) << e.what();
  EXPECT_GT(e.line(), 50);
  EXPECT_NO_THROW(CheckLogRate(ParseRecordedLog(Log(rounded), "r.csv", 2), 1000.0));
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
