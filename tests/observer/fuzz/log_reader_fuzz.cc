// libFuzzer target: the CSV readers of logs, profiles and tables (observer/io/csv.h, log_files.h) on
// arbitrary bytes. The first byte picks the reader and the joint count; the rest is the file.
// The contract under test (issue 15, bad input): any input either reads or throws wg2::InputError
// naming the file; nothing else may escape, and ASan/UBSan find memory errors and undefined
// behaviour. What reads must survive the writer (every number written and read back to the same
// bits, NaN to NaN), and a recorded log goes on through the timing and sanity checks the commands
// run on it (CheckLogTiming, RequireRegularSteps, RequireSaneSamples), which may only refuse it.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>

#include "observer/io/csv.h"
#include "observer/io/input_error.h"
#include "observer/io/log_files.h"
#include "observer/robot_model.h"

namespace {

bool SameNumber(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) || std::memcmp(&a, &b, sizeof a) == 0;
}

// A model of `dof` revolute joints with the limits RequireSaneSamples reads.
wg2::RobotModel SaneModel(int dof) {
  wg2::RobotModel model;
  model.joints.resize(dof);
  for (wg2::JointSpec& j : model.joints) {
    j.q_min = -1.0;
    j.q_max = 1.0;
    j.dq_max = 2.0;
    j.torque_limit = 1.0;
  }
  return model;
}

// The table written by CsvWriter and read again: the same columns, the same bits.
void RequireRoundTrip(const wg2::CsvTable& table, const wg2::CsvReadOptions& options) {
  wg2::CsvWriter writer(table.columns);
  for (int k = 0; k < table.rows(); ++k) writer.AddRow(&table.values[static_cast<std::size_t>(k) * table.cols()]);
  try {
    const wg2::CsvTable again = wg2::ParseCsv(writer.text(), "round-trip", options);
    if (again.columns != table.columns || again.values.size() != table.values.size()) std::abort();
    for (std::size_t k = 0; k < table.values.size(); ++k) {
      if (!SameNumber(again.values[k], table.values[k])) std::abort();
    }
  } catch (const wg2::InputError&) {
    std::abort();  // what the writer writes, the reader must read
  }
}

void CheckedRecordedLog(std::string_view text, int dof) {
  const wg2::RecordedLog log = wg2::ParseRecordedLog(text, "fuzz-input", dof);
  if (log.samples() == 0 || log.q.rows() != dof || log.q.cols() != log.samples()) std::abort();
  // Each check is run even if an earlier one refused the log: they are independent.
  const auto refusable = [](auto&& check) {
    try {
      check();
    } catch (const wg2::InputError& e) {
      if (std::string(e.what()).rfind("fuzz-input", 0) != 0) std::abort();
    }
  };
  refusable([&] { wg2::CheckLogTiming(log, 1000.0); });
  refusable([&] { wg2::RequireRegularSteps(log, wg2::kRegularStepTolerance, "fuzzing"); });
  refusable([&] { wg2::RequireSaneSamples(log, SaneModel(dof), "fuzzing"); });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const int reader = data[0] % 4, dof = 1 + (data[0] / 4) % 3;
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    switch (reader) {
      case 0:
        CheckedRecordedLog(text, dof);
        break;
      case 1:
        wg2::ParseTorqueProfile(text, "fuzz-input", dof);
        break;
      default: {
        wg2::CsvReadOptions options;
        options.allow_non_finite = reader == 3;
        RequireRoundTrip(wg2::ParseCsv(text, "fuzz-input", options), options);
        break;
      }
    }
  } catch (const wg2::InputError& e) {
    if (std::string(e.what()).rfind("fuzz-input", 0) != 0) std::abort();  // the message names the file
  }
  return 0;
}
